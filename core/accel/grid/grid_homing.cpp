#include "accel/grid/grid_homing.h"

#include <algorithm>
#include <bit>
#include <cstdint>

#include <glm/geometric.hpp>

namespace hgrid {

namespace {
// floor(log_b(x)) for b = 2^shift and x >= 1: the binary exponent of x, exact
// (no log() rounding at powers of b), and large but finite for x = inf.
int floorLogPowerOfTwo(double x, int shift) {
  return (int(std::bit_cast<std::uint64_t>(x) >> 52) - 1023) / shift;
}
}  // namespace

int homeLevel(const HomingRule& rule, const GridLattice& leaf, const Aabb& box, const CellRange& leafRange) {
  const int top = rule.levels.count - 1;
  if (top <= 0) return 0;
  const int shift = rule.levels.shiftPerLevel;
  const glm::dvec3 extent = glm::dvec3(box.hi) - glm::dvec3(box.lo);
  // The paper's heuristic: grid diagonal / object diagonal says how many
  // levels below the root the object belongs. With k cells per axis allowed,
  // the object may be k - 1 cells wide: its diagonal is measured against
  // cells that much smaller.
  const int k = rule.cellsPerAxis;
  int level = 0;
  const double diagonal = glm::length(extent) / double(k - 1);
  if (diagonal > 0.0) {
    const double ratio = rule.physicalDiagonal / diagonal;
    const int below = ratio <= 1.0 ? 0 : floorLogPowerOfTwo(ratio, shift);
    level = std::clamp(rule.levels.fullDepth - below, 0, top);
  }
  // Raise it until no axis extent exceeds k - 1 cells: then the object
  // overlaps at most k cells per axis, k^3 in all, whatever its size.
  const auto fits = [&](int l) {
    const glm::dvec3 cell = levelCellSize(leaf, shift, l);
    const glm::ivec3 cells = leafRange.shifted(shift * l).size();
    for (int a = 0; a < 3; ++a)
      if (extent[a] > double(k - 1) * cell[a] || cells[a] > k) return false;
    return true;
  };
  while (level < top && !fits(level)) ++level;
  return level;
}

}  // namespace hgrid
