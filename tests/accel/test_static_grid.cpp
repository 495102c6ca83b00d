// The static grid: compact layout (one offsets array, one id array), the
// automatic resolution, exact answers against brute force for several
// resolutions, and edits that take effect on commit().
#include <catch2/catch.hpp>

#include <cmath>

#include "grid_test_support.h"

using namespace hgrid;
using namespace hgrid::gridtest;

TEST_CASE("Static grid: matches brute force at every resolution", "[accel][grid]") {
  SceneGeometry g;
  addRandomObjects(g, 400, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 3.0f, 1);
  for (int resolution : {0, 1, 2, 7, 64}) {
    DYNAMIC_SECTION("resolution " << resolution) {
      AccelSettings s;
      s.resolution = resolution;
      StaticGrid grid(s);
      grid.build(g);
      if (resolution > 0) CHECK(grid.lattice().resolution().x == resolution);
      requireMatchesBrute(g, grid, 5000, 10 + std::uint64_t(resolution));
    }
  }
}

TEST_CASE("Static grid: one offsets array and one flat id array", "[accel][grid]") {
  SceneGeometry g;
  addRandomObjects(g, 300, {glm::vec3(0.0f), glm::vec3(10.0f, 5.0f, 2.0f)}, 1e-2f, 2.0f, 2);
  StaticGrid grid({});
  grid.build(g);
  const GridLattice& lattice = grid.lattice();
  const AccelStats s = grid.stats();
  CHECK(s.objects == 300);
  CHECK(s.cells == lattice.cellCount());
  REQUIRE(s.levels.size() == 1);
  // References: the sum of each object's padded cell range (all inside).
  std::uint64_t expected = 0;
  for (GeometryId id : g.liveIds()) expected += lattice.cellsOverlapping(g.bounds(id)).cellCount();
  CHECK(s.references == expected);
  CHECK(s.memoryBytes >= (s.cells + 1) * sizeof(std::uint32_t) + s.references * sizeof(GeometryId));
  CHECK(s.memoryBytes < 2 * ((s.cells + 1) * sizeof(std::uint32_t) + s.references * sizeof(GeometryId)) + 4096);
}

TEST_CASE("Static grid: automatic resolution gives about 27 cubic cells per object", "[accel][grid]") {
  SceneGeometry g;
  addRandomObjects(g, 1000, {glm::vec3(0.0f), glm::vec3(40.0f, 20.0f, 10.0f)}, 1e-2f, 0.5f, 3);
  StaticGrid grid({});
  grid.build(g);
  const glm::ivec3 n = grid.lattice().resolution();
  const double cells = double(n.x) * n.y * n.z;
  CHECK(cells > 0.8 * 27 * 1000);
  CHECK(cells < 1.25 * 27 * 1000);
  const glm::dvec3 h = grid.lattice().cellSize();  // about cubic, along the box's aspect
  CHECK(h.x / h.y == Approx(1.0).epsilon(0.1));
  CHECK(h.x / h.z == Approx(1.0).epsilon(0.15));
  // A cube of objects: 3 * cbrt(N) cells a side.
  SceneGeometry cube;
  addRandomObjects(cube, 1000, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-2f, 0.5f, 4);
  StaticGrid cubeGrid({});
  cubeGrid.build(cube);
  for (int a = 0; a < 3; ++a) CHECK(std::abs(cubeGrid.lattice().resolution()[a] - 30) <= 2);
  // A flat scene keeps one cell across its thin axis, never zero-sized.
  SceneGeometry flat;
  for (int i = 0; i < 50; ++i)
    flat.add(makeTriangle({float(i), 0, 0}, {float(i) + 1, 0, 0}, {float(i), 1, 0}));
  StaticGrid flatGrid({});
  flatGrid.build(flat);
  CHECK(flatGrid.lattice().resolution().z == 1);
  CHECK(flatGrid.lattice().cellSize().z > 0.0);
  requireMatchesBrute(flat, flatGrid, 3000, 4);
}

TEST_CASE("Static grid: inserts, moves and removals take effect on commit()", "[accel][grid]") {
  SceneGeometry g;
  addRandomObjects(g, 200, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-2f, 1.0f, 5);
  StaticGrid grid({});
  grid.build(g);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<float> u(-15.0f, 15.0f);
  for (int k = 0; k < 300; ++k) {
    const std::vector<GeometryId> ids = g.liveIds();
    const GeometryId id = ids[rng() % ids.size()];
    switch (k % 3) {
      case 0: grid.insert(g.add(makeSphere({u(rng), u(rng), u(rng)}, 0.3f))); break;
      case 1: g.set(id, movedBy(g.shape(id), {u(rng), u(rng), u(rng)})); grid.update(id); break;
      default: grid.remove(id); g.remove(id); break;
    }
  }
  grid.commit();
  CHECK(grid.stats().objects == g.liveCount());
  requireMatchesBrute(g, grid, 5000, 7);
}
