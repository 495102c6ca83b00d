// One sphere against a packet's rays lane for lane against the scalar
// intersectSphere: the same hits and bit-identical t, each lane over its own
// interval, over random spheres and rays and the hard cases (tangent and
// grazing rays, origins at the centre, on and inside a sphere, tiny spheres
// far away, huge ones, intervals cutting a sphere). Four rays at a time
// (geometry/ray_lanes.h at SSE2's four lanes), and whole packets with some rays left out
// through the kernels of every SIMD path the CPU has
// (accel/kernels/packet_objects.h).
#include <catch2/catch.hpp>

#include <algorithm>
#include <utility>
#include <vector>

#include "accel/kernels/packet_objects.h"
#include "geometry/lanes_sse2.h"
#include "geometry/ray_lanes.h"
#include "sphere_lane_cases.h"

using namespace hgrid;
using namespace hgrid::spheretest;

namespace {

// Every sphere against the rays, in groups of four consecutive rays and
// over whole packets with a few rays left out on every SIMD path, each ray
// with its own interval from `intervals`; each lane compared with the
// scalar test. Returns the hits of the groups of four and of the packets.
std::size_t compareLanes(const std::vector<PackedSphere>& spheres, const std::vector<Ray>& rays,
                         const std::vector<std::pair<float, float>>& intervals) {
  std::size_t hits = 0;
  for (std::size_t first = 0; first < rays.size(); first += SpherePacketRays::kCapacity) {
    const int count = int(std::min<std::size_t>(SpherePacketRays::kCapacity, rays.size() - first));
    SpherePacketRays packet;
    for (int i = 0; i < count; ++i) packet.set(i, rays[first + std::size_t(i)]);
    for (int i = count; i % 16 != 0; ++i) packet.set(i, rays[first]);
    alignas(64) float tMin[SpherePacketRays::kCapacity], tMax[SpherePacketRays::kCapacity];
    for (int i = 0; i < SpherePacketRays::kCapacity; ++i) {
      const auto& interval = intervals[(first + std::size_t(i)) % intervals.size()];
      tMin[i] = interval.first;
      tMax[i] = interval.second;
    }
    for (const PackedSphere& s : spheres) {
      for (int g = 0; g + 4 <= count; g += 4) {
        float t[4];
        const int mask = intersectSphereRayLanes<lanes_sse2::Lanes>(packet, g, &s.x, tMin, tMax, 0xF, t);
        for (int i = 0; i < 4; ++i)
          hits += checkLane(s, rays[first + std::size_t(g + i)], tMin[g + i], tMax[g + i], mask >> i & 1, t[i]);
      }
      const RayMask wanted = firstRays(std::size_t(count)) & ~(RayMask(0x8421) << (first % 5));
      for (SimdPath path : availableSimdPaths()) {
        PacketObjectHits out;
        packetObjectKernels(path).sphere(packet, &s.x, wanted, tMin, tMax, out);
        CHECK((out.hit & ~wanted) == 0);
        forEachRay(wanted, [&](int r) {
          const bool hit = checkLane(s, rays[first + std::size_t(r)], tMin[r], tMax[r], out.hit >> r & 1, out.t[r]);
          hits += hit && path == SimdPath::Scalar;
        });
      }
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
