// The grid overlay of accelerator.h (GridOverlay) read off a lattice: the
// world box of a physical cell by its linear index, the longest cell edge,
// and one level's occupied cells. The static grid and the wrapped grids
// (interactive, hierarchical) store their cell lists differently but number
// physical cells alike (GridLattice::linearIndex), so both build their
// overlays from these. A grid whose lattice was fitted to no object yet has
// nothing to draw: its overlay is a default GridOverlay (empty boxes, no
// levels, no selection). A cell's box is the cell the traversal uses: an
// hgrid level with a single cell along an axis has that cell leaf * b^l
// wide, which may reach past the physical box (never before its low side).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "accel/accelerator.h"
#include "accel/grid/grid_lattice.h"
#include "math/aabb.h"

namespace hgrid {

// The physical cell of a linear index: the inverse of GridLattice::linearIndex.
glm::ivec3 physicalCellOf(const GridLattice& lattice, std::uint32_t index);
// The world box of the physical cell of a linear index.
Aabb cellBounds(const GridLattice& lattice, std::uint32_t index);
// The longest-axis cell edge, as LevelStats and GridOverlayLevel report it.
float longestCellEdge(const GridLattice& lattice);
// The world boxes of cells given by linear index, in index order.
std::vector<Aabb> cellBoundsInOrder(const GridLattice& lattice, std::vector<std::uint32_t> indices);

// One level of the overlay, its selected cells left to the caller:
// occupied(i) says whether the physical cell of linear index i holds an
// object. Every occupied cell is counted; the first `cap` of them, in index
// order, are listed as world boxes.
template <class Occupied>
GridOverlayLevel overlayLevel(const GridLattice& lattice, int level, std::size_t cap, Occupied&& occupied) {
  GridOverlayLevel out;
  out.level = level;
  out.cellSize = longestCellEdge(lattice);
  const auto cells = std::uint32_t(lattice.cellCount());
  for (std::uint32_t c = 0; c < cells; ++c) {
    if (!occupied(c)) continue;
    if (out.occupiedCount < cap) out.occupiedCells.push_back(cellBounds(lattice, c));
    ++out.occupiedCount;
  }
  return out;
}

}  // namespace hgrid
