// Per-cell dynamic object lists with back-references, the storage of the
// interactive and hierarchical grids (paper, sections 3 and 4). Each cell
// holds a small array of entries; each object keeps the list of (cell, slot)
// places it was written to, and each entry knows which of its object's
// back-references points at it. Removing an object is then O(cells of that
// object): swap the cell's last entry into the freed slot and fix that
// entry's back-reference. Entries carry the paper's "outside" tag, set for
// objects not contained in the physical box, so traversal can skip them
// without looking anything else up.
//
// A hierarchical grid with bricks (grid_bricks.h) also writes its bricks to
// cells: an entry is then a brick's, its id the brick's index, and the
// brick's back-references live in a table of their own.
//
// The arrays, the cells' and the objects' alike, are blocks of one pool
// rather than a std::vector each: a cell is 9 bytes (offset, count, size
// class) instead of 24 plus a heap block, and a block an array outgrows is
// kept on a free list for the next array that grows to its size. Edits in the
// steady state, an object moved again and again, allocate nothing.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "base/check.h"
#include "geometry/hit.h"

namespace hgrid {

struct CellEntry {
  GeometryId id = kInvalidGeometry;  // the object, or the brick's index
  std::uint32_t refIndex : 30;       // which of its owner's back-references is this entry
  std::uint32_t outside : 1;         // owner not contained in the physical box
  std::uint32_t brick : 1;           // the owner is a brick
};

// Where an object was written: the cell and the entry's slot in it.
struct CellRef {
  std::uint32_t cell;
  std::uint32_t slot;
};

// Many growable arrays of T in one pool. Array a is a block of 2^(c-1)
// slots, c = its size class (0: no block yet); a full array moves to a block
// twice the size, and the old block goes onto its class's free list, linked
// through its first slot. Blocks are never shrunk: an array keeps its block
// when emptied, as a std::vector keeps its capacity.
template <class T>
class PooledArrays {
  static_assert(std::is_trivially_copyable_v<T> && sizeof(T) >= sizeof(std::uint32_t));

 public:
  // `arrays` empty arrays; the pool's capacity is kept, the per-array
  // tables' only while not far larger than needed.
  void reset(std::size_t arrays);
  // At least `arrays` arrays (the new ones empty).
  void ensure(std::size_t arrays) {
    if (arrays > m_spans.size()) grow(arrays);
  }

  std::size_t arrayCount() const { return m_spans.size(); }
  std::uint32_t size(std::uint32_t a) const { return m_spans[a].count; }
  std::span<const T> operator[](std::uint32_t a) const {
    const Span s = m_spans[a];
    return {m_pool.data() + s.offset, s.count};
  }
  T* data(std::uint32_t a) { return m_pool.data() + m_spans[a].offset; }

  // Append; returns the new element's index.
  std::uint32_t push(std::uint32_t a, const T& value) {
    Span& s = m_spans[a];
    const std::uint32_t index = s.count;
    if (index == capacity(m_classes[a])) [[unlikely]]
      relocate(a);
    m_pool[s.offset + index] = value;
    s.count = index + 1;
    return index;
  }
  void popBack(std::uint32_t a) {
    HGRID_DCHECK(m_spans[a].count > 0, "pop from empty array " << a);
    --m_spans[a].count;
  }
  void clear(std::uint32_t a) { m_spans[a].count = 0; }

  std::uint64_t memoryBytes() const {
    return m_spans.capacity() * sizeof(Span) + m_classes.capacity() * sizeof(std::uint8_t) +
           m_pool.capacity() * sizeof(T);
  }

 private:
  struct Span {
    std::uint32_t offset = 0;
    std::uint32_t count = 0;
  };
  static constexpr std::uint32_t kNoBlock = ~std::uint32_t(0);
  static constexpr int kClasses = 32;  // class 31: 2^30 slots

  static std::uint32_t capacity(std::uint8_t sizeClass) { return (std::uint32_t(1) << sizeClass) >> 1; }
  void grow(std::size_t arrays);
  void relocate(std::uint32_t a);  // move a full array to a block twice the size
  std::uint32_t takeBlock(int sizeClass);
  void releaseBlock(int sizeClass, std::uint32_t offset);

  std::vector<Span> m_spans;            // per array; read by traversal
  std::vector<std::uint8_t> m_classes;  // per array; edits only
  std::vector<T> m_pool;
  std::array<std::uint32_t, kClasses> m_freeBlocks = freeListsEmpty();

  static std::array<std::uint32_t, kClasses> freeListsEmpty() {
    std::array<std::uint32_t, kClasses> heads;
    heads.fill(kNoBlock);
    return heads;
  }
};

class CellLists {
 public:
  // Empty cells, no objects.
  void reset(std::size_t cellCount);

  // Append id to a cell and remember where. The caller never adds an object
  // to the same cell twice.
  void add(GeometryId id, std::uint32_t cell, bool outside) { addEntry(m_refs, false, id, cell, outside); }
  // The same for brick b's entry.
  void addBrick(std::uint32_t b, std::uint32_t cell, bool outside) { addEntry(m_brickRefs, true, b, cell, outside); }
  // Take id out of every cell it was added to; emptied(cell) for each cell
  // that holds nothing afterwards.
  template <class Emptied>
  void removeAll(GeometryId id, Emptied&& emptied) {
    removeEntries(m_refs, id, emptied);
  }
  void removeAll(GeometryId id) {
    removeAll(id, [](std::uint32_t) {});
  }
  template <class Emptied>
  void removeBrick(std::uint32_t b, Emptied&& emptied) {
    removeEntries(m_brickRefs, b, emptied);
  }
  // Retag every entry of id in place (it stays in the same cells).
  void setOutside(GeometryId id, bool outside);

  std::span<const CellEntry> cell(std::uint32_t c) const { return m_cells[c]; }
  std::size_t cellCount() const { return m_cells.arrayCount(); }
  // The (cell, slot) places of id's entries, in the order they were added.
  std::span<const CellRef> refsOf(GeometryId id) const {
    return id < m_refs.arrayCount() ? m_refs[id] : std::span<const CellRef>{};
  }
  std::size_t cellsOf(GeometryId id) const { return id < m_refs.arrayCount() ? m_refs.size(id) : 0; }
  std::span<const CellRef> refsOfBrick(std::uint32_t b) const {
    return b < m_brickRefs.arrayCount() ? m_brickRefs[b] : std::span<const CellRef>{};
  }
  std::uint64_t references() const { return m_references; }
  std::uint64_t memoryBytes() const {
    return m_cells.memoryBytes() + m_refs.memoryBytes() + m_brickRefs.memoryBytes();
  }
  // Throws CheckFailure unless every entry and its owner's back-reference
  // point at each other, no owner is twice in a cell, and the reference
  // count is the number of entries. O(entries).
  void verify() const;

 private:
  using Refs = PooledArrays<CellRef>;

  void addEntry(Refs& refs, bool brick, std::uint32_t owner, std::uint32_t cell, bool outside) {
    refs.ensure(std::size_t(owner) + 1);
    CellEntry entry;
    entry.id = owner;
    entry.refIndex = refs.size(owner);
    entry.outside = outside ? 1u : 0u;
    entry.brick = brick ? 1u : 0u;
    const std::uint32_t slot = m_cells.push(cell, entry);
    refs.push(owner, {cell, slot});
    ++m_references;
  }
  template <class Emptied>
  void removeEntries(Refs& refs, std::uint32_t owner, Emptied&& emptied);
  void verifyRefs(const Refs& refs, bool brick) const;

  PooledArrays<CellEntry> m_cells;  // per cell
  Refs m_refs;                      // per object id
  Refs m_brickRefs;                 // per brick
  std::uint64_t m_references = 0;
};

template <class Emptied>
void CellLists::removeEntries(Refs& refs, std::uint32_t owner, Emptied&& emptied) {
  if (owner >= refs.arrayCount()) return;
  const std::span<const CellRef> places = refs[owner];
  for (const CellRef& ref : places) {
    CellEntry* entries = m_cells.data(ref.cell);
    const std::uint32_t last = m_cells.size(ref.cell) - 1;
    HGRID_DCHECK(ref.slot <= last && entries[ref.slot].id == owner,
                 "owner " << owner << "'s back-reference to cell " << ref.cell << " slot " << ref.slot << " is stale");
    // Swap-remove, and point the moved entry's owner at its new slot (when
    // the moved entry is this owner's own, that rewrites the slot it
    // already has).
    const CellEntry moved = entries[last];
    entries[ref.slot] = moved;
    m_cells.popBack(ref.cell);
    (moved.brick ? m_brickRefs : m_refs).data(moved.id)[moved.refIndex].slot = ref.slot;
    if (last == 0) emptied(ref.cell);
  }
  m_references -= places.size();
  refs.clear(owner);
}

}  // namespace hgrid
