// Per-cell dynamic object lists with back-references, the storage of the
// interactive and hierarchical grids (paper, sections 3 and 4). Each cell
// holds a small array of entries; each object keeps the list of (cell, slot)
// places it was written to, and each entry knows which of its object's
// back-references points at it. Removing an object is then O(cells of that
// object): swap the cell's last entry into the freed slot and fix that
// entry's back-reference. Entries carry the paper's "outside" tag, set for
// objects not contained in the physical box, so traversal can skip them
// without looking anything else up.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "geometry/hit.h"

namespace hgrid {

struct CellEntry {
  ObjectId id = kInvalidObject;
  std::uint32_t refIndex : 31;  // which of the object's back-references is this entry
  std::uint32_t outside : 1;    // object not contained in the physical box
};

class CellLists {
 public:
  // Empty cells, no objects (per-object tables keep their capacity).
  void reset(std::size_t cellCount);

  // Append id to a cell and remember where. The caller never adds an object
  // to the same cell twice.
  void add(ObjectId id, std::uint32_t cell, bool outside);
  // Take id out of every cell it was added to.
  void removeAll(ObjectId id);

  std::span<const CellEntry> cell(std::uint32_t c) const { return m_cells[c]; }
  std::size_t cellCount() const { return m_cells.size(); }
  std::size_t cellsOf(ObjectId id) const { return id < m_refs.size() ? m_refs[id].size() : 0; }
  std::uint64_t references() const { return m_references; }
  std::uint64_t memoryBytes() const;

 private:
  struct CellRef {
    std::uint32_t cell;
    std::uint32_t slot;
  };

  std::vector<std::vector<CellEntry>> m_cells;
  std::vector<std::vector<CellRef>> m_refs;  // per object id
  std::uint64_t m_references = 0;
};

}  // namespace hgrid
