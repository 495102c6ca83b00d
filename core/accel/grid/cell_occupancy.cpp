#include "accel/grid/cell_occupancy.h"

#include <bit>

#include "base/check.h"

namespace hgrid {

void CellOccupancy::reset(std::vector<Level> levels, int shiftPerLevel) {
  m_levels = std::move(levels);
  m_shift = shiftPerLevel;
  m_packing.clear();
  for (const Level& level : m_levels) {
    const int bitsX = std::countr_zero(unsigned(level.resolution.x));
    const int bitsY = std::countr_zero(unsigned(level.resolution.y));
    m_packing.push_back({level.start, level.start - (m_levels.size() > 1 ? m_levels[1].start : 0), bitsX, bitsX + bitsY});
  }
  const Level& last = m_levels.back();
  const std::uint32_t total =
      last.start + std::uint32_t(last.resolution.x) * std::uint32_t(last.resolution.y) * std::uint32_t(last.resolution.z);
  m_words.assign((std::size_t(total) + 63) / 64, 0);
  m_below.assign(m_levels.size() > 1 ? total - m_levels[1].start : 0, 0);
  m_emptied.clear();
}

void CellOccupancy::countAncestors(std::uint32_t cell, std::int32_t delta) {
  const std::size_t top = m_levels.size() - 1;
  if (top == 0 || cell >= m_packing[top].start) return;  // the root level has no ancestors
  std::size_t l = 0;
  while (cell >= m_packing[l + 1].start) ++l;
  // The cell's physical coordinates at its level (power-of-two resolutions,
  // x fastest, so masks and shifts), then each parent's by a shift: level
  // l+1 has n_l >> shift cells per axis, or 1 where n_l < 2^shift, so the
  // shifted coordinates are always inside it.
  const Packing& at = m_packing[l];
  const std::uint32_t local = cell - at.start;
  std::uint32_t x = local & ((1u << at.bitsX) - 1u);
  std::uint32_t y = (local >> at.bitsX) & ((1u << (at.bitsXY - at.bitsX)) - 1u);
  std::uint32_t z = local >> at.bitsXY;
  const int shift = m_shift;
  for (std::size_t up = l + 1; up <= top; ++up) {
    x >>= shift;
    y >>= shift;
    z >>= shift;
    const Packing& parent = m_packing[up];
    HGRID_DCHECK(x < std::uint32_t(m_levels[up].resolution.x) && y < std::uint32_t(m_levels[up].resolution.y) &&
                   z < std::uint32_t(m_levels[up].resolution.z),
               "parent cell (" << x << ", " << y << ", " << z << ") outside level " << up);
    m_below[parent.belowStart + ((z << parent.bitsXY) | (y << parent.bitsX) | x)] += std::uint32_t(delta);
  }
}

}  // namespace hgrid
