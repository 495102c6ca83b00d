// The four-wide sphere test (geometry/sphere_batch.h) lane for lane against
// the scalar intersectSphere: the same hits and bit-identical t, over random
// spheres and rays and over the hard cases (tangent and grazing rays, an
// origin inside, on or at the centre of a sphere, tiny spheres far away, huge
// ones, tMin and tMax cutting through a sphere).
#include <catch2/catch.hpp>

#include <vector>

#include "geometry/sphere_batch.h"
#include "sphere_lane_cases.h"

using namespace hgrid;
using namespace hgrid::spheretest;

namespace {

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
      for (int i = 0; i < 4; ++i) hits += checkLane(spheres[first + std::size_t(i)], ray, tMin, tMax, mask >> i & 1, t[i]);
    }
  }
  return hits;
}

}  // namespace

TEST_CASE("sphere batch: random spheres and rays, lane for lane as the scalar test", "[geometry][sphere][simd]") {
  const SphereRayCase c = randomSphereCase(301, 64, 400);
  CHECK(compareLanes(c.spheres, c.rays, 0.0f, kInfinity) > 400);  // 569 of the 25,600 pairs hit
  // A window cutting through spheres: near roots outside it, far ones in.
  CHECK(compareLanes(c.spheres, c.rays, 2.0f, 9.0f) > 40);  // 58 hit
}

TEST_CASE("sphere batch: hard cases, lane for lane as the scalar test", "[geometry][sphere][simd][numerics]") {
  const SphereRayCase c = hardSphereCase(302, 200);
  CHECK(compareLanes(c.spheres, c.rays, 0.0f, kInfinity) > 20);
  CHECK(compareLanes(c.spheres, c.rays, 1e-4f, 1e5f) > 10);
}
