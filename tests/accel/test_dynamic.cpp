// Dynamic tests: 10,000 random add / move / scale / delete edits, including
// moves far outside the physical bounds on every side, then every structure
// must still agree with brute force and with a freshly built copy of itself.
#include <catch2/catch.hpp>

#include "accel/brute_force.h"
#include "check/hit_check.h"
#include "check/random_edits.h"
#include "check/ray_families.h"
#include "accel/scene_fixtures.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

constexpr std::size_t kEdits = 10000;
constexpr std::size_t kCheckpoints = 10;
constexpr std::size_t kCheckpointRays = 1000;
constexpr std::size_t kFinalRays = 10000;

void reportExamples(const CheckReport& r) {
  for (const std::string& example : r.examples) UNSCOPED_INFO(example);
}

void runEditsAndCompare(float rebuildThreshold) {
  for (AccelConfig config : structuresUnderTest()) {
    config.settings.rebuildThreshold = rebuildThreshold;
    DYNAMIC_SECTION(config.label) {
      SceneGeometry geometry;
      populate(geometry, {ShapeMix::Mixed, 200, 10.0f, 1e-4f, 0.5f, 21});
      BruteForce oracle;
      oracle.build(geometry);
      auto accel = makeAccelerator(config.kind, config.settings);
      accel->build(geometry);
      accel->commit();

      RandomEditor editor(geometry, 22);
      editor.addStructure(oracle);
      editor.addStructure(*accel);
      // Check between batches too, so a transient corruption cannot hide.
      for (std::size_t batch = 0; batch < kCheckpoints; ++batch) {
        editor.run(kEdits / kCheckpoints);
        accel->commit();
        REQUIRE_NOTHROW(accel->verify());  // its lists, counts and bounds (core/base/check.h)
        const auto rays = randomRays(geometry.sceneBounds(), kCheckpointRays, 300 + batch);
        const CheckReport r = checkAgainstOracle(geometry, oracle, *accel, rays, toleranceFor(config.kind));
        reportExamples(r);
        INFO("after " << (batch + 1) * kEdits / kCheckpoints << " edits");
        REQUIRE(r.mismatches + r.occlusionMismatches == 0);
      }
      const EditCounts& counts = editor.counts();
      CHECK(counts.adds > 1000);
      CHECK(counts.deletes > 1000);
      CHECK(counts.farMoves > 500);
      CHECK(counts.scales > 1000);

      std::vector<Ray> rays = randomRays(geometry.sceneBounds(), kFinalRays, 400);
      const auto hard = hardCaseRays(geometry, 401);
      rays.insert(rays.end(), hard.begin(), hard.end());
      const CheckReport vsBrute = checkAgainstOracle(geometry, oracle, *accel, rays, toleranceFor(config.kind));
      reportExamples(vsBrute);
      CHECK(vsBrute.mismatches == 0);
      CHECK(vsBrute.occlusionMismatches == 0);

      auto fresh = makeAccelerator(config.kind, config.settings);
      fresh->build(geometry);
      fresh->commit();
      const CheckReport vsFresh = checkAgainstOracle(geometry, *fresh, *accel, rays, kBruteTolerance);
      reportExamples(vsFresh);
      CHECK(vsFresh.mismatches == 0);
      CHECK(vsFresh.occlusionMismatches == 0);
    }
  }
}

}  // namespace

TEST_CASE("Dynamic: 10,000 edits with the paper's rebuild threshold", "[accel][dynamic]") {
  runEditsAndCompare(2.0f);
}

TEST_CASE("Dynamic: 10,000 edits that never rebuild, so every far move wraps", "[accel][dynamic]") {
  runEditsAndCompare(1e30f);
}
