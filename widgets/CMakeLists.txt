# hgrid_widgets (viewport, outliner, property panel, overlays) arrives with the
# studio issue; it will link hgrid_core and Qt6::Widgets. Nothing builds here yet.
