// The hierarchical grid (paper, section 4): constant-time insertion counted
// in cells (at most k^3 for k cells per axis, 8 under the paper's rule,
// ground plane to 1e-4 triangle, both branching factors), the level structure (powers of the branching factor per axis,
// cell size leaf * b^l, objects at interior levels and the root), the
// bitmask ancestor walk of Fig. 2 stopping at the highest occupied level,
// and wrap-around, tags and rebuilds shared with the interactive grid.
#include <catch2/catch.hpp>

#include <set>

#include "accel/grid/grid_dda.h"
#include "grid_dynamic_checks.h"

using namespace hgrid;
using namespace hgrid::gridtest;

namespace {
GridConfig hgridConfig(int branching) {
  return {AccelKind::HierarchicalGrid, withBranching(branching), "hgrid b" + std::to_string(branching)};
}

bool isPowerOf(int n, int b) {
  while (n > 1 && n % b == 0) n /= b;
  return n == 1;
}
}  // namespace

TEST_CASE("hgrid: an insert touches at most k^3 cells (8 by the paper's rule), plane to 1e-4 triangle",
          "[accel][hgrid]") {
  for (int perAxis : {2, 3, 4})
  for (int branching : {2, 4})
    for (int resolution : {0, 64})
      DYNAMIC_SECTION(perAxis << " cells per axis, branching " << branching << " resolution " << resolution) {
        const std::uint64_t bound = std::uint64_t(perAxis * perAxis * perAxis);
        SceneGeometry g;
        addRandomObjects(g, 300, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 0.5f, 71);
        AccelSettings settings = withBranching(branching);
        settings.resolution = resolution;
        settings.cellsPerAxis = perAxis;
        settings.rebuildThreshold = 1e30f;  // keep the physical box through the far moves
        HierarchicalGrid grid(settings);
        grid.build(g);
        std::mt19937_64 rng(72);
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        std::uint64_t most = 0;
        for (int k = 0; k <= 40; ++k) {
          // Sizes log-uniform from 1e-4 to 1 of the scene, anywhere in it,
          // and a ground plane spanning all of it at the end.
          const float size = 10.0f * std::pow(10.0f, -4.0f + 0.1f * float(k));
          const glm::vec3 a = 10.0f * glm::vec3(u(rng), u(rng), u(rng)) * (1.0f - 0.1f * float(k) / 4.0f);
          const Triangle tri = k == 40 ? makeTriangle({0, 0, 0}, {10, 0, 0}, {0, 10, 0})
                                       : makeTriangle(a, a + glm::vec3(size, 0, 0.5f * size), a + glm::vec3(0, size, size));
          const GeometryId id = g.add(tri);
          grid.insert(id);
          INFO("object of size " << size << " at level " << grid.grid().homeLevel(id));
          CHECK(grid.lastInsertCellCount() <= bound);
          CHECK(grid.lastInsertCellCount() >= 1);
          most = std::max(most, grid.lastInsertCellCount());
          // Moved far outside (wrapped): still within the bound.
          g.set(id, movedBy(g.shape(id), {-23.3f, 31.7f, -47.1f}));
          grid.update(id);
          CHECK(grid.lastInsertCellCount() <= bound);
          grid.remove(id);
          g.remove(id);
        }
        // The plane, wider than the scene, lives at the finest level whose
        // cells are at least 1/(k-1) of its extent and where it overlaps at
        // most k of them per axis: the root by the paper's rule (k = 2).
        const GeometryId plane = g.add(makeTriangle({-0.5f, -0.5f, 5}, {10.5f, -0.5f, 5}, {-0.5f, 10.5f, 5}));
        grid.insert(plane);
        const Aabb& box = g.bounds(plane);
        const auto fits = [&](int l) {
          const GridLattice& lattice = grid.grid().level(l);
          const glm::ivec3 cells = lattice.cellsOverlapping(box).size();
          for (int a = 0; a < 3; ++a)
            if (double(box.hi[a]) - double(box.lo[a]) > double(perAxis - 1) * lattice.cellSize()[a] ||
                cells[a] > perAxis)
              return false;
          return true;
        };
        int expected = 0;
        while (expected < grid.grid().levelCount() - 1 && !fits(expected)) ++expected;
        CHECK(grid.grid().homeLevel(plane) == expected);
        if (perAxis == 2) CHECK(expected == grid.grid().levelCount() - 1);
        CHECK(grid.lastInsertCellCount() <= bound);
        CHECK(most >= 2);
      }
}

TEST_CASE("hgrid: levels are powers of the branching factor, cell size leaf * b^l", "[accel][hgrid]") {
  for (int branching : {2, 4})
    DYNAMIC_SECTION("branching " << branching) {
      // A flat scene: a 40 x 40 x 1 slab.
      SceneGeometry g;
      addRandomObjects(g, 3000, {glm::vec3(0.0f), glm::vec3(40.0f, 40.0f, 1.0f)}, 1e-3f, 8.0f, 73);
      HierarchicalGrid grid(pureGrid(branching));
      grid.build(g);
      const WrappedGrid& w = grid.grid();
      const GridLattice& leaf = w.level(0);
      for (int a = 0; a < 3; ++a) CHECK(isPowerOf(leaf.resolution()[a], branching));
      CHECK(leaf.resolution().z < leaf.resolution().x);  // differs per axis for a flat scene
      int scale = 1;
      for (int l = 0; l < w.levelCount(); ++l, scale *= branching) {
        const GridLattice& level = w.level(l);
        for (int a = 0; a < 3; ++a) {
          CHECK(level.resolution()[a] == std::max(1, leaf.resolution()[a] / scale));
          CHECK(level.cellSize()[a] == Approx(leaf.cellSize()[a] * scale));
        }
      }
      // The root has one cell along the longest axis.
      CHECK(w.level(w.levelCount() - 1).resolution().x == 1);
      const AccelStats s = grid.stats();
      REQUIRE(s.levels.size() == std::size_t(w.levelCount()));
      std::uint64_t objects = 0;
      for (const LevelStats& l : s.levels) objects += l.objects;
      CHECK(objects == 3000);
      // Objects live at interior levels too, not only in the leaves.
      std::uint64_t interior = 0;
      for (std::size_t l = 1; l < s.levels.size(); ++l) interior += s.levels[l].objects;
      CHECK(interior > 0);
      requireMatchesBrute(g, grid, 4000, 74);
    }
}

TEST_CASE("hgrid: settings.levels caps the hierarchy", "[accel][hgrid]") {
  SceneGeometry g;
  addRandomObjects(g, 500, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-4f, 20.0f, 75);
  for (int levels : {1, 2, 3}) {
    DYNAMIC_SECTION("levels " << levels) {
      AccelSettings s = withBranching(2);
      s.levels = levels;
      s.resolution = 32;
      HierarchicalGrid grid(s);
      grid.build(g);
      CHECK(grid.grid().levelCount() == levels);
      requireMatchesBrute(g, grid, 4000, 76);
    }
  }
}

TEST_CASE("hgrid: the ancestor walk visits each changed ancestor once, up to the highest occupied level",
          "[accel][hgrid]") {
  for (int branching : {2, 4})
    DYNAMIC_SECTION("branching " << branching) {
      // Objects of every size in one corner, so every level is occupied,
      // and rays through the rest of the box that hit nothing.
      SceneGeometry g;
      g.add(makeSphere({0.0f, 0.0f, 0.0f}, 0.01f));
      g.add(makeSphere({16.0f, 16.0f, 16.0f}, 0.01f));
      AccelSettings settings = withBranching(branching);
      settings.resolution = 16;
      settings.skipEmptySpace = false;  // the paper's walk, every leaf
      HierarchicalGrid grid(settings);
      grid.build(g);
      const WrappedGrid& w = grid.grid();
      for (float size : {0.02f, 0.05f, 0.1f, 0.3f, 0.6f, 1.2f, 2.5f, 5.0f, 10.0f})
        grid.insert(g.add(makeTriangle({0.1f, 0.1f, 0.1f}, {0.1f + size, 0.1f, 0.1f}, {0.1f, 0.1f + size, 0.1f})));
      const AccelStats s = grid.stats();
      int top = -1;
      for (const LevelStats& l : s.levels)
        if (l.objects > 0) top = l.level;
      std::mt19937_64 rng(77);
      std::uniform_real_distribution<float> u(0.0f, 1.0f);
      int checked = 0;
      for (int k = 0; k < 500; ++k) {
        const Ray ray{{16.0f * u(rng), 16.0f * u(rng), 15.9f}, {u(rng) - 0.5f, u(rng) - 0.5f, -0.2f - u(rng)}};
        Hit hit;
        TraversalCounters counters;
        if (w.intersect(ray, hit, &counters)) continue;
        // Expected: for each occupied level, the number of distinct ancestors
        // of the leaves the DDA walks (each is entered once).
        std::vector<std::set<std::array<int, 3>>> ancestors(std::size_t(top + 1));
        walkGridCells(w.level(0), w.logicalRange(), ray, [&](const DdaCell& c) {
          for (int l = 0; l <= top; ++l) {
            const glm::ivec3 a = c.cell >> (l * (branching == 2 ? 1 : 2));
            ancestors[std::size_t(l)].insert({a.x, a.y, a.z});
          }
          return false;
        });
        std::uint64_t expected = 0;
        for (int l = 0; l <= top; ++l)
          if (s.levels[std::size_t(l)].objects > 0) expected += ancestors[std::size_t(l)].size();
        CHECK(counters.cellsVisited == expected);
        ++checked;
      }
      CHECK(checked > 100);
      CHECK(top >= 2);
    }
}

TEST_CASE("hgrid: only leaf objects means only leaf cells are visited", "[accel][hgrid]") {
  SceneGeometry g;
  addRandomObjects(g, 500, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-4f, 1e-3f, 78);
  AccelSettings settings = withBranching(2);
  settings.skipEmptySpace = false;  // the paper's walk, every leaf
  HierarchicalGrid grid(settings);
  grid.build(g);
  const WrappedGrid& w = grid.grid();
  REQUIRE(grid.stats().levels[0].objects == 500);
  const auto rays = randomRays(g.sceneBounds(), 300, 79);
  for (const Ray& ray : rays) {
    Hit hit;
    TraversalCounters counters;
    if (w.intersect(ray, hit, &counters)) continue;
    std::uint64_t leaves = 0;
    walkGridCells(w.level(0), w.logicalRange(), ray, [&](const DdaCell&) {
      ++leaves;
      return false;
    });
    CHECK(counters.cellsVisited == leaves);
    CHECK(counters.leafSteps == leaves);
  }
}

TEST_CASE("hgrid: rebuild exactly when logical/physical diagonal passes the threshold", "[accel][hgrid]") {
  for (int branching : {2, 4})
    for (float threshold : {2.0f, 1.5f, 3.25f})
      for (float direction : {1.0f, -1.0f})
        DYNAMIC_SECTION("b" << branching << " threshold " << threshold << " direction " << direction) {
          checkRebuildAtThreshold(hgridConfig(branching), threshold, direction);
        }
}

TEST_CASE("hgrid: far moves on every side wrap and stay exact", "[accel][hgrid][wrap]") {
  for (int branching : {2, 4})
    DYNAMIC_SECTION("branching " << branching) { checkWrapAround(hgridConfig(branching)); }
}

TEST_CASE("hgrid: outside tags keep wrapped objects out of cells they are not in", "[accel][hgrid][wrap]") {
  for (int branching : {2, 4})
    DYNAMIC_SECTION("branching " << branching) { checkOutsideTagsSkipWrappedObjects(hgridConfig(branching)); }
}

TEST_CASE("hgrid: branching other than 2 or 4 is refused", "[accel][hgrid]") {
  CHECK_THROWS_AS(HierarchicalGrid(withBranching(3)), std::invalid_argument);
}

TEST_CASE("hgrid: skipping empty space finds the same hits as the paper's walk, in fewer cells",
          "[accel][hgrid]") {
  // The teapot-in-a-stadium case empty-space skipping is for: a cluster of
  // small objects over a ground plane two orders of magnitude wider.
  SceneGeometry g;
  addRandomObjects(g, 400, {glm::vec3(-1.0f), glm::vec3(1.0f)}, 1e-3f, 0.05f, 91);
  g.add(makeTriangle({-100.0f, -100.0f, -1.5f}, {100.0f, -100.0f, -1.5f}, {0.0f, 100.0f, -1.5f}));
  for (int branching : {2, 4}) {
    AccelSettings plainSettings = withBranching(branching);
    plainSettings.skipEmptySpace = false;
    HierarchicalGrid plain(plainSettings), skipping(withBranching(branching));
    plain.build(g);
    skipping.build(g);
    std::vector<Ray> rays = randomRays(g.sceneBounds(), 3000, 92);
    const std::vector<Ray> hard = hardCaseRays(g, 93);
    rays.insert(rays.end(), hard.begin(), hard.end());
    const CheckReport report =
        checkAgainstAnswers(g, closestHits(plain, rays), skipping, rays, kBruteTolerance);
    UNSCOPED_INFO("branching " << branching << ": " << (report.examples.empty() ? "" : report.examples[0]));
    CHECK(report.mismatches == 0);
    CHECK(report.occlusionMismatches == 0);
    std::uint64_t plainCells = 0, skippingCells = 0;
    for (const Ray& ray : rays) {
      Hit hit;
      TraversalCounters a, b;
      plain.intersect(ray, hit, &a);
      skipping.intersect(ray, hit, &b);
      plainCells += a.cellsVisited;
      skippingCells += b.cellsVisited;
    }
    // Per ray a jump may cost a revisit of an ancestor, so only the totals
    // are compared.
    CHECK(skippingCells < plainCells);
  }
}
