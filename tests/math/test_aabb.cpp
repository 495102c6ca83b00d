#include <catch2/catch.hpp>

#include "math/aabb.h"

using namespace hgrid;

namespace {
bool slabs(const Aabb& box, const Ray& r, float& t0, float& t1) {
  return intersectSlabs(box, TraceRay(r), r.tMin, r.tMax, t0, t1);
}
}  // namespace

TEST_CASE("Slab test: ray through the box gives the exact entry and exit", "[math][aabb]") {
  const Aabb box{{-1, -1, -1}, {1, 1, 1}};
  float t0, t1;
  REQUIRE(slabs(box, Ray{{-3, 0, 0}, {1, 0, 0}}, t0, t1));
  CHECK(t0 == 2.0f);
  CHECK(t1 >= 4.0f);
  CHECK(t1 <= 4.0f * (1 + 4 * gamma(3)));
}

TEST_CASE("Slab test: zero, negative zero and denormal direction components", "[math][aabb][numerics]") {
  const Aabb box{{0, 0, 0}, {1, 1, 1}};
  float t0, t1;
  const float denormal = 1e-40f;
  for (float dz : {0.0f, -0.0f, denormal, -denormal}) {
    INFO("dz = " << dz);
    // Origin exactly on the box face z = 0, travelling along x inside the face.
    REQUIRE(slabs(box, Ray{{-1, 0.5f, 0.0f}, {1, 0, dz}}, t0, t1));
    CHECK(t0 == 1.0f);
    CHECK(t1 >= 2.0f);
    // Parallel to the face, or moving 1e-40 per unit t, outside the slab:
    // it reaches no farther than 1e-40 FLT_MAX = 0.034 from it.
    CHECK_FALSE(slabs(box, Ray{{-1, 0.5f, -0.25f}, {1, 0, dz}}, t0, t1));
    // On the far face z = 1 as well.
    REQUIRE(slabs(box, Ray{{-1, 0.5f, 1.0f}, {1, 0, dz}}, t0, t1));
  }
}

TEST_CASE("Slab test: a denormal component reaches a face a few denormals away", "[math][aabb][numerics]") {
  // Found by fuzz_edits: a box on the plane z = 0, two denormals thick, and a
  // ray three denormals above it moving down two denormals per unit t. It
  // enters the box at t = 1 and leaves it at t = 2 (through the bottom face
  // and the side x = 1 at once); the planes' own t overflow float.
  const float denorm = std::numeric_limits<float>::denorm_min();
  const Aabb box{{-1.0f, -1.0f, -denorm}, {1.0f, 1.0f, denorm}};
  const Ray down{{0.0f, 0.0f, 3.0f * denorm}, {0.5f, 0.0f, -2.0f * denorm}};
  float t0, t1;
  REQUIRE(slabs(box, down, t0, t1));
  CHECK(t0 <= 1.0f);
  CHECK(t1 >= 2.0f);
  // Until t = 0.4 it stays above the box; at t = 1 it touches it.
  CHECK_FALSE(intersectSlabs(box, TraceRay(down), 0.0f, 0.4f, t0, t1));
  CHECK(intersectSlabs(box, TraceRay(down), 0.0f, 1.0f, t0, t1));
  // Moving up, only the bound on t stops it: the reach is symmetric.
  const Ray up{down.origin, -down.direction};
  CHECK_FALSE(intersectSlabs(box, TraceRay(up), 0.0f, 0.4f, t0, t1));
}

TEST_CASE("Slab test: a ray along a box edge and through a corner touches it", "[math][aabb][numerics]") {
  const Aabb box{{0, 0, 0}, {1, 1, 1}};
  float t0, t1;
  CHECK(slabs(box, Ray{{-1, 1, 1}, {1, 0, 0}}, t0, t1));         // along the top back edge
  CHECK(slabs(box, Ray{{-1, -1, -1}, {1, 1, 1}}, t0, t1));       // through two corners
  CHECK(slabs(box, Ray{{2, -1, 0.5f}, {-1, 1, 0}}, t0, t1));     // through the edge x=1,y=0
}

TEST_CASE("Safe reciprocal stays finite and keeps the sign", "[math][numerics]") {
  CHECK(safeReciprocal(0.0f) == std::numeric_limits<float>::max());
  CHECK(safeReciprocal(-0.0f) == -std::numeric_limits<float>::max());
  CHECK(std::isfinite(safeReciprocal(1e-45f)));
  CHECK(safeReciprocal(4.0f) == 0.25f);
}

TEST_CASE("Ulp offset moves a point off the surface along the normal", "[math][numerics]") {
  for (glm::vec3 p : {glm::vec3(0.0f), glm::vec3(1e5f, -3.0f, 7.0f), glm::vec3(-2e-3f, 1e3f, -1e-7f)}) {
    const glm::vec3 n{0.0f, 0.0f, 1.0f};
    const glm::vec3 q = offsetRayOrigin(p, n);
    CHECK(q.z > p.z);
    CHECK(q.x == p.x);
    CHECK(q.y == p.y);
  }
}
