// The hierarchical grid of the paper, section 4: a balanced octree-like stack
// of grids (branching 2 or 4 per axis; leaf counts per axis are powers of the
// branching factor and may differ for flat scenes). Each object lives at the
// one level its size calls for (grid diagonal / object diagonal, raised until
// no axis extent exceeds the cell), interior levels and the root included, so
// it overlaps at most 8 cells: insert and remove take constant time through
// back-references into those cells. That is the paper's rule
// (AccelSettings::cellsPerAxis = 2); by default an object may span 3 cells
// per axis at a finer level, 27 cells at most, still constant. Traversal is
// the leaf-level 3D-DDA with the bitmask ancestor walk of Fig. 2, stopping at
// the highest occupied level. Wrap-around, logical bounds, outside tags and
// the rebuild threshold are the interactive grid's, from the shared engine in
// wrapped_grid.h.
#pragma once

#include "accel/grid/wrapped_grid.h"

namespace hgrid {

class HierarchicalGrid final : public WrappedGridAccelerator {
 public:
  // Throws std::invalid_argument unless settings.branching is 2 or 4.
  explicit HierarchicalGrid(const AccelSettings& settings);
};

}  // namespace hgrid
