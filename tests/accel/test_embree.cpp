// The Embree adapter against brute force, in each of its edit modes
// (rebuild, refit, instanced; every test runs once per mode): mixed static
// scenes with shared mesh assets, moves of spheres, triangles and mesh
// instances (buffer updates and transform updates), exact moves with scales
// between them, inserts and deletes (dense buffers, reused instance ids; a
// batch that keeps the count, which Refit refits), replacement by another
// kind of shape, and the hard cases: 0 / -0 / denormal direction
// components, an empty scene, one object, degenerate triangles, a tiny
// sphere 1e5 away, and ray intervals (tMin, tMax). The rays are random and
// targeted ones; see requireEmbreeMatchesBrute for why the ambiguous
// hard-case families are left to the structures sharing our kernels (they
// run on every structure, Embree's modes included, in test_hard_cases.cpp).
#include <catch2/catch.hpp>

#include <limits>

#include "accel/accel_oracle_check.h"
#include "accel/embree/embree_accel.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {
constexpr std::size_t kRays = 10000;
const Aabb kRegion{glm::vec3(0.0f), glm::vec3(10.0f)};

// Random rays, and the hard cases chosen in each test, but not the
// hard-case families of ray_families.h that aim exactly at an isolated
// triangle's vertex or edge, start on a surface or graze a sphere: those hit
// or miss by one rounding, and Embree's kernels round differently from ours.
void requireEmbreeMatchesBrute(const SceneGeometry& g, const EmbreeAccel& embree, std::uint64_t seed) {
  requireMatchesBrute(g, embree, randomRays(g.sceneBounds(), kRays, seed), kEmbreeTolerance);
}
}  // namespace

// Declares the mode the test case runs in: GENERATE runs the case once per
// mode, and every assertion after this names it.
#define FOR_EVERY_EMBREE_MODE(mode)                               \
  const EmbreeMode mode = GENERATE(from_range(allEmbreeModes())); \
  INFO("Embree mode: " << embreeModeName(mode))

TEST_CASE("Embree: a mixed scene of spheres, triangles and mesh instances matches brute force", "[accel][embree]") {
  const auto meshes = twoTestMeshes();
  std::mt19937_64 rng(1);
  SceneGeometry g;
  addRandomObjects(g, rng, 600, kRegion, 1.0f, meshes);
  FOR_EVERY_EMBREE_MODE(mode);
  EmbreeAccel embree(mode);
  embree.build(g);
  embree.commit();
  requireEmbreeMatchesBrute(g, embree, 10);

  const AccelStats s = embree.stats();
  CHECK(s.objects == 600);
  CHECK(s.references == 600);
  // The memory monitor saw Embree's own allocations: more than our buffers.
  CHECK(s.memoryBytes > 600 * sizeof(glm::vec4));

  // Mesh hits name the triangle of the asset, with its barycentrics.
  for (GeometryId id : g.liveIds()) {
    if (g.kind(id) != ShapeKind::Mesh) continue;
    const auto& inst = std::get<MeshInstance>(g.shape(id));
    const glm::vec3 centre = g.bounds(id).center();
    const Ray ray{centre + glm::vec3(0.0f, 0.0f, 30.0f), {0.0f, 0.0f, -1.0f}};
    Hit expected, actual;
    if (!g.intersect(id, TraceRay(ray), ray.tMin, ray.tMax, expected)) continue;
    SceneGeometry alone;
    alone.add(inst);
    EmbreeAccel one(mode);
    one.build(alone);
    REQUIRE(one.intersect(ray, actual));
    CHECK(actual.primitive == expected.primitive);
    CHECK(actual.u == Approx(expected.u).margin(1e-3));
    CHECK(actual.v == Approx(expected.v).margin(1e-3));
    break;
  }
}

TEST_CASE("Embree: moves of spheres, triangles and mesh instances still match brute force", "[accel][embree]") {
  const auto meshes = twoTestMeshes();
  std::mt19937_64 rng(2);
  SceneGeometry g;
  addRandomObjects(g, rng, 450, kRegion, 1.0f, meshes);
  FOR_EVERY_EMBREE_MODE(mode);
  EmbreeAccel embree(mode);
  embree.build(g);
  std::uniform_real_distribution<float> jitter(-2.0f, 2.0f);
  const std::size_t memoryBefore = embree.stats().memoryBytes;

  for (int round = 0; round < 3; ++round) {
    for (GeometryId id : g.liveIds()) {
      if (id % 3 == GeometryId(round)) continue;  // a different subset each round, every kind
      Shape moved = translated(g.shape(id), {jitter(rng), jitter(rng), 5.0f * jitter(rng)});
      if (id % 5 == 0) moved = scaled(moved, 1.5f);
      setObject(g, id, std::move(moved), {&embree});
    }
    embree.commit();
    requireEmbreeMatchesBrute(g, embree, 20 + round);
  }
  // Moves reuse the buffers: the memory does not grow with every edit.
  CHECK(embree.stats().memoryBytes < 2 * memoryBefore);
  CHECK(embree.stats().objects == 450);
}

TEST_CASE("Embree: inserts, deletes and replacements still match brute force", "[accel][embree]") {
  const auto meshes = twoTestMeshes();
  std::mt19937_64 rng(3);
  SceneGeometry g;
  addRandomObjects(g, rng, 300, kRegion, 1.0f, meshes);
  FOR_EVERY_EMBREE_MODE(mode);
  EmbreeAccel embree(mode);
  embree.build(g);

  // Ids beyond the build-time tables, deletes of every kind (instance ids and
  // buffer slots are reused), an object inserted and deleted between commits.
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 100; ++i) insertObject(g, randomShape(rng, ShapeKind(i % 3), kRegion, 1.0f, meshes), {&embree});
    const GeometryId transient = insertObject(g, makeSphere({5, 5, 5}, 3.0f), {&embree});
    removeObject(g, transient, {&embree});
    const auto live = g.liveIds();
    for (std::size_t i = std::size_t(round); i < live.size(); i += 4) removeObject(g, live[i], {&embree});
    embree.commit();
    CHECK(embree.stats().objects == g.liveCount());
    requireEmbreeMatchesBrute(g, embree, 30 + round);
  }

  SECTION("an object replaced by another kind of shape moves to that kind's geometry") {
    const auto live = g.liveIds();
    for (std::size_t i = 0; i < live.size(); i += 3) {
      const ShapeKind next = ShapeKind((std::size_t(g.kind(live[i])) + 1) % 3);
      setObject(g, live[i], randomShape(rng, next, kRegion, 1.0f, meshes), {&embree});
    }
    embree.commit();
    requireEmbreeMatchesBrute(g, embree, 40);
  }
  SECTION("deleting everything, then adding again") {
    for (GeometryId id : g.liveIds()) removeObject(g, id, {&embree});
    embree.commit();
    CHECK(embree.stats().objects == 0);
    requireEmbreeMatchesBrute(g, embree, 41);
    for (int i = 0; i < 60; ++i) insertObject(g, randomShape(rng, ShapeKind(i % 3), kRegion, 1.0f, meshes), {&embree});
    embree.commit();
    requireEmbreeMatchesBrute(g, embree, 42);
  }
}

TEST_CASE("Embree: exact moves, scales between them, twice-moved objects and a batch that keeps the count",
          "[accel][embree]") {
  FOR_EVERY_EMBREE_MODE(mode);
  const auto meshes = twoTestMeshes();
  // Spheres and triangles on the quarter-unit lattice: moves by multiples of
  // 0.25 are exact in float, so the moved shape is exactly the old one
  // translated (what an instance transform would make of it), and after a
  // scale no longer is.
  SceneGeometry g;
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 c(float(i % 10), float((i / 10) % 10), 2.0f * float(i / 100));
    if (i % 2)
      g.add(makeSphere(c, 0.25f));
    else
      g.add(makeTriangle(c, c + glm::vec3(0.5f, 0.0f, 0.0f), c + glm::vec3(0.0f, 0.5f, 0.25f)));
  }
  EmbreeAccel embree(mode);
  embree.build(g);
  std::mt19937_64 rng(8);
  std::uniform_int_distribution<int> step(-8, 8);
  for (int round = 0; round < 4; ++round) {
    for (GeometryId id : g.liveIds()) {
      Shape moved = translated(g.shape(id), 0.25f * glm::vec3(step(rng), step(rng), step(rng)));
      if ((id + round) % 7 == 0) moved = scaled(moved, 1.25f);  // no translation: the object's buffer changes
      setObject(g, id, std::move(moved), {&embree});
      if ((id + round) % 5 == 0) setObject(g, id, translated(g.shape(id), {0.5f, 0.0f, 0.0f}), {&embree});
    }
    embree.commit();
    requireEmbreeMatchesBrute(g, embree, 70 + round);
  }
  // Deletes and as many inserts in one batch: the count is unchanged, so
  // Refit refits over primitives swapped in the buffer.
  const auto live = g.liveIds();
  for (std::size_t i = 0; i < live.size(); i += 3) {
    removeObject(g, live[i], {&embree});
    insertObject(g, randomShape(rng, ShapeKind(i % 2), kRegion, 1.0f, meshes), {&embree});
  }
  embree.commit();
  CHECK(embree.stats().objects == 200);
  requireEmbreeMatchesBrute(g, embree, 80);
}

TEST_CASE("Embree: rays with zero, negative-zero and denormal direction components", "[accel][embree][numerics]") {
  const auto meshes = twoTestMeshes();
  SceneGeometry g;
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 8; ++z) {
        const glm::vec3 c{float(x), float(y), float(z)};
        switch ((x + y + z) % 3) {
          case 0: g.add(makeSphere(c, 0.4f)); break;
          case 1:
            g.add(makeTriangle(c - glm::vec3(0.4f, 0.4f, 0.0f), c + glm::vec3(0.4f, -0.4f, 0.0f),
                               c + glm::vec3(0.0f, 0.4f, 0.0f)));
            break;
          default:
            g.add(makeMeshInstance(meshes[0], glm::translate(glm::mat4(1.0f), c) *
                                                  glm::scale(glm::mat4(1.0f), glm::vec3(0.3f))));
        }
      }
  FOR_EVERY_EMBREE_MODE(mode);
  EmbreeAccel embree(mode);
  embree.build(g);
  const std::vector<Ray> rays = zeroComponentRays(kRays, false);
  requireMatchesBrute(g, embree, rays, kEmbreeTolerance);
}

TEST_CASE("Embree: empty scene, single object and degenerate triangles", "[accel][embree][numerics]") {
  SceneGeometry g;
  FOR_EVERY_EMBREE_MODE(mode);
  EmbreeAccel embree(mode);
  embree.build(g);
  Hit h;
  CHECK_FALSE(embree.intersect({{0, 0, -5}, {0, 0, 1}}, h));
  CHECK_FALSE(embree.occluded({{0, 0, -5}, {0, 0, 1}}));
  CHECK(embree.stats().objects == 0);
  requireEmbreeMatchesBrute(g, embree, 50);

  const GeometryId only = insertObject(g, makeSphere({1, 2, 3}, 0.5f), {&embree});
  embree.commit();
  REQUIRE(embree.intersect({{1, 2, -5}, {0, 0, 1}}, h));
  CHECK(h.object == only);
  CHECK(h.t == Approx(7.5f));
  requireEmbreeMatchesBrute(g, embree, 51);

  insertDegenerateTriangles(g, {&embree});
  embree.commit();
  requireEmbreeMatchesBrute(g, embree, 52);
}

TEST_CASE("Embree: a tiny sphere 1e5 away among ordinary objects", "[accel][embree][numerics]") {
  const auto meshes = twoTestMeshes();
  std::mt19937_64 rng(6);
  SceneGeometry g;
  addRandomObjects(g, rng, 200, kRegion, 1.0f, meshes);
  const glm::vec3 farCentre(1e5f, 3.0f, -2.0f);
  const GeometryId tiny = g.add(makeSphere(farCentre, 1e-3f));
  FOR_EVERY_EMBREE_MODE(mode);
  EmbreeAccel embree(mode);
  embree.build(g);

  // Along an axis the ray's coordinates stay exact: the closed-form distance.
  for (float x : {-5.0f, 0.0f, 50.0f, 9e4f}) {
    Hit h;
    REQUIRE(embree.intersect({{x, 3.0f, -2.0f}, {1, 0, 0}}, h));
    CHECK(h.object == tiny);
    CHECK(h.t == Approx(1e5f - x - 1e-3f).epsilon(1e-6));
  }
  // The far sphere does not disturb the near scene.
  requireMatchesBrute(g, embree, randomRays(kRegion, kRays, 60), kEmbreeTolerance);

  // Rays from the near scene at points inside the tiny sphere. Its radius is
  // an eighth of the float spacing at 1e5, below what Embree's float sphere
  // kernel resolves (our RTG ch. 7 kernel does): Embree may miss such a ray,
  // but whatever it hits must be what brute force hits.
  BruteForce oracle;
  oracle.build(g);
  std::uniform_real_distribution<float> u(0.0f, 10.0f), r(-5e-4f, 5e-4f);
  std::size_t hits = 0, misses = 0;
  for (int i = 0; i < 2000; ++i) {
    const glm::vec3 o(u(rng), u(rng), u(rng));
    const Ray ray{o, farCentre + glm::vec3(0.0f, r(rng), r(rng)) - o};
    const Answer expected = closestHit(oracle, ray), actual = closestHit(embree, ray);
    if (!actual.hit) {
      ++misses;
      continue;
    }
    ++hits;
    INFO(describeRay(ray));
    REQUIRE(compareAnswers(g, ray, expected, actual, kEmbreeTolerance) != Agreement::Mismatch);
  }
  WARN("Embree hit the tiny far sphere with " << hits << " of " << hits + misses << " rays aimed inside it");
  CHECK(hits > 0);
}

TEST_CASE("Embree: the ray interval (tMin, tMax) is honoured, negative tMin included", "[accel][embree]") {
  SceneGeometry g;
  const GeometryId nearId = g.add(makeSphere({0, 0, 5}, 1.0f));
  const GeometryId farId = g.add(makeSphere({0, 0, 15}, 1.0f));
  FOR_EVERY_EMBREE_MODE(mode);
  EmbreeAccel embree(mode);
  embree.build(g);
  Hit h;
  REQUIRE(embree.intersect({{0, 0, 0}, {0, 0, 1}, 0.0f, kInfinity}, h));
  CHECK(h.object == nearId);
  CHECK(h.t == Approx(4.0f));
  REQUIRE(embree.intersect({{0, 0, 0}, {0, 0, 1}, 4.5f, kInfinity}, h));  // inside the near sphere
  CHECK(h.object == nearId);
  CHECK(h.t == Approx(6.0f));
  REQUIRE(embree.intersect({{0, 0, 0}, {0, 0, 1}, 7.0f, kInfinity}, h));
  CHECK(h.object == farId);
  CHECK_FALSE(embree.intersect({{0, 0, 0}, {0, 0, 1}, 0.0f, 3.9f}, h));
  CHECK_FALSE(embree.occluded({{0, 0, 0}, {0, 0, 1}, 0.0f, 3.9f}));
  CHECK(embree.occluded({{0, 0, 0}, {0, 0, 1}, 0.0f, 4.1f}));
  // Behind the origin, as brute force sees it.
  REQUIRE(embree.intersect({{0, 0, 10}, {0, 0, 1}, -20.0f, 1.0f}, h));
  CHECK(h.object == nearId);
  CHECK(h.t == Approx(-6.0f));
  CHECK_FALSE(embree.intersect({{0, 0, 0}, {0, 0, 1}, 5.0f, 5.0f}, h));  // empty interval

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-3.0f, 20.0f);
  std::vector<Ray> rays;
  while (rays.size() < kRays) {
    const float a = u(rng), b = u(rng);
    const glm::vec3 o(0.3f * u(rng) / 20.0f, 0.3f * u(rng) / 20.0f, u(rng) - 5.0f);
    rays.push_back({o, {0.01f * u(rng), 0.01f * u(rng), 1.0f}, std::min(a, b) - 5.0f, std::max(a, b)});
  }
  requireMatchesBrute(g, embree, rays, kEmbreeTolerance);
}

TEST_CASE("Embree: queries never throw, bad rays miss, commit before build is an error", "[accel][embree]") {
  SceneGeometry g;
  g.add(makeSphere({0, 0, 0}, 1.0f));
  FOR_EVERY_EMBREE_MODE(mode);
  EmbreeAccel embree(mode);
  REQUIRE_NOTHROW(embree.build(g));
  Hit h;
  CHECK_NOTHROW(embree.intersect({{0, 0, -5}, {0, 0, 1}}, h));
  // Non-finite rays are not traced: no hit, no exception.
  CHECK_FALSE(embree.intersect({{std::nanf(""), 0, -5}, {0, 0, 1}}, h));
  CHECK_FALSE(embree.occluded({{0, 0, -5}, {0, kInfinity, 1}}));
  // Committing before any build is a usage error, reported as one.
  EmbreeAccel unbuilt(mode);
  CHECK_THROWS_AS(unbuilt.commit(), std::logic_error);
}

TEST_CASE("Embree: a ray past its range is a miss, not Embree's abort", "[accel][embree][numerics]") {
  // fuzz_edits found both (corpus/fuzz_edits/zero_denormal_scales.bin,
  // switch_settings.bin): Embree asserts that every ray coordinate is within
  // 1.844e18, in the world and in an instance's space.
  SceneGeometry g;
  g.add(makeSphere(glm::vec3(0.0f), 1.0f));
  const MeshBlasPtr mesh = twoTestMeshes().front();
  const GeometryId instance = g.add(makeMeshInstance(mesh, glm::mat4(1.0f)));
  EmbreeAccel embree;
  embree.build(g);
  // The identity instance keeps the range but for the margin left for Embree's own inverse.
  CHECK(embree.rayRange() == Approx(kEmbreeMaxRayCoordinate).epsilon(1.0 / 512));
  Hit hit;
  // Aimed at the sphere from 1e20 away: our structures hit it, Embree answers a miss.
  const Ray far{{0.0f, 0.0f, -1e20f}, {0.0f, 0.0f, 1.0f}};
  CHECK_FALSE(embree.intersect(far, hit));
  CHECK_FALSE(embree.occluded(far));
  const Ray huge{{0.0f, 0.0f, -5.0f}, {0.0f, 0.0f, 1e19f}};
  CHECK_FALSE(embree.intersect(huge, hit));
  // An instance scaled by 1e-6 multiplies rays by 1e6 in its space: the range shrinks to keep them within.
  g.set(instance, makeMeshInstance(mesh, glm::scale(glm::mat4(1.0f), glm::vec3(1e-6f))));
  embree.update(instance);
  embree.commit();
  CHECK(embree.rayRange() <= kEmbreeMaxRayCoordinate * 1e-6f * 1.001f);
  CHECK(embree.rayRange() > 0.0f);
  const Ray beyond{{0.0f, 0.0f, -1e13f}, {0.0f, 0.0f, 1.0f}};
  CHECK_FALSE(embree.intersect(beyond, hit));
  // An ordinary ray still hits the sphere.
  const Ray near{{0.0f, 0.0f, -5.0f}, {0.0f, 0.0f, 1.0f}};
  REQUIRE(embree.intersect(near, hit));
  CHECK(hit.t == Approx(4.0f));
}
