#include "accel/interactive_grid.h"

namespace hgrid {

InteractiveGrid::InteractiveGrid(const AccelSettings& settings)
    : m_grid(WrappedGridConfig{.hierarchical = false,
                               .resolution = settings.resolution,
                               .rebuildThreshold = settings.rebuildThreshold}) {}

}  // namespace hgrid
