// The 3D-DDA (Amanatides and Woo) every grid walks its cells with: the ray is
// clipped to a box of LOGICAL cells (the logical bounding box of section 3,
// or the physical box of the static grid) and steps from cell to cell in
// order of t. It terminates on t, the ray's exit from that box or its tMax,
// never on a cell index, since indices wrap. Each axis's next boundary t is
// computed afresh from the cell index, (boundary - origin) * invDirection, in
// double, rather than accumulated; an axis whose direction component is
// negligible (0, -0, denormal) never steps. The visitor also learns which
// axis the last step was along and in which direction: what the hierarchical
// grid's ancestor walk (Fig. 2) needs.
#pragma once

#include <algorithm>
#include <utility>

#include "accel/grid_lattice.h"
#include "math/float_util.h"
#include "math/ray.h"

namespace hgrid {

// One cell of the walk, as the visitor sees it.
struct DdaCell {
  glm::ivec3 cell{0};  // logical cell index
  double exitT = 0.0;  // where the ray leaves this cell (or the walk ends)
  int axis = -1;       // axis of the step into this cell; -1 for the first cell
  int step = 0;        // direction of that step, +1 or -1
};

// visit(const DdaCell&) -> bool: true stops the walk.
template <class Visit>
void walkGridCells(const GridLattice& lattice, const CellRange& range, const Ray& ray, Visit&& visit) {
  if (range.isEmpty() || !isFinite(ray.origin) || !isFinite(ray.direction)) return;
  double tEnter = ray.tMin, tExit = ray.tMax;
  if (!(tEnter <= tExit)) return;

  double origin[3], invDirection[3], nextT[3];
  int step[3];
  // Clip to the range's box with the same boundary expression the steps use,
  // so the last cell's exit along an axis equals the clip exactly.
  for (int a = 0; a < 3; ++a) {
    origin[a] = double(ray.origin[a]);
    const double lo = lattice.boundary(a, range.lo[a]);
    const double hi = lattice.boundary(a, range.hi[a] + 1);
    if (isNegligibleDirection(ray.direction[a])) {
      step[a] = 0;
      invDirection[a] = 0.0;
      if (origin[a] < lo || origin[a] > hi) return;
      continue;
    }
    step[a] = ray.direction[a] > 0.0f ? 1 : -1;
    invDirection[a] = 1.0 / double(ray.direction[a]);
    double tNear = (lo - origin[a]) * invDirection[a];
    double tFar = (hi - origin[a]) * invDirection[a];
    if (tNear > tFar) std::swap(tNear, tFar);
    tEnter = tNear > tEnter ? tNear : tEnter;
    tExit = tFar < tExit ? tFar : tExit;
  }
  if (tEnter > tExit) return;

  // The first cell: where the ray enters, clamped into the range.
  DdaCell c;
  for (int a = 0; a < 3; ++a) {
    const double p = step[a] == 0 ? origin[a] : origin[a] + tEnter * double(ray.direction[a]);
    c.cell[a] = std::clamp(lattice.cellCoordinate(a, p), range.lo[a], range.hi[a]);
    nextT[a] = step[a] == 0 ? kInfinity
                            : (lattice.boundary(a, c.cell[a] + (step[a] > 0 ? 1 : 0)) - origin[a]) * invDirection[a];
  }

  for (;;) {
    const int axis = nextT[0] < nextT[1] ? (nextT[0] < nextT[2] ? 0 : 2) : (nextT[1] < nextT[2] ? 1 : 2);
    c.exitT = nextT[axis] < tExit ? nextT[axis] : tExit;
    if (visit(std::as_const(c))) return;
    // At the range's last cell along `axis`, nextT equals that axis's clip,
    // which is >= tExit: the walk ends without looking at indices.
    if (nextT[axis] >= tExit) return;
    c.cell[axis] += step[axis];
    c.axis = axis;
    c.step = step[axis];
    nextT[axis] = (lattice.boundary(axis, c.cell[axis] + (step[axis] > 0 ? 1 : 0)) - origin[axis]) * invDirection[axis];
  }
}

}  // namespace hgrid
