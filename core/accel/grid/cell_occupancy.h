// Which grid cells hold anything, for the traversal of the interactive and
// hierarchical grids. Two things per cell of a stack of levels:
//  * one bit: the cell holds an object. Traversal reads this compact array
//    (a few hundred KB for millions of cells, so it stays in cache) and
//    touches a cell's list only when the bit is set; without it every
//    visited cell cost a likely cache miss on the list header, which
//    dominated the hierarchical grid's profile;
//  * for cells above the leaves, how many occupied cells lie below them at
//    lower levels. A cell with none below is empty space for every level
//    under it, so the traversal can step over the whole cell at once instead
//    of leaf by leaf (grid_dda.h, skip).
// Levels are power-of-two lattices whose cell at level l+1 covers 2^shift
// cells per axis of level l (wrapped_grid.h); the physical parent of a
// physical cell is its coordinates shifted right. The counts change only
// when a bit flips, at most (levels - 1) increments per written cell: a
// constant per insert, whatever the object's size. A cell a removal empties
// is cleared only at the next flush, if it is still empty then: the paper's
// update, a remove and an insert into the same cells, then flips no bit and
// changes no count. In between, a set bit over an empty cell and counts
// that are too high only cost the traversal a look, never a hit.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "base/check.h"

namespace hgrid {

class CellOccupancy {
 public:
  struct Level {
    std::uint32_t start = 0;  // first cell of the level in the shared numbering
    glm::ivec3 resolution{1};  // powers of two when there is more than one level
  };

  // All cells empty. With a single level there are no counts.
  void reset(std::vector<Level> levels, int shiftPerLevel);

  bool test(std::uint32_t cell) const { return (m_words[cell >> 6] >> (cell & 63)) & 1u; }
  // Inline, as the edit path calls them once per written cell: the counts
  // change only when a bit flips, and there are none with a single level.
  void set(std::uint32_t cell) {
    std::uint64_t& word = m_words[cell >> 6];
    const std::uint64_t bit = std::uint64_t(1) << (cell & 63);
    if (word & bit) return;
    word |= bit;
    if (hasCountsAbove()) countAncestors(cell, +1);
  }
  void clear(std::uint32_t cell) {
    std::uint64_t& word = m_words[cell >> 6];
    const std::uint64_t bit = std::uint64_t(1) << (cell & 63);
    if (!(word & bit)) return;
    word &= ~bit;
    if (hasCountsAbove()) countAncestors(cell, -1);
  }
  // A cell that was emptied: cleared by the next flush unless it fills
  // again first.
  void clearLater(std::uint32_t cell) { m_emptied.push_back(cell); }
  // Clear the emptied cells that are still empty (isEmpty(cell)).
  template <class IsEmpty>
  void flush(IsEmpty&& isEmpty) {
    for (std::uint32_t cell : m_emptied)
      if (isEmpty(cell)) clear(cell);
    m_emptied.clear();
  }

  // Occupied cells below a cell of level >= 1 (cell in the shared numbering).
  std::uint32_t occupiedBelow(std::uint32_t cell) const { return m_below[cell - m_levels[1].start]; }
  bool hasCountsAbove() const { return m_levels.size() > 1; }

  // Throws CheckFailure unless, once flushed, a cell's bit is set exactly
  // when !isEmpty(cell), and each count above the leaves equals a recount of
  // the set bits below it. O(cells x levels).
  template <class IsEmpty>
  void verify(IsEmpty&& isEmpty) const;

  std::uint64_t memoryBytes() const {
    return m_words.capacity() * sizeof(std::uint64_t) + m_below.capacity() * sizeof(std::uint32_t) +
           m_emptied.capacity() * sizeof(std::uint32_t);
  }

 private:
  // Add delta to the counts of every ancestor of `cell`.
  void countAncestors(std::uint32_t cell, std::int32_t delta);

  std::vector<Level> m_levels;
  // Per level, when counting: where its cells start in the shared numbering
  // and in m_below, and the bits of x and of x and y in a linear index.
  struct Packing {
    std::uint32_t start = 0;
    std::uint32_t belowStart = 0;
    int bitsX = 0;
    int bitsXY = 0;
  };
  std::vector<Packing> m_packing;
  int m_shift = 1;
  std::vector<std::uint64_t> m_words;
  std::vector<std::uint32_t> m_below;  // cells of levels >= 1
  std::vector<std::uint32_t> m_emptied;  // cells to clear at the next flush, if still empty
};

template <class IsEmpty>
void CellOccupancy::verify(IsEmpty&& isEmpty) const {
  HGRID_CHECK(m_emptied.empty(), m_emptied.size() << " emptied cells wait for a flush");
  const std::uint32_t cells = m_levels.empty() ? 0 : std::uint32_t(m_words.size() * 64);
  std::vector<std::uint32_t> below(m_below.size(), 0);
  for (std::size_t l = 0; l < m_levels.size(); ++l) {
    const glm::ivec3& n = m_levels[l].resolution;
    const std::uint32_t count = std::uint32_t(n.x) * std::uint32_t(n.y) * std::uint32_t(n.z);
    for (std::uint32_t i = 0; i < count; ++i) {
      const std::uint32_t cell = m_levels[l].start + i;
      HGRID_CHECK(cell < cells, "cell " << cell << " of level " << l << " has no bit");
      HGRID_CHECK(test(cell) == !isEmpty(cell), "cell " << cell << " of level " << l << ": bit " << test(cell)
                                                           << " but the list is " << (isEmpty(cell) ? "empty" : "not empty"));
      if (!test(cell) || !hasCountsAbove()) continue;
      // Every ancestor, as countAncestors counts it.
      std::uint32_t x = i % std::uint32_t(n.x), y = i / std::uint32_t(n.x) % std::uint32_t(n.y),
                    z = i / (std::uint32_t(n.x) * std::uint32_t(n.y));
      for (std::size_t up = l + 1; up < m_levels.size(); ++up) {
        x >>= m_shift;
        y >>= m_shift;
        z >>= m_shift;
        const Packing& parent = m_packing[up];
        ++below[parent.belowStart + ((z << parent.bitsXY) | (y << parent.bitsX) | x)];
      }
    }
  }
  for (std::size_t k = 0; k < below.size(); ++k)
    HGRID_CHECK(below[k] == m_below[k], "occupied count " << k << " is " << m_below[k] << ", a recount gives " << below[k]);
}

}  // namespace hgrid
