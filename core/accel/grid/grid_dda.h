// The 3D-DDA (Amanatides and Woo) every grid walks its cells with: the ray is
// clipped to a box of LOGICAL cells (the logical bounding box of section 3,
// or the physical box of the static grid) and steps from cell to cell in
// order of t. It terminates on t, the ray's exit from that box or its tMax,
// never on a cell index, since indices wrap. Each axis's boundary t is
// computed afresh from the cell index, rather than accumulated, in double:
// the t of an anchor plane (its distance from the origin over the direction)
// plus i cells' width in t beyond it; the clip to the box uses the same
// expression. The anchor is the lattice's origin plane, except along a
// component so small that its t values are past FLT_MAX
// (isNegligibleDirection): there it is the plane nearest the ray's origin,
// so that a crossing near the origin is not lost in the cancellation of two
// t values of 1e45 (a ray three denormals off the plane x = 0, moving a
// denormal per unit t, crosses it at t = 3 exactly). An
// axis whose direction component is 0 or -0 never steps. Any other
// component steps, a denormal too: its reciprocal and the boundary t values
// are finite in double, and a ray started a few denormals off a cell
// boundary does cross it (at a t far below FLT_MAX). The visitor also
// learns which axis the last step was along and in which direction: what
// the hierarchical grid's ancestor walk (Fig. 2) needs.
//
// A visitor may also ask to skip: to jump to the exit of the aligned block of
// 2^k x 2^k x 2^k cells around the current one (a hierarchical grid cell with
// nothing below it). The walk then resumes in the cell the ray enters next,
// chosen by the same boundary t values the steps use, so it is the cell the
// plain walk would have reached.
#pragma once

#include <algorithm>
#include <type_traits>
#include <utility>

#include "accel/grid/grid_lattice.h"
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

// What a visitor returns: go on to the next cell, stop, or skip the block
// of 2^skipShift cells per axis holding this one.
struct DdaAction {
  static DdaAction next() { return {}; }
  static DdaAction stop() { return {true, 0}; }
  static DdaAction skip(int shift) { return {false, shift}; }
  bool stopWalk = false;
  int skipShift = 0;
};

namespace grid_dda_detail {
// The cell plane along axis a nearest to x, among the range's planes (x
// outside the range is nearest to the range's face on its side).
inline int nearestPlane(const GridLattice& lattice, const CellRange& range, int a, double x) {
  int i = std::clamp(lattice.cellCoordinate(a, x), range.lo[a], range.hi[a] + 1);
  if (i <= range.hi[a] && lattice.boundary(a, i + 1) - x < x - lattice.boundary(a, i)) ++i;
  return i;
}
}  // namespace grid_dda_detail

// visit(const DdaCell&) -> bool (true stops the walk) or DdaAction.
template <class Visit>
void walkGridCells(const GridLattice& lattice, const CellRange& range, const Ray& ray, Visit&& visit) {
  if (range.isEmpty() || !isFinite(ray.origin) || !isFinite(ray.direction)) return;
  double tEnter = ray.tMin, tExit = ray.tMax;
  if (!(tEnter <= tExit)) return;

  double origin[3], tAnchor[3], tStep[3], nextT[3];
  int anchor[3], step[3];
  // Where the ray crosses the lower face of cell index i along axis a,
  // counted from the anchor plane (inlined: the walk's innermost step).
  const auto boundaryT = [&](int a, int i) __attribute__((always_inline)) {
    return tAnchor[a] + double(i - anchor[a]) * tStep[a];
  };
  // Clip to the range's box with the same boundary expression the steps use,
  // so the last cell's exit along an axis equals the clip exactly.
  for (int a = 0; a < 3; ++a) {
    origin[a] = double(ray.origin[a]);
    if (ray.direction[a] == 0.0f) {
      step[a] = 0;
      anchor[a] = 0;
      tAnchor[a] = tStep[a] = 0.0;
      if (origin[a] < lattice.boundary(a, range.lo[a]) || origin[a] > lattice.boundary(a, range.hi[a] + 1)) return;
      continue;
    }
    step[a] = ray.direction[a] > 0.0f ? 1 : -1;
    const double invDirection = 1.0 / double(ray.direction[a]);
    anchor[a] = isNegligibleDirection(ray.direction[a]) ? grid_dda_detail::nearestPlane(lattice, range, a, origin[a]) : 0;
    tAnchor[a] = (lattice.boundary(a, anchor[a]) - origin[a]) * invDirection;
    tStep[a] = lattice.cellSize()[a] * invDirection;
    double tNear = boundaryT(a, range.lo[a]);
    double tFar = boundaryT(a, range.hi[a] + 1);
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
    nextT[a] = step[a] == 0 ? kInfinity : boundaryT(a, c.cell[a] + (step[a] > 0 ? 1 : 0));
  }

  // Where the ray crosses the boundary of cell index i along axis a on its
  // way out (its far face in the step direction).
  const auto exitBoundaryT = [&](int a, int i) __attribute__((always_inline)) {
    return boundaryT(a, i + (step[a] > 0 ? 1 : 0));
  };

  for (;;) {
    const int axis = nextT[0] < nextT[1] ? (nextT[0] < nextT[2] ? 0 : 2) : (nextT[1] < nextT[2] ? 1 : 2);
    c.exitT = nextT[axis] < tExit ? nextT[axis] : tExit;
    DdaAction action;
    if constexpr (std::is_same_v<std::invoke_result_t<Visit&, const DdaCell&>, bool>)
      action.stopWalk = visit(std::as_const(c));
    else
      action = visit(std::as_const(c));
    if (action.stopWalk) return;

    if (action.skipShift > 0) {
      // The block's cells along each axis, within the range; its exit is the
      // first far face the ray reaches.
      glm::ivec3 blockLo, blockHi;
      int exitAxis = -1;
      double blockExitT = tExit;
      for (int a = 0; a < 3; ++a) {
        blockLo[a] = std::max((c.cell[a] >> action.skipShift) << action.skipShift, range.lo[a]);
        blockHi[a] = std::min(blockLo[a] | ((1 << action.skipShift) - 1), range.hi[a]);
        if (step[a] == 0) continue;
        const double t = exitBoundaryT(a, step[a] > 0 ? blockHi[a] : blockLo[a]);
        if (t < blockExitT) {
          blockExitT = t;
          exitAxis = a;
        }
      }
      if (exitAxis < 0) return;  // the block reaches past the end of the ray
      // The cell entered at blockExitT: one past the block along the exit
      // axis; along the others, the cell whose entry t is <= blockExitT < its
      // exit t, found from the position and settled by those same t values.
      const double tCross = std::max(blockExitT, tEnter);
      for (int a = 0; a < 3; ++a) {
        if (a == exitAxis) {
          c.cell[a] = step[a] > 0 ? blockHi[a] + 1 : blockLo[a] - 1;
        } else if (step[a] != 0) {
          int i = std::clamp(lattice.cellCoordinate(a, origin[a] + tCross * double(ray.direction[a])), blockLo[a],
                             blockHi[a]);
          while (i != (step[a] > 0 ? blockLo[a] : blockHi[a]) && exitBoundaryT(a, i - step[a]) > tCross) i -= step[a];
          while (i != (step[a] > 0 ? blockHi[a] : blockLo[a]) && exitBoundaryT(a, i) <= tCross) i += step[a];
          c.cell[a] = i;
        }
        if (step[a] != 0) nextT[a] = exitBoundaryT(a, c.cell[a]);
      }
      c.axis = -1;  // a jump: the visitor sees it as a fresh start
      c.step = 0;
      continue;
    }

    // At the range's last cell along `axis`, nextT equals that axis's clip,
    // which is >= tExit: the walk ends without looking at indices.
    if (nextT[axis] >= tExit) return;
    c.cell[axis] += step[axis];
    c.axis = axis;
    c.step = step[axis];
    nextT[axis] = exitBoundaryT(axis, c.cell[axis]);
  }
}

}  // namespace hgrid
