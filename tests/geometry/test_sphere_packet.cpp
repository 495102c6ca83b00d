// One sphere against four rays (geometry/sphere_packet.h) lane for lane
// against the scalar intersectSphere: the same hits and bit-identical t,
// each lane over its own interval, over random spheres and rays and the
// hard cases (tangent and grazing rays, origins at the centre, on and inside
// a sphere, tiny spheres far away, huge ones, intervals cutting a sphere).
#include <catch2/catch.hpp>

#include <algorithm>
#include <utility>
#include <vector>

#include "geometry/sphere_packet.h"
#include "sphere_lane_cases.h"

using namespace hgrid;
using namespace hgrid::spheretest;

namespace {

// Every sphere against the rays, four rays at a time (lanes gathered from a
// packet in a scrambled order, some repeated, then groups of consecutive
// rays), each with its own interval from `intervals`; each lane compared
// with the scalar test. Returns the hits.
std::size_t compareLanes(const std::vector<PackedSphere>& spheres, const std::vector<Ray>& rays,
                         const std::vector<std::pair<float, float>>& intervals) {
  std::size_t hits = 0;
  for (std::size_t first = 0; first < rays.size(); first += SpherePacketRays::kCapacity) {
    const int count = int(std::min<std::size_t>(SpherePacketRays::kCapacity, rays.size() - first));
    SpherePacketRays packet;
    for (int i = 0; i < count; ++i) packet.set(i, rays[first + std::size_t(i)]);
    for (const PackedSphere& s : spheres)
      for (int g = 0; g < count; g += 3) {
        const int lanes[4] = {g, (g * 7 + 1) % count, (g + 2) % count, g};
        float tMin[4], tMax[4], t[4];
        for (int i = 0; i < 4; ++i) {
          const auto& interval = intervals[(first + std::size_t(lanes[i]) + std::size_t(i)) % intervals.size()];
          tMin[i] = interval.first;
          tMax[i] = interval.second;
        }
        const int mask = intersectSphereRays4(packet, lanes, &s.x, tMin, tMax, t);
        for (int i = 0; i < 4; ++i)
          hits += checkLane(s, rays[first + std::size_t(lanes[i])], tMin[i], tMax[i], mask >> i & 1, t[i]);
      }
    // The groups of four consecutive rays, each over its own interval.
    alignas(16) float tMin[SpherePacketRays::kCapacity], tMax[SpherePacketRays::kCapacity];
    for (int i = 0; i < SpherePacketRays::kCapacity; ++i) {
      const auto& interval = intervals[(first + std::size_t(i)) % intervals.size()];
      tMin[i] = interval.first;
      tMax[i] = interval.second;
    }
    for (const PackedSphere& s : spheres)
      for (int g = 0; g + 4 <= count; g += 4) {
        float t[4];
        const int mask = intersectSphereRayGroup(packet, g, &s.x, tMin, tMax, t);
        for (int i = 0; i < 4; ++i)
          hits += checkLane(s, rays[first + std::size_t(g + i)], tMin[g + i], tMax[g + i], mask >> i & 1, t[i]);
      }
  }
  return hits;
}

const std::vector<std::pair<float, float>> kIntervals{
    {0.0f, kInfinity}, {2.0f, 9.0f}, {0.0f, 4.0f}, {1e-4f, 1e5f}, {5.0f, kInfinity}, {3.0f, 3.0f}};

}  // namespace

TEST_CASE("sphere packet: random spheres and rays, lane for lane as the scalar test", "[geometry][sphere][simd]") {
  const SphereRayCase c = randomSphereCase(401, 48, 300);
  CHECK(compareLanes(c.spheres, c.rays, kIntervals) > 300);
}

TEST_CASE("sphere packet: hard cases, lane for lane as the scalar test", "[geometry][sphere][simd][numerics]") {
  const SphereRayCase c = hardSphereCase(402, 150);
  CHECK(compareLanes(c.spheres, c.rays, kIntervals) > 20);
}
