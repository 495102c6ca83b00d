#include "accel/grid/interactive_grid.h"

namespace hgrid {

InteractiveGrid::InteractiveGrid(const AccelSettings& settings)
    : WrappedGridAccelerator(AccelKind::InteractiveGrid,
                             WrappedGridConfig{.hierarchical = false,
                                               .resolution = settings.resolution,
                                               .rebuildThreshold = settings.rebuildThreshold}) {}

}  // namespace hgrid
