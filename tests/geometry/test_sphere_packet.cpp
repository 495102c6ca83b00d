// One sphere against four rays (geometry/sphere_packet.h) lane for lane
// against the scalar intersectSphere: the same hits and bit-identical t,
// each lane over its own interval, over random spheres and rays and the
// hard cases (tangent and grazing rays, origins at the centre, on and inside
// a sphere, tiny spheres far away, huge ones, intervals cutting a sphere).
#include <catch2/catch.hpp>

#include <bit>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/sphere.h"
#include "geometry/sphere_packet.h"

using namespace hgrid;

namespace {

struct alignas(16) PackedSphere {
  float x, y, z, r;
};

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
        for (int i = 0; i < 4; ++i) {
          const Ray& ray = rays[first + std::size_t(lanes[i])];
          float scalarT = 0.0f;
          const bool scalarHit = intersectSphere(glm::vec3(s.x, s.y, s.z), s.r, ray, tMin[i], tMax[i], scalarT);
          INFO("sphere (" << s.x << ", " << s.y << ", " << s.z << ") r " << s.r << ", ray from (" << ray.origin.x
                          << ", " << ray.origin.y << ", " << ray.origin.z << ") along (" << ray.direction.x << ", "
                          << ray.direction.y << ", " << ray.direction.z << ") in (" << tMin[i] << ", " << tMax[i]
                          << ")");
          REQUIRE(bool(mask >> i & 1) == scalarHit);
          if (!scalarHit) continue;
          ++hits;
          CHECK(std::bit_cast<std::uint32_t>(t[i]) == std::bit_cast<std::uint32_t>(scalarT));
        }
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
        for (int i = 0; i < 4; ++i) {
          float scalarT = 0.0f;
          const bool scalarHit = intersectSphere(glm::vec3(s.x, s.y, s.z), s.r, rays[first + std::size_t(g + i)],
                                                 tMin[g + i], tMax[g + i], scalarT);
          REQUIRE(bool(mask >> i & 1) == scalarHit);
          if (!scalarHit) continue;
          ++hits;
          CHECK(std::bit_cast<std::uint32_t>(t[i]) == std::bit_cast<std::uint32_t>(scalarT));
        }
      }
  }
  return hits;
}

glm::vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (;;) {
    const glm::vec3 v(n(rng), n(rng), n(rng));
    if (glm::dot(v, v) > 1e-6f) return glm::normalize(v);
  }
}

const std::vector<std::pair<float, float>> kIntervals{
    {0.0f, kInfinity}, {2.0f, 9.0f}, {0.0f, 4.0f}, {1e-4f, 1e5f}, {5.0f, kInfinity}, {3.0f, 3.0f}};

}  // namespace

TEST_CASE("sphere packet: random spheres and rays, lane for lane as the scalar test", "[geometry][sphere][simd]") {
  std::mt19937_64 rng(401);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f), radius(0.01f, 3.0f);
  std::vector<PackedSphere> spheres;
  for (int i = 0; i < 48; ++i) spheres.push_back({u(rng), u(rng), u(rng), radius(rng)});
  std::vector<Ray> rays;
  for (int i = 0; i < 300; ++i) {
    // Half the rays aimed at a sphere (its centre nudged), half anywhere;
    // some with unnormalised directions.
    const glm::vec3 origin(u(rng), u(rng), u(rng));
    const PackedSphere& s = spheres[std::size_t(i) % spheres.size()];
    glm::vec3 d = i % 2 ? randomUnit(rng) : glm::vec3(s.x, s.y, s.z) + 0.5f * s.r * randomUnit(rng) - origin;
    if (i % 3 == 0) d *= 7.5f;
    rays.push_back({origin, d});
  }
  CHECK(compareLanes(spheres, rays, kIntervals) > 300);
}

TEST_CASE("sphere packet: hard cases, lane for lane as the scalar test", "[geometry][sphere][simd][numerics]") {
  const std::vector<PackedSphere> spheres{
      {0, 1, 5, 1},        {0, 1.0000001f, 5, 1}, {0, 0.9999999f, 5, 1}, {0, 0, 0, 1},
      {0, 0, -1, 1},       {0.2f, 0.1f, 0, 3},    {1e5f, 0, 0, 1e-2f},   {0, 0.009f, 1e5f, 1e-2f},
      {0, 0, 1e6f, 5e5f},  {0, 0, -5, 1},         {3e-3f, 0, 4, 1e-3f},  {0, 0, 2, 1e-30f},
  };
  std::vector<Ray> rays{{{0, 0, 0}, {0, 0, 1}},      {{0, 0, 0}, {1, 0, 0}},      {{0, 0, 0}, {0, 0, -1}},
                        {{0, 0, 0}, {0, 1, 0}},      {{0, 0, -1e-7f}, {0, 0, 1}}, {{0, 0.009f, 0}, {1, 0, 0}},
                        {{0, 0, 0}, {1e-20f, 0, 1}}, {{0, 0, 0}, {0, 1e-3f, 1}},  {{0, 2, 0}, {0, 0, 1}}};
  std::mt19937_64 rng(402);
  for (int i = 0; i < 150; ++i) rays.push_back({{0, 0, 0}, randomUnit(rng)});
  CHECK(compareLanes(spheres, rays, kIntervals) > 20);
}
