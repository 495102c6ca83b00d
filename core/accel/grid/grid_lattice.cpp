#include "accel/grid/grid_lattice.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace hgrid {

namespace {
// Insertion padding, as a fraction of a cell: far above the DDA's double
// rounding error, far below anything that costs traversal time.
constexpr double kCellMargin = 1e-4;
// Relative slack for the float rounding of object bounds and lattice origin.
constexpr double kCoordinateSlack = 8.0 * double(std::numeric_limits<float>::epsilon());
// Flat scenes: every axis is at least this fraction of the longest.
constexpr double kMinThickness = 1e-3;
// Physical box padding per side, as a fraction of its extent (>> kCellMargin).
constexpr double kBoxPadding = 1e-3;
// Automatic resolution: cells along the longest axis per cube root of objects.
constexpr double kCellsPerObject = 27.0;  // automatic: 3 * cbrt(N) a side for a cube
constexpr int kMaxAutoCells = 256;

int roundToPower(double target, int base) {
  if (target <= 1.0) return 1;
  const double exponent = std::round(std::log(target) / std::log(double(base)));
  int n = 1;
  for (int i = 0; i < int(exponent) && n <= kMaxLogicalCell / base; ++i) n *= base;
  return n;
}
}  // namespace

void CellRange::extend(const CellRange& r) {
  if (r.isEmpty()) return;
  if (isEmpty()) {
    *this = r;
    return;
  }
  lo = glm::min(lo, r.lo);
  hi = glm::max(hi, r.hi);
}

std::uint64_t CellRange::cellCount() const {
  if (isEmpty()) return 0;
  const glm::ivec3 s = size();
  return std::uint64_t(s.x) * std::uint64_t(s.y) * std::uint64_t(s.z);
}

GridLattice::GridLattice(const glm::dvec3& origin, const glm::dvec3& cellSize, const glm::ivec3& resolution)
    : m_origin(origin),
      m_cellSize(cellSize),
      m_invCellSize(1.0 / cellSize),
      m_resolution(resolution),
      m_powerOfTwo(std::has_single_bit(unsigned(resolution.x)) && std::has_single_bit(unsigned(resolution.y)) &&
                   std::has_single_bit(unsigned(resolution.z))) {}

CellRange GridLattice::cellsOverlapping(const Aabb& box) const {
  CellRange r;
  if (box.isEmpty()) return r;
  for (int a = 0; a < 3; ++a) {
    const double lo = box.lo[a], hi = box.hi[a];
    const double slack = kCoordinateSlack * (std::max(std::fabs(lo), std::fabs(hi)) + std::fabs(m_origin[a]));
    const double margin = kCellMargin * m_cellSize[a] + slack;
    r.lo[a] = cellCoordinate(a, lo - margin);
    r.hi[a] = cellCoordinate(a, hi + margin);
  }
  return r;
}

Aabb GridLattice::boundsOf(const CellRange& range) const {
  if (range.isEmpty()) return {};
  Aabb b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = float(boundary(a, range.lo[a]));
    b.hi[a] = float(boundary(a, range.hi[a] + 1));
  }
  return b;
}

double GridLattice::diagonalOf(const CellRange& range) const {
  if (range.isEmpty()) return 0.0;
  return glm::length(glm::dvec3(range.size()) * m_cellSize);
}

namespace {

// Cubic cells, kCellsPerObject per object over the box's volume, where an
// axis thinner than a cell counts as one cell thick (a flat scene is not a
// zero volume). The cell edge h solves h^3 * k N = prod max(extent, h);
// starting from the cube's h, the largest, the iteration only shrinks h and
// settles in a few rounds. (Leaves sized for the median object instead, up
// to 8 times the cells, made the sphereflake 12% faster and 10^4 scattered
// objects of mixed sizes 15-30% slower: not taken.)
double automaticLongestAxisCells(const glm::dvec3& extent, std::size_t objectCount) {
  const double longest = std::max({extent.x, extent.y, extent.z});
  const double cells = kCellsPerObject * double(std::max<std::size_t>(objectCount, 1));
  double h = longest / std::cbrt(cells);
  for (int round = 0; round < 32; ++round) {
    const double volume = std::max(extent.x, h) * std::max(extent.y, h) * std::max(extent.z, h);
    const double next = std::cbrt(volume / cells);
    if (next >= h * (1.0 - 1e-6)) break;
    h = next;
  }
  return longest / h;
}

}  // namespace

GridLattice fitLattice(const Aabb& objectBounds, const ResolutionRequest& request) {
  // The physical box: the objects' bounds, or a unit box when there are none.
  glm::dvec3 lo(-0.5), hi(0.5);
  if (!objectBounds.isEmpty()) {
    lo = glm::dvec3(objectBounds.lo);
    hi = glm::dvec3(objectBounds.hi);
  }
  glm::dvec3 extent = hi - lo;
  const double longest = std::max({extent.x, extent.y, extent.z});
  const double magnitude = std::max(glm::length(lo), glm::length(hi));
  // Give every axis a thickness, so a ground plane or a lone point still
  // gets cells of a sane shape.
  const double minExtent =
      longest > 0.0 ? kMinThickness * longest : std::max(kMinThickness * magnitude, 1e-20);
  for (int a = 0; a < 3; ++a) {
    if (extent[a] < minExtent) {
      const double grow = 0.5 * (minExtent - extent[a]);
      lo[a] -= grow;
      hi[a] += grow;
    }
  }
  // Pad so that every object, padded by its insertion margin, is inside.
  extent = hi - lo;
  for (int a = 0; a < 3; ++a) {
    const double pad = kBoxPadding * extent[a] + kCoordinateSlack * magnitude;
    lo[a] -= pad;
    hi[a] += pad;
  }
  extent = hi - lo;
  const double maxExtent = std::max({extent.x, extent.y, extent.z});

  // Cells along the longest axis, then the others in proportion.
  double target = request.longestAxisCells > 0
                      ? double(request.longestAxisCells)
                      : std::clamp(std::round(automaticLongestAxisCells(extent, request.objectCount)), 1.0,
                                   double(kMaxAutoCells));
  glm::ivec3 resolution(1);
  for (;;) {
    for (int a = 0; a < 3; ++a) {
      const double cells = std::max(1.0, target * extent[a] / maxExtent);
      resolution[a] = request.powerOf > 1 ? roundToPower(cells, request.powerOf)
                                          : int(std::min(std::round(cells), double(kMaxLogicalCell)));
    }
    const double total = double(resolution.x) * double(resolution.y) * double(resolution.z);
    if (total <= double(request.maxCells) || target <= 1.0) break;
    // Over the memory cap: shrink and choose again (rounding to powers may
    // need a few rounds).
    target = std::max(1.0, target * std::cbrt(double(request.maxCells) / total) * 0.95);
  }
  return GridLattice(lo, extent / glm::dvec3(resolution), resolution);
}

}  // namespace hgrid
