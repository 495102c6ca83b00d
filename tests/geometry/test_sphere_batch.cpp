// The four-wide sphere test (geometry/sphere_batch.h) lane for lane against
// the scalar intersectSphere: the same hits and bit-identical t, over random
// spheres and rays and over the hard cases (tangent and grazing rays, an
// origin inside, on or at the centre of a sphere, tiny spheres far away, huge
// ones, tMin and tMax cutting through a sphere).
#include <catch2/catch.hpp>

#include <bit>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "geometry/sphere.h"
#include "geometry/sphere_batch.h"

using namespace hgrid;

namespace {

struct alignas(16) PackedSphere {
  float x, y, z, r;
};

// Every ray against the spheres four at a time; each lane compared with the
// scalar test over the same interval. Returns the hits found.
std::size_t compareLanes(const std::vector<PackedSphere>& spheres, const std::vector<Ray>& rays, float tMin,
                         float tMax) {
  std::size_t hits = 0;
  for (const Ray& ray : rays) {
    const SphereBatchRay batchRay(ray);
    for (std::size_t first = 0; first + 4 <= spheres.size(); first += 4) {
      const float* lanes[4];
      for (int i = 0; i < 4; ++i) lanes[i] = &spheres[first + std::size_t(i)].x;
      float t[4];
      const int mask = intersectSpheres4(batchRay, lanes, tMin, tMax, t);
      for (int i = 0; i < 4; ++i) {
        const PackedSphere& s = spheres[first + std::size_t(i)];
        float scalarT = 0.0f;
        const bool scalarHit = intersectSphere(glm::vec3(s.x, s.y, s.z), s.r, ray, tMin, tMax, scalarT);
        INFO("sphere (" << s.x << ", " << s.y << ", " << s.z << ") r " << s.r << ", ray from (" << ray.origin.x
                        << ", " << ray.origin.y << ", " << ray.origin.z << ") along (" << ray.direction.x << ", "
                        << ray.direction.y << ", " << ray.direction.z << ")");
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

}  // namespace

TEST_CASE("sphere batch: random spheres and rays, lane for lane as the scalar test", "[geometry][sphere][simd]") {
  std::mt19937_64 rng(301);
  std::uniform_real_distribution<float> u(-10.0f, 10.0f), radius(0.01f, 3.0f);
  std::vector<PackedSphere> spheres;
  for (int i = 0; i < 64; ++i) spheres.push_back({u(rng), u(rng), u(rng), radius(rng)});
  std::vector<Ray> rays;
  for (int i = 0; i < 400; ++i) {
    // Half the rays aimed at a sphere (its centre nudged), half anywhere;
    // some with unnormalised directions.
    const glm::vec3 origin(u(rng), u(rng), u(rng));
    const PackedSphere& s = spheres[std::size_t(i) % spheres.size()];
    glm::vec3 d = i % 2 ? randomUnit(rng) : glm::vec3(s.x, s.y, s.z) + 0.5f * s.r * randomUnit(rng) - origin;
    if (i % 3 == 0) d *= 7.5f;
    rays.push_back({origin, d});
  }
  CHECK(compareLanes(spheres, rays, 0.0f, kInfinity) > 400);  // 569 of the 25,600 pairs hit
  // A window cutting through spheres: near roots outside it, far ones in.
  CHECK(compareLanes(spheres, rays, 2.0f, 9.0f) > 40);  // 58 hit
}

TEST_CASE("sphere batch: hard cases, lane for lane as the scalar test", "[geometry][sphere][simd][numerics]") {
  // Tangent, grazing just inside and just outside, origin at the centre, on
  // the surface and inside, a tiny sphere 1e5 away, a huge one, and spheres
  // behind the origin.
  const std::vector<PackedSphere> spheres{
      {0, 1, 5, 1},        {0, 1.0000001f, 5, 1}, {0, 0.9999999f, 5, 1}, {0, 0, 0, 1},
      {0, 0, -1, 1},       {0.2f, 0.1f, 0, 3},    {1e5f, 0, 0, 1e-2f},   {0, 0.009f, 1e5f, 1e-2f},
      {0, 0, 1e6f, 5e5f},  {0, 0, -5, 1},         {3e-3f, 0, 4, 1e-3f},  {0, 0, 2, 1e-30f},
  };
  std::vector<Ray> rays{{{0, 0, 0}, {0, 0, 1}},      {{0, 0, 0}, {1, 0, 0}},      {{0, 0, 0}, {0, 0, -1}},
                        {{0, 0, 0}, {0, 1, 0}},      {{0, 0, -1e-7f}, {0, 0, 1}}, {{0, 0.009f, 0}, {1, 0, 0}},
                        {{0, 0, 0}, {1e-20f, 0, 1}}, {{0, 0, 0}, {0, 1e-3f, 1}},  {{0, 2, 0}, {0, 0, 1}}};
  std::mt19937_64 rng(302);
  for (int i = 0; i < 200; ++i) rays.push_back({{0, 0, 0}, randomUnit(rng)});
  CHECK(compareLanes(spheres, rays, 0.0f, kInfinity) > 20);
  CHECK(compareLanes(spheres, rays, 1e-4f, 1e5f) > 10);
}
