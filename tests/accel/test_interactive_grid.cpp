// The interactive grid (paper, section 3): insertion cost grows with object
// size (counted in cells), removal through back-references leaves nothing
// behind, the rebuild fires exactly at the diagonal threshold, and wrapped,
// tagged objects far outside the physical box are traced exactly.
#include <catch2/catch.hpp>

#include "grid_dynamic_checks.h"

using namespace hgrid;
using namespace hgrid::gridtest;

namespace {
const GridConfig kIgrid{AccelKind::InteractiveGrid, {}, "igrid"};
}

TEST_CASE("igrid: cells touched by an insert grow with the object's size", "[accel][igrid]") {
  SceneGeometry g;
  addRandomObjects(g, 300, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 0.2f, 61);
  AccelSettings settings;
  settings.resolution = 32;
  InteractiveGrid grid(settings);
  grid.build(g);
  const glm::ivec3 n = grid.grid().level(0).resolution();

  // Triangles anchored at one point, from 1e-4 of the scene to all of it.
  const glm::vec3 anchor(0.013f, 0.017f, 0.011f);
  std::uint64_t previous = 0, tiny = 0;
  for (int k = 0; k <= 16; ++k) {
    const float size = 10.0f * std::pow(10.0f, -4.0f + 0.25f * float(k));
    const GeometryId id = g.add(makeTriangle(anchor, anchor + glm::vec3(size, 0, size), anchor + glm::vec3(0, size, 0)));
    grid.insert(id);
    const std::uint64_t cells = grid.lastInsertCellCount();
    INFO("size " << size << ": " << cells << " cells");
    CHECK(cells >= previous);
    // Its padded logical cell range, cells wrapping onto one another counted once.
    const glm::ivec3 range = glm::min(grid.grid().level(0).cellsOverlapping(g.bounds(id)).size(), n);
    CHECK(cells == std::uint64_t(range.x) * std::uint64_t(range.y) * std::uint64_t(range.z));
    if (k == 0) tiny = cells;
    previous = cells;
    grid.remove(id);
    g.remove(id);
  }
  CHECK(tiny <= 8);
  CHECK(previous >= std::uint64_t(n.x) * std::uint64_t(n.y) * std::uint64_t(n.z) / 2);

  // A ground plane spanning the scene touches a whole layer of cells.
  const GeometryId plane = g.add(makeTriangle({-1, -1, 5}, {25, -1, 5}, {-1, 25, 5}));
  grid.insert(plane);
  CHECK(grid.lastInsertCellCount() >= std::uint64_t(n.x) * std::uint64_t(n.y));
  CHECK(grid.lastInsertCellCount() > 100 * tiny);
  requireMatchesBrute(g, grid, 3000, 62);
}

TEST_CASE("igrid: removal through back-references leaves every cell empty", "[accel][igrid]") {
  SceneGeometry g;
  addRandomObjects(g, 400, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 4.0f, 63);
  InteractiveGrid grid({});
  grid.build(g);
  std::uint64_t sum = 0;
  for (GeometryId id : g.liveIds()) {
    grid.update(id);
    sum += grid.lastInsertCellCount();
  }
  CHECK(grid.stats().references == sum);
  // Remove in an order unrelated to insertion, so swap-removes move entries.
  std::vector<GeometryId> ids = g.liveIds();
  std::shuffle(ids.begin(), ids.end(), std::mt19937_64(64));
  for (std::size_t k = 0; k < ids.size(); ++k) {
    grid.remove(ids[k]);
    g.remove(ids[k]);
    if (k == ids.size() / 2) requireMatchesBrute(g, grid, 2000, 65);
  }
  const AccelStats s = grid.stats();
  CHECK(s.objects == 0);
  CHECK(s.references == 0);
  CHECK(s.levels.at(0).occupiedCells == 0);
  // Ids are never reused and may exceed the build-time capacity.
  const GeometryId late = g.add(makeSphere({3, 3, 3}, 1.0f));
  REQUIRE(late >= ids.size());
  grid.insert(late);
  requireMatchesBrute(g, grid, 1000, 66);
}

TEST_CASE("igrid: rebuild exactly when logical/physical diagonal passes the threshold", "[accel][igrid]") {
  for (float threshold : {2.0f, 1.5f, 3.25f})
    for (float direction : {1.0f, -1.0f})
      DYNAMIC_SECTION("threshold " << threshold << " direction " << direction) {
        checkRebuildAtThreshold(kIgrid, threshold, direction);
      }
}

TEST_CASE("igrid: far moves on every side wrap and stay exact", "[accel][igrid][wrap]") {
  checkWrapAround(kIgrid);
}

TEST_CASE("igrid: outside tags keep wrapped objects out of cells they are not in", "[accel][igrid][wrap]") {
  checkOutsideTagsSkipWrappedObjects(kIgrid);
}

TEST_CASE("igrid: random edits with and without rebuilds match brute force", "[accel][igrid]") {
  for (float threshold : {2.0f, 1e30f})
    DYNAMIC_SECTION("threshold " << threshold) {
      SceneGeometry g;
      addRandomObjects(g, 200, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-4f, 3.0f, 67);
      AccelSettings settings;
      settings.rebuildThreshold = threshold;
      InteractiveGrid grid(settings);
      grid.build(g);
      std::mt19937_64 rng(68);
      std::uniform_real_distribution<float> u(-20.0f, 30.0f);
      for (int k = 0; k < 2000; ++k) {
        const std::vector<GeometryId> ids = g.liveIds();
        const GeometryId id = ids[rng() % ids.size()];
        if (k % 4 == 0) {
          grid.insert(g.add(makeSphere({u(rng), u(rng), u(rng)}, 0.01f + 0.1f * std::fabs(u(rng)))));
        } else if (k % 4 == 3) {
          grid.remove(id);
          g.remove(id);
        } else {
          g.set(id, movedBy(g.shape(id), 0.2f * glm::vec3(u(rng), u(rng), u(rng))));
          grid.update(id);
        }
      }
      grid.commit();
      if (threshold > 1e29f) CHECK(grid.stats().rebuilds == 0);
      requireMatchesBrute(g, grid, 6000, 69);
    }
}
