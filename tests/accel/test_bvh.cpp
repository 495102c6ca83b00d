// The world BVH against brute force: static mixed scenes, refit after moves,
// rebuild after inserts and deletes (ids beyond those known at build time),
// the refit-quality rebuild, and the hard cases: 0 / -0 / denormal direction
// components, an empty scene, one object, degenerate triangles, a tiny sphere
// 1e5 away, and objects spaced geometrically over twenty orders of magnitude.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "accel/accel_oracle_check.h"
#include "accel/bvh/bvh.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {
constexpr std::size_t kRays = 10000;
const Aabb kRegion{glm::vec3(0.0f), glm::vec3(10.0f)};
}  // namespace

TEST_CASE("Bvh: a mixed scene of spheres, triangles and mesh instances matches brute force", "[accel][bvh]") {
  const auto meshes = twoTestMeshes();
  std::mt19937_64 rng(1);
  SceneGeometry g;
  addRandomObjects(g, rng, 600, kRegion, 1.0f, meshes);
  Bvh bvh;
  bvh.build(g);
  bvh.commit();
  requireMatchesBrute(g, bvh, kRays, 10, kBruteTolerance);

  const AccelStats s = bvh.stats();
  CHECK(s.objects == 600);
  CHECK(s.references == 600);
  CHECK(s.cells >= 2 * 600 / Bvh::kMaxLeafSize - 1);
  CHECK(s.memoryBytes > s.cells * sizeof(BvhNode));
  CHECK(s.rebuilds == 0);
}

TEST_CASE("Bvh: refit after moving objects of every kind still matches brute force", "[accel][bvh]") {
  const auto meshes = twoTestMeshes();
  std::mt19937_64 rng(2);
  SceneGeometry g;
  addRandomObjects(g, rng, 450, kRegion, 1.0f, meshes);
  Bvh bvh;
  bvh.build(g);
  bvh.commit();
  std::uniform_real_distribution<float> jitter(-0.3f, 0.3f);

  SECTION("small moves are refits, not rebuilds") {
    for (int round = 0; round < 3; ++round) {
      for (GeometryId id : g.liveIds())
        if (id % 2 == GeometryId(round % 2))
          setObject(g, id, translated(g.shape(id), {jitter(rng), jitter(rng), jitter(rng)}), {&bvh});
      bvh.commit();
      requireMatchesBrute(g, bvh, kRays, 20 + round, kBruteTolerance);
    }
    CHECK(bvh.stats().rebuilds == 0);
  }
  SECTION("scaling and flinging objects far away degrades the refit tree until it rebuilds") {
    for (GeometryId id : g.liveIds()) {
      if (id % 5 == 0) setObject(g, id, scaled(g.shape(id), 3.0f), {&bvh});
      if (id % 7 == 0) setObject(g, id, translated(g.shape(id), {40.0f * jitter(rng), 0.0f, -30.0f}), {&bvh});
    }
    bvh.commit();
    CHECK(bvh.stats().rebuilds == 1);
    requireMatchesBrute(g, bvh, kRays, 30, kBruteTolerance);
  }
}

TEST_CASE("Bvh: rebuild after inserts and deletes still matches brute force", "[accel][bvh]") {
  const auto meshes = twoTestMeshes();
  std::mt19937_64 rng(3);
  SceneGeometry g;
  addRandomObjects(g, rng, 300, kRegion, 1.0f, meshes);
  Bvh bvh;
  bvh.build(g);
  bvh.commit();

  // New ids lie beyond the build-time tables; one is inserted and deleted
  // before any commit, one is moved before its first commit.
  for (int i = 0; i < 200; ++i) insertObject(g, randomShape(rng, ShapeKind(i % 3), kRegion, 1.0f, meshes), {&bvh});
  const GeometryId transient = insertObject(g, makeSphere({5, 5, 5}, 2.0f), {&bvh});
  removeObject(g, transient, {&bvh});
  const GeometryId movedEarly = insertObject(g, makeSphere({1, 1, 1}, 0.5f), {&bvh});
  setObject(g, movedEarly, makeSphere({9, 9, 1}, 0.5f), {&bvh});
  for (GeometryId id : g.liveIds())
    if (id % 4 == 1) removeObject(g, id, {&bvh});
  bvh.commit();
  CHECK(bvh.stats().rebuilds == 1);
  CHECK(bvh.stats().objects == g.liveCount());
  requireMatchesBrute(g, bvh, kRays, 40, kBruteTolerance);

  SECTION("deletes alone refit until a quarter of the slots are dead") {
    const auto live = g.liveIds();
    for (std::size_t i = 0; i < live.size() / 10; ++i) removeObject(g, live[3 * i], {&bvh});
    bvh.commit();
    CHECK(bvh.stats().rebuilds == 1);
    CHECK(bvh.stats().objects == g.liveCount());
    requireMatchesBrute(g, bvh, kRays, 41, kBruteTolerance);
    for (std::size_t i = live.size() / 10; i < live.size() / 3; ++i) removeObject(g, live[3 * i], {&bvh});
    bvh.commit();
    CHECK(bvh.stats().rebuilds == 2);
    CHECK(bvh.stats().references == g.liveCount());
    requireMatchesBrute(g, bvh, kRays, 42, kBruteTolerance);
  }
  SECTION("deleting everything leaves a structure every ray misses") {
    for (GeometryId id : g.liveIds()) removeObject(g, id, {&bvh});
    bvh.commit();
    CHECK(bvh.stats().objects == 0);
    requireMatchesBrute(g, bvh, kRays, 43, kBruteTolerance);
  }
}

TEST_CASE("Bvh: rays with zero, negative-zero and denormal direction components", "[accel][bvh][numerics]") {
  // A lattice of unit cubes' worth of spheres and triangles, so axis-parallel
  // rays run exactly along node box faces.
  SceneGeometry g;
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 8; ++z) {
        const glm::vec3 c{float(x), float(y), float(z)};
        if ((x + y + z) % 2 == 0)
          g.add(makeSphere(c, 0.5f));
        else
          g.add(makeTriangle(c - glm::vec3(0.5f, 0.5f, 0.0f), c + glm::vec3(0.5f, -0.5f, 0.0f),
                             c + glm::vec3(0.0f, 0.5f, 0.0f)));
      }
  Bvh bvh;
  bvh.build(g);
  bvh.commit();
  const std::vector<Ray> rays = zeroComponentRays(kRays, true);
  requireMatchesBrute(g, bvh, rays, kBruteTolerance);
}

TEST_CASE("Bvh: empty scene, single object and degenerate triangles", "[accel][bvh][numerics]") {
  SceneGeometry g;
  Bvh bvh;
  bvh.build(g);
  bvh.commit();
  Hit h;
  CHECK_FALSE(bvh.intersect({{0, 0, -5}, {0, 0, 1}}, h));
  CHECK_FALSE(bvh.occluded({{0, 0, -5}, {0, 0, 1}}));
  CHECK(bvh.stats().objects == 0);
  requireMatchesBrute(g, bvh, kRays, 50, kBruteTolerance);

  // The first object arrives after an empty build.
  const GeometryId only = insertObject(g, makeSphere({1, 2, 3}, 0.5f), {&bvh});
  bvh.commit();
  REQUIRE(bvh.intersect({{1, 2, -5}, {0, 0, 1}}, h));
  CHECK(h.object == only);
  CHECK(h.t == Approx(7.5f));
  requireMatchesBrute(g, bvh, kRays, 51, kBruteTolerance);

  insertDegenerateTriangles(g, {&bvh});
  bvh.commit();
  requireMatchesBrute(g, bvh, kRays, 52, kBruteTolerance);
}

TEST_CASE("Bvh: a tiny sphere 1e5 away among ordinary objects", "[accel][bvh][numerics]") {
  const auto meshes = twoTestMeshes();
  std::mt19937_64 rng(6);
  SceneGeometry g;
  addRandomObjects(g, rng, 200, kRegion, 1.0f, meshes);
  const glm::vec3 farCentre(1e5f, 3.0f, -2.0f);
  const GeometryId tiny = g.add(makeSphere(farCentre, 1e-3f));
  Bvh bvh;
  bvh.build(g);
  bvh.commit();

  Hit h;
  const glm::vec3 origin(-5.0f, 3.0f, -2.0f);
  REQUIRE(bvh.intersect({origin, {1, 0, 0}}, h));
  CHECK(h.object == tiny);
  CHECK(h.t == Approx(1e5f + 5.0f - 1e-3f).epsilon(1e-6));

  // Rays at the tiny sphere from all over the near scene, plus the usual ones.
  std::vector<Ray> rays = oracleRays(g, kRays, 60);
  std::uniform_real_distribution<float> u(0.0f, 10.0f), r(-1e-3f, 1e-3f);
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 o(u(rng), u(rng), u(rng));
    rays.push_back({o, farCentre + glm::vec3(0.0f, r(rng), r(rng)) - o});
  }
  requireMatchesBrute(g, bvh, rays, kBruteTolerance);
}

TEST_CASE("Bvh: objects spread over twenty orders of magnitude", "[accel][bvh][numerics]") {
  // Each sphere 1.1 times as far and as big as the last: the SAH bins see
  // almost every centroid in the first bin at every level.
  SceneGeometry g;
  std::vector<Ray> rays;
  for (int k = 0; k < 500; ++k) {
    const float x = std::pow(1.1f, float(k));
    g.add(makeSphere({x, 0.0f, 0.0f}, 0.01f * x));
  }
  Bvh bvh;
  bvh.build(g);
  bvh.commit();
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, 499);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  while (rays.size() < kRays) {
    const float x = std::pow(1.1f, float(pick(rng)));
    const glm::vec3 target(x, 0.005f * x * u(rng), 0.005f * x * u(rng));
    const glm::vec3 o(x * u(rng), 2.0f * x, x * u(rng));
    rays.push_back({o, target - o});
  }
  requireMatchesBrute(g, bvh, rays, kBruteTolerance);
}

TEST_CASE("Bvh: objects near both ends of the float range build and match brute force", "[accel][bvh][numerics]") {
  // fuzz_edits found it (corpus/fuzz_edits/raw_floats.bin): centroids at
  // -3.4e38 and +3.4e38 overflowed the binning's extent to infinity and made
  // a NaN bin index; a box's centre overflowed too.
  SceneGeometry g;
  g.add(makeSphere({-3.0e38f, 0.0f, 0.0f}, 1e37f));
  g.add(makeSphere({3.0e38f, 1.0f, 0.0f}, 1e37f));
  g.add(makeTriangle({3.3e38f, 3.3e38f, 0.0f}, {3.4e38f, 3.3e38f, 0.0f}, {3.3e38f, 3.4e38f, 1.0f}));
  std::mt19937_64 rng(3);
  addRandomObjects(g, rng, 40, kRegion, 1.0f, twoTestMeshes());
  Bvh bvh;
  bvh.build(g);
  bvh.commit();
  bvh.verify();
  requireMatchesBrute(g, bvh, 2000, 5, kBruteTolerance);
}
