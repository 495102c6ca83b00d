#include "accel/hierarchical_grid.h"

namespace hgrid {

HierarchicalGrid::HierarchicalGrid(const AccelSettings& settings)
    : m_grid(WrappedGridConfig{.hierarchical = true,
                               .branching = settings.branching,
                               .maxLevels = settings.levels,
                               .resolution = settings.resolution,
                               .rebuildThreshold = settings.rebuildThreshold}) {}

}  // namespace hgrid
