#include "accel/grid/hierarchical_grid.h"

namespace hgrid {

HierarchicalGrid::HierarchicalGrid(const AccelSettings& settings)
    : WrappedGridAccelerator(AccelKind::HierarchicalGrid,
                             WrappedGridConfig{.hierarchical = true,
                                               .branching = settings.branching,
                                               .maxLevels = settings.levels,
                                               .resolution = settings.resolution,
                                               .rebuildThreshold = settings.rebuildThreshold,
                                               .skipEmptySpace = settings.skipEmptySpace,
                                               .cellsPerAxis = settings.cellsPerAxis,
                                               .bricks = settings.bricks}) {}

}  // namespace hgrid
