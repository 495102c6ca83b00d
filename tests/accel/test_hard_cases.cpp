// Hard numeric cases, each a scene built to break a traversal, checked for
// every structure against brute force (and, where the answer is known in
// closed form, against that).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <glm/geometric.hpp>

#include "accel/brute_force.h"
#include "check/hit_check.h"
#include "check/ray_families.h"
#include "accel/scene_fixtures.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

std::unique_ptr<Accelerator> buildFor(const AccelConfig& config, const SceneGeometry& g) {
  auto accel = makeAccelerator(config.kind, config.settings);
  accel->build(g);
  accel->commit();
  return accel;
}

void requireAgreement(const SceneGeometry& g, const std::vector<Ray>& rays) {
  BruteForce oracle;
  oracle.build(g);
  const std::vector<Answer> expected = closestHits(oracle, rays);
  for (const AccelConfig& config : structuresUnderTest()) {
    INFO("structure: " << config.label);
    const auto accel = buildFor(config, g);
    const CheckReport r = checkAgainstAnswers(g, expected, *accel, rays, toleranceFor(config.kind));
    for (const std::string& example : r.examples) UNSCOPED_INFO(example);
    CHECK(r.mismatches == 0);
    CHECK(r.occlusionMismatches == 0);
  }
}

std::vector<Ray> allFamilies(const SceneGeometry& g, std::size_t randomCount, std::uint64_t seed) {
  std::vector<Ray> rays = randomRays(g.sceneBounds(), randomCount, seed);
  const auto hard = hardCaseRays(g, seed + 1);
  rays.insert(rays.end(), hard.begin(), hard.end());
  return rays;
}

}  // namespace

TEST_CASE("Hard cases: an empty scene is missed by every ray", "[accel][numerics]") {
  SceneGeometry g;
  const auto rays = randomRays(Aabb{glm::vec3(-1.0f), glm::vec3(1.0f)}, 1000, 1);
  for (const AccelConfig& config : structuresUnderTest()) {
    DYNAMIC_SECTION(config.label) {
      const auto accel = buildFor(config, g);
      for (const Ray& r : rays) {
        Hit h;
        REQUIRE_FALSE(accel->intersect(r, h));
        REQUIRE_FALSE(accel->occluded(r));
      }
    }
  }
}

TEST_CASE("Hard cases: a single sphere, hit at the closed-form distance", "[accel][numerics]") {
  SceneGeometry g;
  g.add(makeSphere({1, 2, 3}, 0.5f));
  for (const AccelConfig& config : structuresUnderTest()) {
    DYNAMIC_SECTION(config.label) {
      const auto accel = buildFor(config, g);
      Hit h;
      REQUIRE(accel->intersect(Ray{{1, 2, -7}, {0, 0, 1}}, h));
      CHECK(h.t == Approx(9.5f).epsilon(1e-5));
      CHECK(h.object == 0);
      CHECK_FALSE(accel->intersect(Ray{{1, 2.6f, -7}, {0, 0, 1}}, h));
    }
  }
  requireAgreement(g, allFamilies(g, 5000, 2));
}

TEST_CASE("Hard cases: every object in one cell", "[accel][numerics]") {
  SceneGeometry g;
  populate(g, {ShapeMix::Mixed, 200, 1e-3f, 1e-3f, 0.3f, 3});
  // One big object elsewhere makes the grid's cells large relative to the cluster.
  g.add(makeSphere({10, 10, 10}, 0.1f));
  requireAgreement(g, allFamilies(g, 10000, 4));
}

TEST_CASE("Hard cases: one object spanning the whole grid", "[accel][numerics]") {
  SceneGeometry g;
  populate(g, {ShapeMix::Mixed, 200, 10.0f, 1e-3f, 0.1f, 5});
  g.add(makeTriangle({-100, -100, 5}, {100, -100, 5}, {0, 150, 5}));  // a plane through everything
  g.add(makeSphere({5, 5, 5}, 50.0f));                              // every ray starts inside
  requireAgreement(g, allFamilies(g, 10000, 6));
}

TEST_CASE("Hard cases: a tiny sphere 1e5 away from the origin", "[accel][numerics]") {
  SceneGeometry g;
  g.add(makeSphere({1e5f, 0, 0}, 1e-2f));
  g.add(makeSphere({0, 0, 0}, 1.0f));
  for (const AccelConfig& config : structuresUnderTest()) {
    DYNAMIC_SECTION(config.label) {
      const auto accel = buildFor(config, g);
      Hit h;
      REQUIRE(accel->intersect(Ray{{1e5f, 0, -5}, {0, 0, 1}}, h));
      CHECK(h.object == 0);
      CHECK(h.t == Approx(5.0f - 1e-2f).epsilon(1e-4));
      // Aimed from near the origin, past the unit sphere.
      REQUIRE(accel->intersect(Ray{{0, 0, 2}, glm::vec3(1e5f, 0, -2)}, h));
      CHECK(h.object == 0);
    }
  }
  requireAgreement(g, allFamilies(g, 5000, 7));
}

TEST_CASE("Hard cases: degenerate triangles among real ones", "[accel][numerics]") {
  SceneGeometry g;
  populate(g, {ShapeMix::Triangles, 200, 10.0f, 1e-2f, 0.3f, 8});
  g.add(makeTriangle({1, 1, 1}, {2, 2, 2}, {3, 3, 3}));  // collinear
  g.add(makeTriangle({4, 4, 4}, {4, 4, 4}, {4, 4, 4}));  // a point
  g.add(makeTriangle({0, 5, 5}, {10, 5, 5}, {5, 5, 5}));  // a segment across the scene
  requireAgreement(g, allFamilies(g, 10000, 9));
}

TEST_CASE("Hard cases: from inside a closed tessellated sphere every ray hits", "[accel][numerics]") {
  const glm::vec3 centre{2.0f, 3.0f, 4.0f};
  const MeshAsset mesh = makeUvSphereMesh(centre, 2.0f, 16, 32);
  SceneGeometry asTriangles;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const Triangle tri = mesh.triangle(t);
    asTriangles.add(makeTriangle(tri.v0, tri.v1, tri.v2));
  }
  SceneGeometry asInstance;
  asInstance.add(makeMeshInstance(std::make_shared<const MeshBlas>(mesh), glm::mat4(1.0f)));
  // Aim at every vertex and edge midpoint, from the centre and from off-centre points.
  std::vector<Ray> rays;
  for (const glm::vec3& from : {centre, centre + glm::vec3(0.3f, -0.2f, 0.1f), centre + glm::vec3(0, 0, 1.0f)})
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      const Triangle tri = mesh.triangle(t);
      for (const glm::vec3& target : {tri.v0, 0.5f * (tri.v0 + tri.v1), 0.5f * (tri.v1 + tri.v2)})
        rays.push_back({from, target - from});
    }
  for (const SceneGeometry* g : {&asTriangles, &asInstance}) {
    for (const AccelConfig& config : structuresUnderTest()) {
      DYNAMIC_SECTION(config.label << (g == &asInstance ? " (instance)" : " (triangles)")) {
        const auto accel = buildFor(config, *g);
        std::size_t holes = 0;
        for (const Ray& r : rays) {
          Hit h;
          if (!accel->intersect(r, h)) ++holes;
        }
        CHECK(holes == 0);
      }
    }
  }
}

TEST_CASE("Hard cases: a ray leaving a triangle through its edge from one ulp below its plane",
          "[accel][numerics]") {
  // The sphereflake floor's edge at y = 12, found by the convergence
  // benchmark: our watertight kernel hits at t ~ 8e-7, a point a fraction of
  // an ulp outside the triangle, and a box test over the bare vertex bounds
  // (exit distance exactly 0 on the y slab) rejected the BVH node.
  SceneGeometry g;
  g.add(makeTriangle({-12.0f, -12.0f, -0.5f}, {12.0f, -12.0f, -0.5f}, {12.0f, 12.0f, -0.5f}));
  g.add(makeTriangle({-12.0f, -12.0f, -0.5f}, {12.0f, 12.0f, -0.5f}, {-12.0f, 12.0f, -0.5f}));
  g.add(makeSphere({0.0f, 0.0f, 0.0f}, 0.5f));
  const Ray leaving{{3.0f, 12.0f, nextFloatDown(-0.5f)}, {0.756298721f, 0.507009447f, 0.4134655f}};
  std::vector<Ray> rays{leaving};
  for (float x : {-11.0f, -3.0f, 0.0f, 5.0f, 11.5f})
    for (float dz : {0.1f, 0.4134655f, 0.9f}) rays.push_back({{x, 12.0f, nextFloatDown(-0.5f)}, {0.3f, 0.5f, dz}});
  requireAgreement(g, rays);
}

namespace {
constexpr float kDenorm = std::numeric_limits<float>::denorm_min();
}  // namespace

TEST_CASE("Hard cases: rays three denormals above the plane z = 0, sinking a denormal per unit t, reach a wall below it",
          "[accel][numerics]") {
  // Found by fuzz_edits: the BVH's slab test took a denormal component as no
  // motion at all and skipped a box the ray reaches. Here the wall x = 5
  // hangs from four denormals below z = 0 (its boxes end two below), and a
  // ray from (x0, y, 3 denormals) with direction (0.5, 0, -1 denormal)
  // meets it at t = 2 (5 - x0), at least five denormals below z = 0: inside
  // the wall, as the watertight test sees it too (its sheared z coordinates
  // are exact multiples of the denormal). The grids' walk did not step along
  // such a component either (test_grid_lattice.cpp has the walk that now
  // does); here their objects' padded cell ranges reach above z = 0 anyway.
  SceneGeometry g;
  const float top = -4.0f * kDenorm;
  // In strips, so that the BVH's leaves hold wall alone.
  constexpr int kStrips = 32;
  for (int i = 0; i < kStrips; ++i) {
    const float y0 = -5.0f + 10.0f * float(i) / kStrips, y1 = -5.0f + 10.0f * float(i + 1) / kStrips;
    g.add(makeTriangle({5, y0, -1}, {5, y1, -1}, {5, y1, top}));
    g.add(makeTriangle({5, y0, -1}, {5, y1, top}, {5, y0, top}));
  }
  const GeometryId lastWall = 2 * kStrips - 1;
  for (int k = 0; k < 8; ++k)
    g.add(makeSphere(glm::vec3(k & 1 ? 10.0f : -10.0f, k & 2 ? 10.0f : -10.0f, k & 4 ? 10.0f : -10.0f), 0.1f));
  std::vector<Ray> rays;
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<float> x(-5.0f, 1.0f), y(-4.0f, 4.0f);
  for (int i = 0; i < 400; ++i) rays.push_back({{x(rng), y(rng), 3.0f * kDenorm}, {0.5f, 0.0f, -kDenorm}});
  BruteForce oracle;
  oracle.build(g);
  for (const Ray& r : rays) {
    Hit h;
    REQUIRE(oracle.intersect(r, h));
    CHECK(h.object <= lastWall);
    CHECK(h.t == Approx(2.0f * (5.0f - r.origin.x)).epsilon(1e-5));
  }
  requireAgreement(g, rays);
}

TEST_CASE("Hard cases: rays leaving a floor from within its rounding never hit it", "[accel][numerics]") {
  // Found by fuzz_edits: a ray three denormals above the floor z = 0, moving
  // up, "hit" it at t = 3e-7 in the watertight test (the origin's height is
  // lost next to coordinates of 5), outside the floor's box, so brute force
  // and the BVH disagreed. Every such ray moves away from the plane; the
  // kernel now refuses a t within its own rounding error.
  SceneGeometry g;
  const GeometryId floor = g.add(makeTriangle({-5, -5, 0}, {5, -5, 0}, {0, 5, 0}));
  g.add(makeSphere({0, 0, 4}, 1.0f));
  std::vector<Ray> leaving, arriving;
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), up(0.02f, 1.0f), angle(0.0f, 6.2831853f);
  const float heights[] = {0.0f, kDenorm, 3.0f * kDenorm, 1e-38f, 1e-20f, 1e-9f};
  for (int i = 0; i < 1200; ++i) {
    const float a = angle(rng);
    const glm::vec3 d{std::cos(a), std::sin(a), up(rng)};
    leaving.push_back({{u(rng), u(rng), heights[i % 6]}, d});
    // And from 1e-3 above, moving down: hits at the closed-form distance.
    arriving.push_back({{u(rng), u(rng), 1e-3f}, {d.x, d.y, -d.z}});
  }
  BruteForce oracle;
  oracle.build(g);
  for (const Ray& r : leaving) {
    Hit h;
    if (oracle.intersect(r, h)) CHECK(h.object != floor);
  }
  for (const Ray& r : arriving) {
    Hit h;
    REQUIRE(oracle.intersect(r, h));
    CHECK(h.object == floor);
    CHECK(h.t == Approx(1e-3f / -r.direction.z).epsilon(1e-3));
  }
  requireAgreement(g, leaving);
  requireAgreement(g, arriving);
}
