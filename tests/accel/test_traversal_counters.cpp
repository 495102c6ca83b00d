// The traversal counters (accel/traversal_counters.h): counting is a
// template parameter, so the counting and the plain instantiation of every
// structure must give the same answers; brute force tests each live object
// once; the mailbox tells a duplicate it caught from one it had forgotten,
// checked on id sequences whose slots are known.
#include <catch2/catch.hpp>

#include "accel/grid/ray_mailbox.h"
#include "grid_test_support.h"

using namespace hgrid;
using namespace hgrid::gridtest;

namespace {
// The mailbox slot of an id, as the direct-mapped mailbox computes it.
std::uint32_t slotOf(GeometryId id) { return (id * 0x9E3779B1u) >> (32 - RayMailbox<>::kSlotBits); }

// Two different ids sharing a slot, found by search.
std::pair<GeometryId, GeometryId> collidingIds() {
  for (GeometryId b = 1;; ++b)
    if (slotOf(b) == slotOf(0)) return {0, b};
}
}  // namespace

TEST_CASE("counters: counting changes no answer, for every grid and the BVH", "[accel][counters]") {
  SceneGeometry g;
  addRandomObjects(g, 400, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 1.0f, 91);
  std::vector<GridConfig> configs = gridConfigs();
  configs.push_back({AccelKind::Bvh, {}, "bvh"});
  for (const GridConfig& config : configs)
    DYNAMIC_SECTION(config.label) {
      auto accel = makeAccelerator(config.kind, config.settings);
      accel->build(g);
      std::size_t hits = 0;
      for (const Ray& ray : randomRays(g.sceneBounds(), 2000, 92)) {
        Hit plain, counted;
        TraversalCounters counters;
        const bool a = accel->intersect(ray, plain);
        const bool b = accel->intersect(ray, counted, &counters);
        REQUIRE(a == b);
        hits += a;
        if (!a) continue;
        CHECK(plain.object == counted.object);
        CHECK(plain.t == counted.t);
        CHECK(counters.objectsTested >= 1);
      }
      CHECK(hits > 100);  // 150 of the 2,000 rays meet an object
    }
}

TEST_CASE("counters: brute force tests every live object once", "[accel][counters]") {
  SceneGeometry g;
  addRandomObjects(g, 120, {glm::vec3(0.0f), glm::vec3(5.0f)}, 1e-2f, 0.5f, 93);
  g.remove(7);
  BruteForce brute;
  brute.build(g);
  for (const Ray& ray : randomRays(g.sceneBounds(), 50, 94)) {
    TraversalCounters counters;
    Hit hit;
    brute.intersect(ray, hit, &counters);
    CHECK(counters.objectsTested == g.liveCount());
    CHECK(counters.duplicatesSkipped == 0);
    CHECK(counters.retests == 0);
  }
}

TEST_CASE("counters: the mailbox counts duplicates it caught and retests it let through", "[accel][counters]") {
  const auto [a, b] = collidingIds();
  REQUIRE(a != b);
  TraversalCounters counters;
  RayMailbox<true> mailbox(&counters);
  CHECK_FALSE(mailbox.testedBefore(a));
  CHECK(mailbox.testedBefore(a));  // caught
  CHECK_FALSE(mailbox.testedBefore(b));  // evicts a
  CHECK_FALSE(mailbox.testedBefore(a));  // forgotten: a retest
  CHECK(mailbox.testedBefore(a));
  CHECK(counters.duplicatesSkipped == 2);
  CHECK(counters.retests == 1);
  // Ids in distinct slots are all remembered.
  TraversalCounters fresh;
  RayMailbox<true> roomy(&fresh);
  std::vector<GeometryId> distinct;
  for (GeometryId id = 0; distinct.size() < 8; ++id)
    if (std::ranges::none_of(distinct, [&](GeometryId d) { return slotOf(d) == slotOf(id); })) distinct.push_back(id);
  for (GeometryId id : distinct) CHECK_FALSE(roomy.testedBefore(id));
  for (GeometryId id : distinct) CHECK(roomy.testedBefore(id));
  CHECK(fresh.duplicatesSkipped == 8);
  CHECK(fresh.retests == 0);
}

TEST_CASE("counters: a counted coherent batch answers as the plain one, and its packet counts add up",
          "[accel][counters][packets]") {
  SceneGeometry g;
  addRandomObjects(g, 400, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 1.0f, 93);
  // Rays from one point: whole packets of 64.
  std::vector<Ray> rays;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      rays.push_back({glm::vec3(5.0f, 5.0f, -10.0f),
                      glm::normalize(glm::vec3(x / 31.0f - 0.5f, y / 31.0f - 0.5f, 1.0f))});
  for (const GridConfig& config : gridConfigs()) {
    if (config.kind != AccelKind::InteractiveGrid && config.kind != AccelKind::HierarchicalGrid) continue;
    DYNAMIC_SECTION(config.label) {
      auto accel = makeAccelerator(config.kind, config.settings);
      accel->build(g);
      accel->commit();
      std::vector<Hit> plain(rays.size());
      accel->intersectBatch(rays, plain, RayCoherence::Coherent);
      std::vector<Hit> counted(rays.size());
      TraversalCounters c;
      dynamic_cast<const WrappedGridAccelerator&>(*accel).grid().intersectPackets(rays, counted, &c);
      std::size_t hits = 0;
      for (std::size_t i = 0; i < rays.size(); ++i) {
        REQUIRE(plain[i].valid() == counted[i].valid());
        hits += plain[i].valid();
        if (plain[i].valid()) CHECK((plain[i].object == counted[i].object && plain[i].t == counted[i].t));
      }
      CHECK(hits > 50);
      CHECK(c.packets == rays.size() / kMaxPacketRays);
      CHECK(c.slices >= c.packets);
      CHECK(c.packetTests <= c.rayTests);
      CHECK(c.rayTests <= c.laneSlots);           // a group of four holds one to four rays
      CHECK(c.laneSlots <= 4 * c.rayTests);
      CHECK(c == accel->countCoherentBatch(rays));
    }
  }
}
