// Hard numeric cases, each a scene built to break a traversal, checked for
// every structure against brute force (and, where the answer is known in
// closed form, against that).
#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include "accel/brute_force.h"
#include "accel/hit_check.h"
#include "accel/ray_families.h"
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
