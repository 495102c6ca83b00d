// Where a leaf cell's ancestor is, at every level of a wrapped grid's stack
// (wrapped_grid.h): its logical coordinates, whether they lie inside the
// physical box, and its physical cell in the numbering shared by all levels.
// The traversal asks this for each level above every leaf it visits, so it
// is a compact table read with shifts and masks: the hierarchical grid's
// counts are powers of two, so wrapping is a mask (two's complement makes it
// a floor modulo for negative indices too), the inside test is "no bit
// outside the mask", and the linear index is the coordinates' bits side by
// side. A lattice of other counts (the interactive grid's single level) takes
// the general path through GridLattice.
#pragma once

#include <bit>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "accel/grid/grid_lattice.h"

namespace hgrid {

class LevelCellIndex {
 public:
  struct Cell {
    glm::ivec3 logical;
    std::uint32_t index;  // in the shared numbering
    bool insidePhysical;
  };

  void reset(const std::vector<GridLattice>& levels, const std::vector<std::uint32_t>& starts, int shiftPerLevel) {
    m_levels.clear();
    m_general = levels;
    m_powerOfTwo = true;
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const glm::ivec3& n = levels[l].resolution();
      const bool powers = std::has_single_bit(unsigned(n.x)) && std::has_single_bit(unsigned(n.y)) &&
                          std::has_single_bit(unsigned(n.z));
      m_powerOfTwo = m_powerOfTwo && powers;
      const int bitsX = std::countr_zero(unsigned(n.x)), bitsY = std::countr_zero(unsigned(n.y));
      m_levels.push_back({.shift = shiftPerLevel * int(l),
                          .mask = n - 1,
                          .bitsX = bitsX,
                          .bitsXY = bitsX + bitsY,
                          .start = starts[l]});
    }
  }

  // The ancestor at `level` of logical leaf cell `leaf`.
  Cell at(int level, const glm::ivec3& leaf) const {
    return ofLogical(level, leaf >> m_levels[std::size_t(level)].shift);
  }
  // The cell of logical coordinates `logical` at `level`.
  Cell ofLogical(int level, const glm::ivec3& logical) const {
    const Level& t = m_levels[std::size_t(level)];
    if (m_powerOfTwo) {
      const glm::ivec3 beyond = logical & ~t.mask;  // a bit set: below 0 or at n and above
      const glm::ivec3 p = logical & t.mask;
      return {logical, t.start + std::uint32_t(p.x | (p.y << t.bitsX) | (p.z << t.bitsXY)),
              (beyond.x | beyond.y | beyond.z) == 0};
    }
    const GridLattice& lattice = m_general[std::size_t(level)];
    return {logical, t.start + lattice.linearIndex(lattice.wrap(logical)), lattice.physicalRange().contains(logical)};
  }

 private:
  struct Level {
    int shift;
    glm::ivec3 mask;
    int bitsX, bitsXY;
    std::uint32_t start;
  };
  std::vector<Level> m_levels;
  std::vector<GridLattice> m_general;  // for counts that are not powers of two
  bool m_powerOfTwo = true;
};

}  // namespace hgrid
