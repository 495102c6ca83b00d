// What the lane-for-lane tests of the SSE sphere kernels share (one ray
// against four spheres, test_sphere_batch.cpp; one sphere against four rays,
// test_sphere_packet.cpp): the spheres as the kernels load them, the random
// and hard-case spheres and rays, and the comparison of one lane with the
// scalar intersectSphere (the same hit, a bit-identical t).
#pragma once

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/sphere.h"
#include "math/ray.h"

namespace hgrid::spheretest {

struct alignas(16) PackedSphere {
  float x, y, z, r;
};

inline glm::vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (;;) {
    const glm::vec3 v(n(rng), n(rng), n(rng));
    if (glm::dot(v, v) > 1e-6f) return glm::normalize(v);
  }
}

struct SphereRayCase {
  std::vector<PackedSphere> spheres;
  std::vector<Ray> rays;
};

// Random spheres in [-10, 10]^3; half the rays aimed at a sphere (its centre
// nudged), half anywhere; some with unnormalised directions.
inline SphereRayCase randomSphereCase(std::uint64_t seed, int sphereCount, int rayCount) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f), radius(0.01f, 3.0f);
  SphereRayCase c;
  for (int i = 0; i < sphereCount; ++i) c.spheres.push_back({u(rng), u(rng), u(rng), radius(rng)});
  for (int i = 0; i < rayCount; ++i) {
    const glm::vec3 origin(u(rng), u(rng), u(rng));
    const PackedSphere& s = c.spheres[std::size_t(i) % c.spheres.size()];
    glm::vec3 d = i % 2 ? randomUnit(rng) : glm::vec3(s.x, s.y, s.z) + 0.5f * s.r * randomUnit(rng) - origin;
    if (i % 3 == 0) d *= 7.5f;
    c.rays.push_back({origin, d});
  }
  return c;
}

// Tangent, grazing just inside and just outside, origin at the centre, on
// the surface and inside, a tiny sphere 1e5 away, a huge one, spheres behind
// the origin, and spheres and rays outside the float window (sphere.h: a
// radius of 1e-25 or 1e25, a centre 1e21 away, directions of 1e-35 and
// 1e31), which take the double path, each group of four mixing both; the
// rays from the origin along the axes and a few special directions, then
// `randomCount` random directions.
inline SphereRayCase hardSphereCase(std::uint64_t seed, int randomCount) {
  SphereRayCase c;
  c.spheres = {
      {0, 1, 5, 1},       {0, 1.0000001f, 5, 1}, {0, 0.9999999f, 5, 1}, {0, 0, 0, 1},
      {0, 0, -1, 1},      {0.2f, 0.1f, 0, 3},    {1e5f, 0, 0, 1e-2f},   {0, 0.009f, 1e5f, 1e-2f},
      {0, 0, 1e6f, 5e5f}, {0, 0, -5, 1},         {3e-3f, 0, 4, 1e-3f},  {0, 0, 2, 1e-30f},
      {0, 0, 3, 1e-25f},  {0, 0, 5, 1},          {0, 0, 1e21f, 1e20f},  {0, 0, 0, 1},
      {0, 0, 0, 1e25f},   {0, 1, 5, 1},          {0, 1e-20f, 4, 1e-20f}, {0, 0, -1, 1},
  };
  c.rays = {{{0, 0, 0}, {0, 0, 1}},      {{0, 0, 0}, {1, 0, 0}},      {{0, 0, 0}, {0, 0, -1}},
            {{0, 0, 0}, {0, 1, 0}},      {{0, 0, -1e-7f}, {0, 0, 1}}, {{0, 0.009f, 0}, {1, 0, 0}},
            {{0, 0, 0}, {1e-20f, 0, 1}}, {{0, 0, 0}, {0, 1e-3f, 1}},  {{0, 2, 0}, {0, 0, 1}},
            {{0, 0, 0}, {0, 0, 1e-35f}}, {{0, 0, 0}, {0, 0, 1e31f}},  {{1e-3f, 0, -1}, {0, 0, 5e14f}}};
  std::mt19937_64 rng(seed);
  for (int i = 0; i < randomCount; ++i) c.rays.push_back({{0, 0, 0}, randomUnit(rng)});
  return c;
}

// One lane's answer against the scalar test over (tMin, tMax); true when the
// scalar test hits.
inline bool checkLane(const PackedSphere& s, const Ray& ray, float tMin, float tMax, bool laneHit, float laneT) {
  float scalarT = 0.0f;
  const bool scalarHit = intersectSphere(glm::vec3(s.x, s.y, s.z), s.r, ray, tMin, tMax, scalarT);
  INFO("sphere (" << s.x << ", " << s.y << ", " << s.z << ") r " << s.r << ", ray from (" << ray.origin.x << ", "
                  << ray.origin.y << ", " << ray.origin.z << ") along (" << ray.direction.x << ", "
                  << ray.direction.y << ", " << ray.direction.z << ") in (" << tMin << ", " << tMax << ")");
  REQUIRE(laneHit == scalarHit);
  if (scalarHit) CHECK(std::bit_cast<std::uint32_t>(laneT) == std::bit_cast<std::uint32_t>(scalarT));
  return scalarHit;
}

}  // namespace hgrid::spheretest
