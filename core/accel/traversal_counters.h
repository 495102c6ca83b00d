// What one query cost, for the cost heat maps, `hgrid bench` and the tests
// that pin a traversal's order. Counting is chosen per query (a counters
// pointer, or none): the structures turn it into a template parameter once
// per ray, so the loops that do not count carry no test for it.
#pragma once

#include <cstdint>

namespace hgrid {

struct TraversalCounters {
  std::uint64_t cellsVisited = 0;       // grid cells at every level, or BVH nodes
  std::uint64_t leafSteps = 0;          // grids: cells of the leaf walk (3D-DDA steps and jumps)
  std::uint64_t objectsTested = 0;      // primitive intersection tests
  std::uint64_t duplicatesSkipped = 0;  // candidates the mailbox recognised and skipped
  std::uint64_t retests = 0;            // objects tested again in one ray: the mailbox had forgotten them

  TraversalCounters& operator+=(const TraversalCounters& o) {
    cellsVisited += o.cellsVisited;
    leafSteps += o.leafSteps;
    objectsTested += o.objectsTested;
    duplicatesSkipped += o.duplicatesSkipped;
    retests += o.retests;
    return *this;
  }
};

// f.template operator()<true>() when there are counters to fill, else
// <false>(): the one branch per query that lets the loops below it count
// with `if constexpr`.
template <class F>
decltype(auto) dispatchCounting(const TraversalCounters* counters, F&& f) {
  return counters ? f.template operator()<true>() : f.template operator()<false>();
}

}  // namespace hgrid
