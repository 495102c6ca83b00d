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
  // Coherent packets (the grids' packet walk), when a batch is counted:
  std::uint64_t packets = 0;      // packets walked
  std::uint64_t slices = 0;       // slices of every level the packets walked
  std::uint64_t packetCells = 0;  // cells some ray of a packet crossed
  std::uint64_t packetTests = 0;  // objects tested against a packet's rays (one per object and cell)
  std::uint64_t rayTests = 0;     // of those, object-ray pairs
  std::uint64_t laneSlots = 0;    // lanes the packet kernels computed for them: rayTests / laneSlots is the lane fill

  TraversalCounters& operator+=(const TraversalCounters& o) {
    cellsVisited += o.cellsVisited;
    leafSteps += o.leafSteps;
    objectsTested += o.objectsTested;
    duplicatesSkipped += o.duplicatesSkipped;
    retests += o.retests;
    packets += o.packets;
    slices += o.slices;
    packetCells += o.packetCells;
    packetTests += o.packetTests;
    rayTests += o.rayTests;
    laneSlots += o.laneSlots;
    return *this;
  }
  bool operator==(const TraversalCounters&) const = default;
};

// f.template operator()<true>() when there are counters to fill, else
// <false>(): the one branch per query that lets the loops below it count
// with `if constexpr`.
template <class F>
decltype(auto) dispatchCounting(const TraversalCounters* counters, F&& f) {
  return counters ? f.template operator()<true>() : f.template operator()<false>();
}

}  // namespace hgrid
