#include "accel/grid/grid_overlay.h"

#include <algorithm>

namespace hgrid {

glm::ivec3 physicalCellOf(const GridLattice& lattice, std::uint32_t index) {
  const glm::ivec3& n = lattice.resolution();
  const auto nx = std::uint32_t(n.x);
  const auto nxy = nx * std::uint32_t(n.y);
  return {int(index % nx), int(index % nxy / nx), int(index / nxy)};
}

Aabb cellBounds(const GridLattice& lattice, std::uint32_t index) {
  const glm::ivec3 cell = physicalCellOf(lattice, index);
  return lattice.boundsOf({cell, cell});
}

float longestCellEdge(const GridLattice& lattice) {
  const glm::dvec3& size = lattice.cellSize();
  return float(std::max({size.x, size.y, size.z}));
}

std::vector<Aabb> cellBoundsInOrder(const GridLattice& lattice, std::vector<std::uint32_t> indices) {
  std::sort(indices.begin(), indices.end());
  std::vector<Aabb> boxes;
  boxes.reserve(indices.size());
  for (std::uint32_t index : indices) boxes.push_back(cellBounds(lattice, index));
  return boxes;
}

}  // namespace hgrid
