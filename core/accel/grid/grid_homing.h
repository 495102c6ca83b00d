// The hierarchical grid's level stack and its homing rule, as plain
// functions of the leaf lattice: the grid (wrapped_grid.h) uses them to lay
// out its levels and to place every object, and the resolution cost model
// (grid_cost_model.h) uses the same ones to predict, before any cell
// exists, where each object would live at a candidate resolution.
//
// Levels: level 0 is the leaf lattice; level l has max(1, N_a >> (s*l))
// cells of edge leaf_a * 2^(s*l) per axis (b = 2^s cells per axis per level
// step), up to the level whose single cell spans the longest axis.
//
// Homing (section 4 of the paper, widened by cellsPerAxis = k): the level
// from the grid diagonal / object diagonal ratio, the object's diagonal
// measured against cells k - 1 times smaller, then raised until no axis
// extent exceeds k - 1 cells and no axis spans more than k cells: k^3 cells
// at most, whatever the object's size. k = 2 is the paper's rule.
#pragma once

#include <glm/vec3.hpp>

#include "accel/grid/grid_lattice.h"
#include "math/aabb.h"

namespace hgrid {

struct LevelStack {
  int shiftPerLevel = 1;  // log2 of the branching
  int fullDepth = 0;      // levels above the leaves until one cell spans the longest axis
  int count = 1;          // levels held: fullDepth + 1, or fewer when capped
};

// maxLevels 0: no cap.
inline LevelStack levelStackFor(const glm::ivec3& leafResolution, int shiftPerLevel, int maxLevels) {
  LevelStack s;
  s.shiftPerLevel = shiftPerLevel;
  const int longest = std::max({leafResolution.x, leafResolution.y, leafResolution.z});
  while ((1 << (shiftPerLevel * s.fullDepth)) < longest) ++s.fullDepth;
  s.count = s.fullDepth + 1;
  if (maxLevels > 0) s.count = std::min(s.count, maxLevels);
  return s;
}

// The cell edges of level l: the leaf's times b^l (what the grid's level
// lattices are built with, so the two agree exactly).
inline glm::dvec3 levelCellSize(const GridLattice& leaf, int shiftPerLevel, int level) {
  return leaf.cellSize() * double(1 << (shiftPerLevel * level));
}

struct HomingRule {
  LevelStack levels;
  int cellsPerAxis = 2;           // k
  double physicalDiagonal = 1.0;  // of the physical box the lattice covers
};

// The level an object with bounds `box` over `leafRange` (its leaf cells)
// lives at.
int homeLevel(const HomingRule& rule, const GridLattice& leaf, const Aabb& box, const CellRange& leafRange);

}  // namespace hgrid
