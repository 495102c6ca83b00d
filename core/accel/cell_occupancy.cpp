#include "accel/cell_occupancy.h"

#include <bit>

#include <glm/common.hpp>

namespace hgrid {

void CellOccupancy::reset(std::vector<Level> levels, int shiftPerLevel) {
  m_levels = std::move(levels);
  m_shift = shiftPerLevel;
  m_log2Resolution.clear();
  for (const Level& level : m_levels)
    m_log2Resolution.push_back({std::countr_zero(unsigned(level.resolution.x)),
                                std::countr_zero(unsigned(level.resolution.y)),
                                std::countr_zero(unsigned(level.resolution.z))});
  const Level& last = m_levels.back();
  const std::uint32_t total =
      last.start + std::uint32_t(last.resolution.x) * std::uint32_t(last.resolution.y) * std::uint32_t(last.resolution.z);
  m_words.assign((std::size_t(total) + 63) / 64, 0);
  m_below.assign(m_levels.size() > 1 ? total - m_levels[1].start : 0, 0);
}

void CellOccupancy::countAncestors(std::uint32_t cell, std::int32_t delta) {
  if (m_levels.size() < 2 || cell >= m_levels.back().start) return;  // the root level has no ancestors
  std::size_t l = 0;
  while (l + 1 < m_levels.size() && cell >= m_levels[l + 1].start) ++l;
  // The cell's physical coordinates at its level (power-of-two resolutions,
  // x fastest, so masks and shifts), then each parent's by a shift.
  const glm::ivec3& bits = m_log2Resolution[l];
  const std::uint32_t local = cell - m_levels[l].start;
  glm::ivec3 c(int(local & ((1u << bits.x) - 1)), int((local >> bits.x) & ((1u << bits.y) - 1)),
               int(local >> (bits.x + bits.y)));
  for (std::size_t up = l + 1; up < m_levels.size(); ++up) {
    const glm::ivec3& parentBits = m_log2Resolution[up];
    c = glm::min(c >> m_shift, m_levels[up].resolution - 1);
    const std::uint32_t index = m_levels[up].start - m_levels[1].start +
                                ((std::uint32_t(c.z) << (parentBits.x + parentBits.y)) |
                                 (std::uint32_t(c.y) << parentBits.x) | std::uint32_t(c.x));
    m_below[index] += std::uint32_t(delta);
  }
}

}  // namespace hgrid
