# hgrid_widgets: the studio's Qt widgets (viewport and its tools, overlays,
# outliner, property panel and its pages, the stats dock's charts, the
# controls table). They read the document's scene and emit intent signals;
# the document and its undo commands live in app/studio.
add_library(hgrid_widgets STATIC
  camera_navigation.cpp
  camera_tool.cpp
  chart_view.cpp
  frame_image.cpp
  gizmo_tool.cpp
  missing_mesh_marks.cpp
  number_field.cpp
  object_page.cpp
  outliner_dock.cpp
  outliner_model.cpp
  overlay_painter.cpp
  property_page.cpp
  property_panel.cpp
  scale_tool.cpp
  scene_page.cpp
  select_tool.cpp
  stats_dock.cpp
  stats_history.cpp
  translate_gizmo.cpp
  viewport_controls.cpp
  viewport_tool.cpp
  viewport_widget.cpp
  studio_types.h
)
set_target_properties(hgrid_widgets PROPERTIES AUTOMOC ON)
target_include_directories(hgrid_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# TBB's headers use `emit` as a name: Qt's keywords stay off (Q_EMIT, Q_SLOTS).
target_compile_definitions(hgrid_widgets PUBLIC QT_NO_KEYWORDS)
target_link_libraries(hgrid_widgets PUBLIC hgrid_core Qt6::Widgets Qt6::Charts PRIVATE hgrid_warnings)
hgrid_precompile_qt(hgrid_widgets)
