// Differential tests: every structure against the brute-force oracle on
// randomised scenes of spheres, triangles and meshes whose sizes span 1e-4 to
// 1e3 of the scene's extent, with random rays and every hard-case family.
#include <catch2/catch.hpp>

#include <algorithm>

#include "accel/brute_force.h"
#include "check/hit_check.h"
#include "check/random_edits.h"
#include "check/ray_families.h"
#include "accel/scene_fixtures.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

constexpr std::size_t kRandomRays = 12000;

// Agreement on rays that miss everything proves nothing: at least a tenth
// of each scene's rays must hit something (the scenes here: 19 to 59 %),
// and some must miss, or a structure that hits everywhere would pass.
constexpr double kMinHitFraction = 0.1;
constexpr double kMaxHitFraction = 0.98;

void requireAllAgreeWithBrute(const SceneGeometry& geometry, std::uint64_t seed) {
  BruteForce oracle;
  oracle.build(geometry);
  std::vector<Ray> rays = randomRays(geometry.sceneBounds(), kRandomRays, seed);
  const std::vector<Ray> hard = hardCaseRays(geometry, seed + 1);
  rays.insert(rays.end(), hard.begin(), hard.end());
  const std::vector<Answer> expected = closestHits(oracle, rays);
  const auto hits = std::count_if(expected.begin(), expected.end(), [](const Answer& a) { return a.hit; });
  const double hitFraction = double(hits) / double(rays.size());
  INFO("brute force hits " << hits << " of " << rays.size() << " rays");
  REQUIRE(hitFraction >= kMinHitFraction);
  REQUIRE(hitFraction <= kMaxHitFraction);
  // A plain loop rather than sections: Catch2 re-runs the test case per
  // section, which would trace the oracle once per structure.
  for (const AccelConfig& config : structuresUnderTest()) {
    INFO("structure: " << config.label);
    auto accel = makeAccelerator(config.kind, config.settings);
    accel->build(geometry);
    accel->commit();
    const CheckReport report = checkAgainstAnswers(geometry, expected, *accel, rays, toleranceFor(config.kind));
    CHECK(report.rays == rays.size());
    for (const std::string& example : report.examples) UNSCOPED_INFO(example);
    CHECK(report.mismatches == 0);
    CHECK(report.occlusionMismatches == 0);
  }
}

}  // namespace

TEST_CASE("Differential: spheres from 1e-4 to 1e3 of the extent", "[accel][differential]") {
  SceneGeometry g;
  populate(g, {ShapeMix::Spheres, 400, 10.0f, 1e-4f, 1e3f, 11});
  requireAllAgreeWithBrute(g, 101);
}

TEST_CASE("Differential: small spheres only, the common case", "[accel][differential]") {
  SceneGeometry g;
  populate(g, {ShapeMix::Spheres, 1500, 10.0f, 1e-4f, 5e-2f, 12});
  requireAllAgreeWithBrute(g, 102);
}

TEST_CASE("Differential: triangles from 1e-4 to 1e3 of the extent", "[accel][differential]") {
  SceneGeometry g;
  populate(g, {ShapeMix::Triangles, 400, 10.0f, 1e-4f, 1e3f, 13});
  requireAllAgreeWithBrute(g, 103);
}

TEST_CASE("Differential: mesh instances from 1e-4 to 1 of the extent", "[accel][differential]") {
  SceneGeometry g;
  populate(g, {ShapeMix::Meshes, 150, 10.0f, 1e-4f, 1.0f, 14});
  requireAllAgreeWithBrute(g, 104);
}

TEST_CASE("Differential: a mixed scene far from the origin", "[accel][differential][numerics]") {
  SceneGeometry g;
  populate(g, {ShapeMix::Mixed, 300, 10.0f, 1e-3f, 1.0f, 15});
  // The same scene shifted 1e5 away: the grids' cell arithmetic at large coordinates.
  SceneGeometry far;
  for (GeometryId id : g.liveIds()) far.add(translated(g.shape(id), glm::vec3(1e5f, -2e5f, 3e4f)));
  requireAllAgreeWithBrute(far, 105);
}
