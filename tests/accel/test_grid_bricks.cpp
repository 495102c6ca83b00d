// Bricks under the hierarchical grid (grid_bricks.h, wrapped_grid_bricks.cpp)
// against two oracles: brute force, ray by ray, for single rays and for the
// packets on every SIMD path (after moves that leave tombstones and put
// objects in the leaf cells as strays, before and after commit() rebuilds
// the bricks and takes the strays back), and the grid's own verify(), which
// recounts each brick's members, strays, bounds, cells and BVH.
#include <catch2/catch.hpp>

#include <random>

#include "accel/accel_oracle_check.h"
#include "accel/grid/grid_cost_model.h"
#include "accel/grid_test_support.h"
#include "accel/kernels/simd_path.h"
#include "check/ray_batch.h"
#include "test_budget.h"

using namespace hgrid;
using namespace hgrid::gridtest;
using hgrid::test::oracleRays;

namespace {

// Rays at each object of `ids` (from outside its bounds, through its centre)
// and the random and hard-case rays of the oracle check.
std::vector<Ray> raysAt(const SceneGeometry& g, std::span<const GeometryId> ids, std::uint64_t seed) {
  std::vector<Ray> rays = oracleRays(g, test::randomSamples(2000), seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (GeometryId id : ids) {
    const Aabb& box = g.bounds(id);
    const glm::vec3 centre = box.center();
    for (int k = 0; k < 4; ++k) {
      glm::vec3 d(u(rng), u(rng), u(rng));
      if (glm::length(d) < 1e-3f) d = {1.0f, 0.3f, 0.2f};
      d = glm::normalize(d);
      const float back = 2.0f * glm::length(box.extent()) + 1.0f;
      rays.push_back(Ray{centre - back * d, d});
    }
  }
  return rays;
}

// Single rays, then coherent batches (the packets) on every SIMD path the
// CPU has: each against brute force.
void requireAllPathsMatchBrute(const SceneGeometry& g, const Accelerator& accel, std::span<const Ray> rays) {
  hgrid::test::requireMatchesBrute(g, accel, rays, kBruteTolerance);
  BruteForce brute;
  brute.build(g);
  const std::vector<Answer> answers = closestHits(brute, rays);
  const SimdPath before = activeSimdPath();
  for (SimdPath path : availableSimdPaths()) {
    setSimdPath(path);
    INFO("SIMD path " << simdPathName(path));
    const CheckReport report = checkAgainstAnswers(g, answers, accel, rays, kBruteTolerance, true,
                                                   RayCoherence::Coherent);
    for (const std::string& e : report.examples) UNSCOPED_INFO(e);
    CHECK(report.mismatches == 0);
    CHECK(report.occlusionMismatches == 0);
  }
  setSimdPath(before);
}

}  // namespace

TEST_CASE("bricks: the leaf level's objects are in bricks, each written to at most k^3 cells", "[accel][hgrid][bricks]") {
  for (int perAxis : {2, 3})
    DYNAMIC_SECTION(perAxis << " cells per axis") {
      SceneGeometry g;
      addRandomObjects(g, 4000, {glm::vec3(0.0f), glm::vec3(20.0f)}, 1e-3f, 2.0f, 41);
      AccelSettings settings;
      settings.cellsPerAxis = perAxis;
      HierarchicalGrid grid(settings);
      grid.build(g);
      grid.commit();
      grid.verify();
      const WrappedGrid& w = wrappedGrid(grid);
      REQUIRE(!w.bricks().empty());
      std::size_t inBricks = 0;
      for (GeometryId id : g.liveIds()) {
        const bool leaf = w.homeLevel(id) == 0;
        CHECK(leaf == (w.bricks().brickOf(id) != GridBricks::kNone));
        inBricks += leaf;
        CHECK(w.cellLists().cellsOf(id) == (leaf ? 0u : w.cellLists().cellsOf(id)));
      }
      CHECK(inBricks > g.liveCount() / 2);  // most objects are small: the check is not vacuous
      std::size_t members = 0;
      w.bricks().forEachBrick([&](std::uint32_t b, const GridBrick& brick) {
        members += brick.live;
        CHECK(w.cellLists().refsOfBrick(b).size() <= std::size_t(perAxis * perAxis * perAxis));
        CHECK((brick.live > std::uint32_t(GridBrick::kLeafSize)) == (brick.built != 0));
      });
      CHECK(members == inBricks);
      const AccelStats stats = grid.stats();
      CHECK(stats.bricks == w.bricks().count());
      CHECK(stats.brickObjects == inBricks);
      CHECK(stats.largestBrick > 0);
      requireAllPathsMatchBrute(g, grid, raysAt(g, {}, 42));
    }
}

namespace {

// The brick holding the most objects.
std::uint32_t largestBrick(const WrappedGrid& w) {
  std::uint32_t largest = GridBricks::kNone;
  w.bricks().forEachBrick([&](std::uint32_t b, const GridBrick& brick) {
    if (largest == GridBricks::kNone || brick.live > w.bricks().brick(largest).live) largest = b;
  });
  return largest;
}

}  // namespace

TEST_CASE("bricks: moves refit, removals and inserts leave tombstones and strays, until commit() rebuilds",
          "[accel][hgrid][bricks]") {
  SceneGeometry g;
  addRandomObjects(g, 3000, {glm::vec3(0.0f), glm::vec3(20.0f)}, 1e-3f, 0.5f, 43);
  HierarchicalGrid grid(AccelSettings{});
  grid.build(g);
  grid.commit();
  const WrappedGrid& w = wrappedGrid(grid);
  const std::uint32_t b = largestBrick(w);
  REQUIRE(b != GridBricks::kNone);
  const GridBrick& brick = w.bricks().brick(b);
  REQUIRE(brick.built > 2 * GridBrick::kRebuildSlack);
  const std::vector<GeometryId> members(brick.members.begin(), brick.members.begin() + brick.built);
  const std::uint32_t built = brick.built;

  SECTION("a move by a fraction of the object's size stays in the brick: a refit") {
    std::vector<GeometryId> moved;
    for (int round = 0; !w.bricks().brick(b).needsRebuild(); ++round)
      for (GeometryId id : members) {
        if (w.bricks().brickOf(id) != b) continue;  // it left for a neighbour's brick
        g.set(id, movedBy(g.shape(id), 0.02f * g.bounds(id).extent()));
        grid.update(id);
        if (w.bricks().brickOf(id) == b && round == 0) moved.push_back(id);
        if (w.bricks().brick(b).needsRebuild()) break;
      }
    const GridBrick& edited = w.bricks().brick(b);
    CHECK(edited.built == built);  // no rebuild before commit()
    CHECK(edited.refits > built);
    CHECK(edited.deadCount <= built - std::uint32_t(moved.size()));  // the refit ones left no tombstone
    CHECK(moved.size() > built / 2);
    grid.verify();  // the grown boxes contain the moved objects
    requireAllPathsMatchBrute(g, grid, raysAt(g, moved, 44));
  }
  SECTION("a removal and an insert: a tombstone, and the object in the leaf cells as a stray") {
    std::vector<GeometryId> reinserted;
    for (GeometryId id : members) {
      if (w.bricks().brick(b).needsRebuild()) break;
      grid.remove(id);
      grid.insert(id);
      reinserted.push_back(id);
    }
    const GridBrick& edited = w.bricks().brick(b);
    CHECK(edited.built == built);
    CHECK(edited.deadCount == reinserted.size());
    CHECK(edited.liveLoose == 0);
    CHECK(edited.strays == reinserted.size());
    CHECK(edited.needsRebuild());
    for (GeometryId id : reinserted) {
      CHECK(w.bricks().brickOf(id) == GridBricks::kNone);
      CHECK(w.cellLists().cellsOf(id) > 0);
    }
    requireAllPathsMatchBrute(g, grid, raysAt(g, reinserted, 44));
    grid.commit();
    // The rebuild took its strays back from the cells.
    for (GeometryId id : reinserted) {
      CHECK(w.bricks().brickOf(id) == b);
      CHECK(w.cellLists().cellsOf(id) == 0);
    }
  }
  grid.commit();  // verify() too, with checks on
  grid.verify();
  const GridBrick& rebuilt = w.bricks().brick(b);
  CHECK(rebuilt.deadCount == 0);
  CHECK(rebuilt.loose() == 0);
  CHECK(rebuilt.refits == 0);
  CHECK(rebuilt.strays == 0);
  CHECK(rebuilt.built == rebuilt.live);
  requireAllPathsMatchBrute(g, grid, raysAt(g, members, 45));
}

TEST_CASE("bricks: inserts, far moves that wrap and removals keep every answer", "[accel][hgrid][bricks]") {
  SceneGeometry g;
  const Aabb region{glm::vec3(0.0f), glm::vec3(10.0f)};
  addRandomObjects(g, 1500, region, 1e-3f, 1.0f, 47);
  AccelSettings settings;
  settings.rebuildThreshold = 1e30f;  // keep the physical box: far moves wrap
  HierarchicalGrid grid(settings);
  grid.build(g);
  grid.commit();
  std::mt19937_64 rng(48);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<GeometryId> touched;
  for (int step = 0; step < 600; ++step) {
    const std::vector<GeometryId> ids = g.liveIds();
    const GeometryId id = ids[std::size_t(u(rng) * float(ids.size() - 1))];
    const float choice = u(rng);
    if (choice < 0.5f) {
      // Near or far (past the physical box, wrapped into its cells).
      const float reach = choice < 0.4f ? 0.3f : 25.0f;
      g.set(id, movedBy(g.shape(id), reach * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f)));
      grid.update(id);
      touched.push_back(id);
    } else if (choice < 0.75f) {
      grid.remove(id);
      g.remove(id);
    } else {
      const glm::vec3 c = region.lo + region.extent() * glm::vec3(u(rng), u(rng), u(rng));
      const GeometryId added = g.add(Sphere{c, 0.01f + 0.1f * u(rng)});
      grid.insert(added);
      touched.push_back(added);
    }
    if (step % 150 == 149) grid.commit();
  }
  std::erase_if(touched, [&](GeometryId id) { return !g.alive(id); });
  CHECK(wrappedGrid(grid).logicalOverPhysicalDiagonal() > 1.0);  // something wrapped: the check is not vacuous
  requireAllPathsMatchBrute(g, grid, raysAt(g, std::span(touched).first(std::min<std::size_t>(touched.size(), 100)), 49));
  grid.commit();
  grid.verify();
  requireAllPathsMatchBrute(g, grid, raysAt(g, {}, 50));
}

TEST_CASE("bricks: the resolution model keeps bricks small, and off gives the paper's grid", "[accel][hgrid][bricks]") {
  SceneGeometry g;
  addRandomObjects(g, 20000, {glm::vec3(0.0f), glm::vec3(30.0f, 30.0f, 3.0f)}, 1e-3f, 0.3f, 51);
  HierarchicalGrid bricked(AccelSettings{});
  bricked.build(g);
  std::uint32_t most = 0;
  wrappedGrid(bricked).bricks().forEachBrick([&](std::uint32_t, const GridBrick& b) { most = std::max(most, b.live); });
  CHECK(most > 0);
  CHECK(most <= 2 * kMaxBrickObjects);  // the model counts them clamped to the box: about the bound

  HierarchicalGrid pure(pureGrid(2));
  pure.build(g);
  CHECK(wrappedGrid(pure).bricks().empty());
  for (GeometryId id : g.liveIds()) CHECK(wrappedGrid(pure).cellLists().cellsOf(id) > 0);
}
