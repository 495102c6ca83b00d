// The hierarchical grid's automatic leaf resolution, chosen by a cost model
// rather than a fixed number of cells per object: the
// approach of Ize, Shirley and Parker, "Grid Creation Strategies for
// Efficient Ray Tracing" (2007), where the expected cost of a ray is its
// expected traversal steps times a step's cost plus its expected object
// tests times a test's cost, evaluated here for each candidate resolution on
// the actual objects, so a scene whose objects cluster in a small part of
// the box (the sphereflake on its wide floor) gets finer leaves than a scene
// that fills its box (10^4 objects scattered over a plain).
//
// Expectations are over random lines meeting the box: such a line meets a
// convex region with probability area(region) / area(box) (Crofton's
// formula, the basis of the surface area heuristic), so
//  * tests = sum over objects of P(the line meets the box of its home cells):
//    the mailbox makes a second cell of the same object cost an entry, not a
//    test;
//  * entries = sum over written cells of P(the line meets the cell);
//  * steps = the leaves of every level-1 cell with an occupied leaf below
//    it, each met with P(leaf), plus one landing for every maximal block of
//    cells with nothing occupied below (the walk jumps over it at once,
//    wrapped_grid.cpp), met with P(block).
// With bricks, the leaf level's objects are counted per brick instead: a
// line meeting a brick's box costs a BVH walk, about log2 of its objects,
// and its cells one entry each.
// Each object's home level comes from the grid's own homing rule
// (grid_homing.h), so the model sees the levels the grid will build. The
// weights are measured on this code: one leaf step (DDA, level walk, skip
// test) costs about what a few object tests do (see the .cpp).
//
// The cost is linear in the objects' cells per candidate, a few candidates
// per build (powers of the branching from a quarter of the old automatic
// rule up to the memory cap), so a build or rebuild stays linear.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "math/aabb.h"

namespace hgrid {

struct HierarchyShape {
  int shiftPerLevel = 1;  // log2 of the branching
  int maxLevels = 0;      // 0: no cap
  int cellsPerAxis = 2;   // the homing rule's k
  bool skipEmptySpace = true;
  bool bricks = false;  // the leaf level's objects in bricks (grid_bricks.h)
  std::size_t maxLeafCells = std::size_t(1) << 21;
};

struct ResolutionCost {
  int longestAxisCells = 0;  // what fitLattice is asked for
  std::size_t leafCells = 0;
  double leafSteps = 0.0;    // expected per line meeting the box
  double objectTests = 0.0;
  double entries = 0.0;
  double cost = 0.0;         // in object tests
  std::size_t largestBrick = 0;  // objects in the largest brick, with bricks
};

// With bricks, the resolution model picks among the candidates whose
// largest brick holds at most this many objects (the finest candidate when
// none does), so rebuilding a brick stays a bounded piece of work.
inline constexpr std::size_t kMaxBrickObjects = 256;

// The predicted cost of the lattice fitLattice gives for longestAxisCells.
ResolutionCost resolutionCost(std::span<const Aabb> objects, const Aabb& box, const HierarchyShape& shape,
                              int longestAxisCells);

// The candidates' predicted costs, finest last, up to the second in a row
// dearer than the cheapest; objects are the live
// objects' bounds, box their union.
std::vector<ResolutionCost> hierarchicalResolutionCosts(std::span<const Aabb> objects, const Aabb& box,
                                                        const HierarchyShape& shape);

// The cheapest candidate's longestAxisCells (0 when there are no objects:
// the lattice's own default).
int costModelResolution(std::span<const Aabb> objects, const Aabb& box, const HierarchyShape& shape);

}  // namespace hgrid
