#include <catch2/catch.hpp>

#include <random>

#include <glm/geometric.hpp>

#include "geometry/input_check.h"
#include "geometry/mesh_asset.h"
#include "geometry/triangle.h"

using namespace hgrid;

namespace {
bool hitTri(const Triangle& tri, const Ray& r, TriangleHit& h) {
  return intersectTriangle(tri, TraceRay(r), r.tMin, r.tMax, h);
}
}  // namespace

TEST_CASE("Triangle: hit distance and barycentrics against the closed form", "[geometry][triangle]") {
  const Triangle tri = makeTriangle({0, 0, 2}, {1, 0, 2}, {0, 1, 2});
  TriangleHit h;
  REQUIRE(hitTri(tri, Ray{{0.25f, 0.5f, 0}, {0, 0, 1}}, h));
  CHECK(h.t == Approx(2.0f));
  CHECK(h.u == Approx(0.25f));
  CHECK(h.v == Approx(0.5f));
  // Both faces.
  REQUIRE(hitTri(tri, Ray{{0.25f, 0.25f, 4}, {0, 0, -1}}, h));
  CHECK(h.t == Approx(2.0f));
  CHECK_FALSE(hitTri(tri, Ray{{0.75f, 0.75f, 0}, {0, 0, 1}}, h));
}

TEST_CASE("Triangle: hits do not depend on the direction's length, refused within rounding or not",
          "[geometry][triangle][numerics]") {
  // The bound on t's rounding error under which a hit is refused is in units
  // of t: a direction s times longer halves nothing but t, by s. Found by
  // fuzz_edits: in the space of a mesh instance scaled by 1e5 a ray's
  // direction is 1e-5 long, and a bound taken from the scaled coordinates
  // refused its hits at t = 1e4. Each ray towards the interior from 0.1 to
  // 3 away, with a unit direction, must hit at s times less t when its
  // direction is s times longer, for s from 1e-7 to 1e7 (and 1e30: the
  // shear's share of the bound is that of the shear factors, not of the
  // scaled distance, which would refuse every hit from far away).
  const Triangle tri = makeTriangle({-1.0f, -1.0f, 0.3f}, {1.5f, -0.8f, -0.2f}, {0.1f, 1.2f, 0.1f});
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), distance(0.1f, 3.0f);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const float b1 = 0.1f + 0.8f * u(rng), b2 = (0.9f - b1) * u(rng);
    const glm::vec3 target = tri.v0 + b1 * (tri.v1 - tri.v0) + b2 * (tri.v2 - tri.v0);
    const glm::vec3 d = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f) + glm::vec3(0, 0, 0.7f));
    const glm::vec3 origin = target - distance(rng) * d;
    TriangleHit unit;
    REQUIRE(hitTri(tri, Ray{origin, d}, unit));
    for (float s : {1e-7f, 1e-5f, 1e-3f, 1e3f, 1e5f, 1e7f, 1e30f}) {
      INFO("ray " << i << ", direction " << s << " long");
      TriangleHit scaled;
      REQUIRE(hitTri(tri, Ray{origin, s * d}, scaled));
      CHECK(scaled.t * s == Approx(unit.t).epsilon(1e-5));
      ++checked;
    }
  }
  CHECK(checked == 3500);
}

TEST_CASE("Triangle: degenerate triangles are never hit", "[geometry][triangle][numerics]") {
  TriangleHit h;
  CHECK_FALSE(hitTri(makeTriangle({0, 0, 1}, {1, 0, 1}, {2, 0, 1}), Ray{{1, 0, 0}, {0, 0, 1}}, h));  // collinear
  CHECK_FALSE(hitTri(makeTriangle({0, 0, 1}, {0, 0, 1}, {0, 0, 1}), Ray{{0, 0, 0}, {0, 0, 1}}, h));  // a point
  // A ray in the triangle's own plane.
  CHECK_FALSE(hitTri(makeTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), Ray{{-1, 0.2f, 0}, {1, 0, 0}}, h));
}

TEST_CASE("Triangle: a ray through the shared edge hits exactly one side or both, never neither",
          "[geometry][triangle][numerics]") {
  // Two triangles sharing the edge (0,0)-(1,1) at z = 1.
  const Triangle a = makeTriangle({0, 0, 1}, {1, 0, 1}, {1, 1, 1});
  const Triangle b = makeTriangle({0, 0, 1}, {1, 1, 1}, {0, 1, 1});
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const float s = u(rng);
    const glm::vec3 onEdge{s, s, 1.0f};
    const glm::vec3 origin{u(rng) * 4 - 2, u(rng) * 4 - 2, -1.0f};
    const Ray r{origin, onEdge - origin};
    TriangleHit ha, hb;
    INFO("s = " << s);
    CHECK((hitTri(a, r, ha) || hitTri(b, r, hb)));
  }
  // Through the shared vertex.
  TriangleHit h;
  const Ray r{{0.3f, -0.7f, -2.0f}, glm::vec3(0, 0, 1) - glm::vec3(0.3f, -0.7f, -2.0f)};
  CHECK((hitTri(a, r, h) || hitTri(b, r, h)));
}

TEST_CASE("Triangle: every ray from inside a closed tessellated sphere hits it", "[geometry][triangle][numerics]") {
  const MeshAsset m = makeUvSphereMesh({0.5f, -0.25f, 2.0f}, 1.5f, 24, 48);
  const glm::vec3 inside{0.5f, -0.25f, 2.0f};
  std::vector<glm::vec3> targets;
  // Aim at every vertex and the midpoint of every edge: the hardest directions.
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Triangle tri = m.triangle(t);
    targets.insert(targets.end(), {tri.v0, 0.5f * (tri.v0 + tri.v1), 0.5f * (tri.v1 + tri.v2)});
  }
  std::size_t holes = 0;
  for (const glm::vec3& target : targets) {
    const TraceRay ray(Ray{inside, target - inside});
    bool hit = false;
    for (std::size_t t = 0; t < m.triangleCount() && !hit; ++t) {
      TriangleHit h;
      hit = intersectTriangle(m.triangle(t), ray, 0.0f, kInfinity, h);
    }
    if (!hit) ++holes;
  }
  CHECK(holes == 0);
}

TEST_CASE("Triangle: NaN and Inf vertices are rejected at construction", "[geometry][triangle][input]") {
  CHECK_THROWS_AS(makeTriangle({0, 0, 0}, {std::nanf(""), 0, 0}, {0, 1, 0}), InvalidGeometry);
  CHECK_THROWS_WITH(makeTriangle({0, 0, 0}, {1, 0, 0}, {0, -kInfinity, 0}), Catch::Contains("vertex 2"));
}
