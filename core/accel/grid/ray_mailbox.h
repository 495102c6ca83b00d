// A tiny per-ray memory of the objects already intersected, so an object
// referenced from several cells (or, wrapped, from one physical cell seen as
// several logical ones) is tested once per ray. Every test uses the ray's
// whole interval (tMin, best t), so a skipped retest can never find a closer
// hit: the mailbox only saves work. It lives on the stack: no allocation per
// ray, and queries stay const and thread-safe.
//
// When a query counts (traversal_counters.h), the mailbox also keeps every id
// tested, so it can tell a duplicate it caught from one it had forgotten.
#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "accel/traversal_counters.h"
#include "geometry/hit.h"

namespace hgrid {

template <bool kCount = false>
class RayMailbox {
 public:
  // Direct-mapped: id's slot is a multiplicative hash of it, so a lookup is
  // one compare whatever the size; two ids sharing a slot evict each other,
  // which costs a retest, never a hit. 32 slots (128 bytes to clear per ray)
  // hold the tens of candidates a ray meets in a crowded scene.
  static constexpr int kSlotBits = 5;

  explicit RayMailbox(TraversalCounters* counters = nullptr) : m_counters(counters) {
    std::ranges::fill(m_ids, kInvalidGeometry);
  }

  // True when id was tested recently; otherwise remembers it and says false.
  bool testedBefore(GeometryId id) {
    GeometryId& slot = m_ids[(id * 0x9E3779B1u) >> (32 - kSlotBits)];
    if (slot == id) {
      if constexpr (kCount) ++m_counters->duplicatesSkipped;
      return true;
    }
    slot = id;
    if constexpr (kCount) {
      if (std::ranges::find(m_everyId, id) != m_everyId.end())
        ++m_counters->retests;
      else
        m_everyId.push_back(id);
    }
    return false;
  }

 private:
  struct Nothing {};
  GeometryId m_ids[1 << kSlotBits];
  TraversalCounters* m_counters;
  [[no_unique_address]] std::conditional_t<kCount, std::vector<GeometryId>, Nothing> m_everyId;
};

}  // namespace hgrid
