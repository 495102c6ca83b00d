// The cell lattice shared by the three grids (paper, sections 3 and 4): a
// regular lattice of cells laid over the physical bounding box. World
// coordinates map to LOGICAL cell indices, which may lie outside the physical
// box (negative ones included) once objects move away; logical cells map to
// PHYSICAL cells by a floor-mod per axis, the wrap-around of section 3. This
// file also holds the padded cell range an object is inserted into, and the
// choice of physical box and resolution for a set of objects. The arithmetic
// is in double so that the cell a point falls in and the boundaries the 3D-DDA
// steps across agree far more closely than the insertion margin.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include <glm/vec3.hpp>

#include "math/aabb.h"

namespace hgrid {

// Logical cell indices are clamped to this magnitude, so that an object moved
// absurdly far away cannot overflow int arithmetic (it triggers a rebuild).
inline constexpr int kMaxLogicalCell = 1 << 28;

// An inclusive box of cell indices; empty when lo > hi on some axis.
struct CellRange {
  glm::ivec3 lo{0};
  glm::ivec3 hi{-1};

  bool isEmpty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  glm::ivec3 size() const { return hi - lo + 1; }
  bool contains(const glm::ivec3& c) const {
    return c.x >= lo.x && c.y >= lo.y && c.z >= lo.z && c.x <= hi.x && c.y <= hi.y && c.z <= hi.z;
  }
  bool contains(const CellRange& r) const { return contains(r.lo) && contains(r.hi); }
  void extend(const CellRange& r);
  // The range of the ancestors `shift` bits up (floor division by 2^shift,
  // negative indices included): the same cells at a coarser level.
  CellRange shifted(int shift) const { return {lo >> shift, hi >> shift}; }
  std::uint64_t cellCount() const;
};

// i mod n in [0, n), for negative i as well: logical to physical cell.
inline int floorMod(int i, int n) {
  const int m = i % n;
  return m < 0 ? m + n : m;
}

class GridLattice {
 public:
  GridLattice() = default;
  GridLattice(const glm::dvec3& origin, const glm::dvec3& cellSize, const glm::ivec3& resolution);

  const glm::dvec3& origin() const { return m_origin; }
  const glm::dvec3& cellSize() const { return m_cellSize; }
  const glm::ivec3& resolution() const { return m_resolution; }
  std::size_t cellCount() const {
    return std::size_t(m_resolution.x) * std::size_t(m_resolution.y) * std::size_t(m_resolution.z);
  }
  CellRange physicalRange() const { return {glm::ivec3(0), m_resolution - 1}; }

  // World coordinate of the lower face of logical cell i along an axis. The
  // 3D-DDA and the logical-box clip both use this one expression.
  double boundary(int axis, int i) const { return m_origin[axis] + double(i) * m_cellSize[axis]; }
  // The logical cell holding coordinate x along an axis (floor, clamped).
  // Inline and without std::floor, which baseline x86-64 (no SSE4.1 round)
  // makes a library call: the clamped value truncated, one down for a
  // negative non-integer. Clamping first to integral bounds keeps it the
  // floor of the clamped value.
  int cellCoordinate(int axis, double x) const {
    const double c = std::clamp((x - m_origin[axis]) * m_invCellSize[axis], double(-kMaxLogicalCell),
                                double(kMaxLogicalCell));
    const int i = int(c);
    return double(i) > c ? i - 1 : i;
  }
  // The logical cells an object's box overlaps, the box padded by a margin of
  // 1e-4 of a cell plus its float rounding error, so that float error in the
  // traversal can never skip the cell that holds a hit.
  CellRange cellsOverlapping(const Aabb& box) const;

  // The physical cell of a logical one. A power-of-two count wraps with a
  // mask (two's complement makes that a floor modulo for negative indices
  // too), which spares the hierarchical grid's traversal three divisions per
  // cell: its counts are always powers of two.
  glm::ivec3 wrap(const glm::ivec3& logical) const {
    if (m_powerOfTwo) return logical & (m_resolution - 1);
    return {floorMod(logical.x, m_resolution.x), floorMod(logical.y, m_resolution.y),
            floorMod(logical.z, m_resolution.z)};
  }
  std::uint32_t linearIndex(const glm::ivec3& physical) const {
    return std::uint32_t((physical.z * m_resolution.y + physical.y) * m_resolution.x + physical.x);
  }

  // The world box covered by a range of cells, and its diagonal.
  Aabb boundsOf(const CellRange& range) const;
  double diagonalOf(const CellRange& range) const;

 private:
  glm::dvec3 m_origin{0.0};
  glm::dvec3 m_cellSize{1.0};
  glm::dvec3 m_invCellSize{1.0};
  glm::ivec3 m_resolution{1};
  bool m_powerOfTwo = true;  // every axis count a power of two
};

// How to pick the cells of a lattice fitted over a set of objects.
struct ResolutionRequest {
  int longestAxisCells = 0;       // 0: automatic, about 27 cubic cells per object over the box
  std::size_t objectCount = 0;
  std::size_t maxCells = 1u << 22;  // memory cap
  int powerOf = 0;                // if > 1, every axis count is a power of it (hgrid)
};

// The lattice over the objects' bounds: every axis given a minimum thickness
// (flat scenes), the box padded so every padded object lies inside it, and
// cells along each axis in proportion to its extent.
GridLattice fitLattice(const Aabb& objectBounds, const ResolutionRequest& request);

}  // namespace hgrid
