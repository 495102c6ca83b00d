// Accelerator::levelStats, the per-level figures the render session publishes
// with every frame: kept up to date as objects come, go, move and trigger
// rebuilds, they must equal what stats() counts afresh over every cell list.
#include <catch2/catch.hpp>

#include <limits>

#include "check/random_edits.h"
#include "accel/scene_fixtures.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

bool hasLevels(AccelKind kind) {
  return kind == AccelKind::Grid || kind == AccelKind::InteractiveGrid || kind == AccelKind::HierarchicalGrid;
}

}  // namespace

TEST_CASE("levelStats equals the per-level counts of stats() through random edits and rebuilds",
          "[accel][dynamic][stats]") {
  for (const float threshold : {2.0f, std::numeric_limits<float>::infinity()}) {
    for (AccelConfig config : structuresUnderTest()) {
      config.settings.rebuildThreshold = threshold;
      DYNAMIC_SECTION(config.label << ", rebuild threshold " << threshold) {
        SceneGeometry geometry;
        populate(geometry, {ShapeMix::Mixed, 200, 10.0f, 1e-4f, 0.5f, 31});
        auto accel = makeAccelerator(config.kind, config.settings);
        accel->build(geometry);
        accel->commit();
        if (!hasLevels(config.kind)) {
          CHECK(accel->levelStats().empty());
          continue;
        }
        CHECK(accel->levelStats() == accel->stats().levels);

        RandomEditor editor(geometry, 32);
        editor.addStructure(*accel);
        for (int batch = 0; batch < 20; ++batch) {
          editor.run(100);
          accel->commit();
          INFO("after " << (batch + 1) * 100 << " edits");
          const AccelStats counted = accel->stats();
          REQUIRE(accel->levelStats() == counted.levels);
        }
        const AccelStats last = accel->stats();
        if (threshold == 2.0f && config.kind != AccelKind::Grid) CHECK(last.rebuilds > 0);  // rebuilds were crossed
        std::uint64_t objects = 0;
        for (const LevelStats& level : last.levels) objects += level.objects;
        CHECK(objects == last.objects);
      }
    }
  }
}
