#include "accel/grid/cell_lists.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace hgrid {

template <class T>
void PooledArrays<T>::reset(std::size_t arrays) {
  // A lattice much smaller than the last one (the empty grid's default, a
  // rebuild over a shrunk scene) gives its per-array memory back.
  if (m_spans.capacity() > arrays + arrays / 2 + 64) {
    m_spans = std::vector<Span>();  // (= {} would keep the capacity)
    m_classes = std::vector<std::uint8_t>();
  }
  m_spans.assign(arrays, Span{});
  m_classes.assign(arrays, 0);
  m_pool.clear();
  m_freeBlocks = freeListsEmpty();
}

template <class T>
void PooledArrays<T>::grow(std::size_t arrays) {
  m_spans.resize(arrays);
  m_classes.resize(arrays, 0);
}

template <class T>
void PooledArrays<T>::relocate(std::uint32_t a) {
  Span& s = m_spans[a];
  const int from = m_classes[a];
  if (from + 1 >= kClasses) throw std::length_error("grid cell list longer than 2^30 entries");
  const std::uint32_t offset = takeBlock(from + 1);
  std::copy_n(m_pool.data() + s.offset, s.count, m_pool.data() + offset);
  if (from > 0) releaseBlock(from, s.offset);
  s.offset = offset;
  m_classes[a] = std::uint8_t(from + 1);
}

template <class T>
std::uint32_t PooledArrays<T>::takeBlock(int sizeClass) {
  std::uint32_t& head = m_freeBlocks[std::size_t(sizeClass)];
  if (head != kNoBlock) {
    const std::uint32_t offset = head;
    std::memcpy(&head, static_cast<const void*>(m_pool.data() + offset), sizeof(std::uint32_t));
    return offset;
  }
  const std::size_t offset = m_pool.size();
  const std::size_t end = offset + capacity(std::uint8_t(sizeClass));
  if (end > kNoBlock) throw std::length_error("grid cell lists past 2^32 entries");
  m_pool.resize(end);
  return std::uint32_t(offset);
}

template <class T>
void PooledArrays<T>::releaseBlock(int sizeClass, std::uint32_t offset) {
  std::uint32_t& head = m_freeBlocks[std::size_t(sizeClass)];
  std::memcpy(static_cast<void*>(m_pool.data() + offset), &head, sizeof(std::uint32_t));
  head = offset;
}

template class PooledArrays<CellEntry>;
template class PooledArrays<CellRef>;

void CellLists::reset(std::size_t cellCount) {
  m_cells.reset(cellCount);
  m_refs.reset(m_refs.arrayCount());
  m_brickRefs.reset(0);
  m_references = 0;
}

void CellLists::setOutside(GeometryId id, bool outside) {
  if (id >= m_refs.arrayCount()) return;
  for (const CellRef& ref : m_refs[id]) m_cells.data(ref.cell)[ref.slot].outside = outside ? 1u : 0u;
}

void CellLists::verify() const {
  std::uint64_t entries = 0;
  for (std::uint32_t c = 0; c < m_cells.arrayCount(); ++c) {
    const std::span<const CellEntry> cell = m_cells[c];
    entries += cell.size();
    for (std::uint32_t slot = 0; slot < cell.size(); ++slot) {
      const CellEntry& entry = cell[slot];
      const Refs& refs = entry.brick ? m_brickRefs : m_refs;
      const char* owner = entry.brick ? "brick " : "object ";
      HGRID_CHECK(entry.id < refs.arrayCount() && entry.refIndex < refs.size(entry.id),
                  "cell " << c << " slot " << slot << ": " << owner << entry.id << " has no back-reference "
                          << entry.refIndex);
      const CellRef ref = refs[entry.id][entry.refIndex];
      HGRID_CHECK(ref.cell == c && ref.slot == slot, "cell " << c << " slot " << slot << ": " << owner << entry.id
                                                              << "'s back-reference says cell " << ref.cell
                                                              << " slot " << ref.slot);
    }
  }
  verifyRefs(m_refs, false);
  verifyRefs(m_brickRefs, true);
  HGRID_CHECK(entries == m_references, entries << " entries, " << m_references << " counted");
}

void CellLists::verifyRefs(const Refs& refs, bool brick) const {
  const char* kind = brick ? "brick " : "object ";
  for (std::uint32_t owner = 0; owner < refs.arrayCount(); ++owner) {
    const std::span<const CellRef> places = refs[owner];
    for (std::size_t k = 0; k < places.size(); ++k) {
      const CellRef ref = places[k];
      HGRID_CHECK(ref.cell < m_cells.arrayCount() && ref.slot < m_cells.size(ref.cell) &&
                      m_cells[ref.cell][ref.slot].id == owner && bool(m_cells[ref.cell][ref.slot].brick) == brick &&
                      m_cells[ref.cell][ref.slot].refIndex == k,
                  kind << owner << "'s back-reference " << k << " (cell " << ref.cell << " slot " << ref.slot
                       << ") does not point at its entry");
      for (std::size_t j = 0; j < k; ++j)
        HGRID_CHECK(places[j].cell != ref.cell, kind << owner << " is twice in cell " << ref.cell);
    }
  }
}

}  // namespace hgrid
