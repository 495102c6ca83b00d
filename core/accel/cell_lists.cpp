#include "accel/cell_lists.h"

#include <cassert>

namespace hgrid {

void CellLists::reset(std::size_t cellCount) {
  m_cells.clear();
  m_cells.resize(cellCount);
  for (auto& refs : m_refs) refs.clear();
  m_references = 0;
}

void CellLists::add(ObjectId id, std::uint32_t cell, bool outside) {
  if (m_refs.size() <= id) m_refs.resize(std::size_t(id) + 1);
  auto& refs = m_refs[id];
  auto& entries = m_cells[cell];
  CellEntry entry;
  entry.id = id;
  entry.refIndex = std::uint32_t(refs.size());
  entry.outside = outside ? 1u : 0u;
  refs.push_back({cell, std::uint32_t(entries.size())});
  entries.push_back(entry);
  ++m_references;
}

void CellLists::removeAll(ObjectId id) {
  if (id >= m_refs.size()) return;
  auto& refs = m_refs[id];
  for (const CellRef& ref : refs) {
    auto& entries = m_cells[ref.cell];
    assert(ref.slot < entries.size() && entries[ref.slot].id == id);
    // Swap-remove, and point the moved entry's object at its new slot.
    const CellEntry moved = entries.back();
    entries[ref.slot] = moved;
    entries.pop_back();
    if (moved.id != id) m_refs[moved.id][moved.refIndex].slot = ref.slot;
  }
  m_references -= refs.size();
  refs.clear();
}

std::uint64_t CellLists::memoryBytes() const {
  std::uint64_t bytes = m_cells.capacity() * sizeof(m_cells[0]) + m_refs.capacity() * sizeof(m_refs[0]);
  for (const auto& entries : m_cells) bytes += entries.capacity() * sizeof(CellEntry);
  for (const auto& refs : m_refs) bytes += refs.capacity() * sizeof(CellRef);
  return bytes;
}

}  // namespace hgrid
