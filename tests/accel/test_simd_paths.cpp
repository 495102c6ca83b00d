// The SIMD paths of accel/kernels/simd_path.h, each the CPU has, against the scalar
// kernels. First the batch kernels of hot_batch.h lane for lane: an object
// alone at each lane position of a 16-object batch (the others objects that
// cannot be hit) answers as intersectSphere / intersectTriangle, to the bit;
// then random batches of every length 1..16, whose closest hit (index, t,
// barycentrics, to the bit) and any-hit answer are those of one scalar test
// after another. The objects and rays are the hard ones: rays through
// triangle vertices and edges of closed meshes, axis-aligned boxes (edge
// functions exactly 0, the double-precision fallback), degenerate and far
// triangles, tangent and grazing rays, origins inside and on spheres, tiny
// far spheres, and tMin/tMax windows cutting through objects. Then every
// structure, with each path forced in turn, against brute force run on the
// scalar path, on random scenes of every kind and the built-in scenes.
#include <catch2/catch.hpp>

#include <bit>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "accel/brute_force.h"
#include "check/hit_check.h"
#include "accel/kernels/hot_batch.h"
#include "check/ray_families.h"
#include "accel/scene_fixtures.h"
#include "accel/kernels/simd_path.h"
#include "geometry/mesh_asset.h"
#include "geometry/sphere.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_shapes.h"
#include "test_budget.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

// Restores the path in use when a test is done with forcing others.
class ForcedSimdPath {
 public:
  explicit ForcedSimdPath(SimdPath path) : m_previous(activeSimdPath()) { setSimdPath(path); }
  ~ForcedSimdPath() { setSimdPath(m_previous); }
  ForcedSimdPath(const ForcedSimdPath&) = delete;
  ForcedSimdPath& operator=(const ForcedSimdPath&) = delete;

 private:
  SimdPath m_previous;
};

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

glm::vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (;;) {
    const glm::vec3 v(n(rng), n(rng), n(rng));
    if (glm::dot(v, v) > 1e-6f) return glm::normalize(v);
  }
}

// Spheres: random ones and the hard cases of test_sphere_batch.cpp.
// Triangles: a tessellated sphere and a box (closed meshes), random,
// collinear, point-like and far ones. Ids of the spheres come first.
struct HardObjects {
  SceneGeometry geometry;
  std::vector<GeometryId> spheres, triangles;
  GeometryId missSphere = 0, missTriangle = 0;  // never hit: the filler lanes
};

HardObjects makeHardObjects() {
  HardObjects o;
  std::mt19937_64 rng(1201);
  std::uniform_real_distribution<float> u(-4.0f, 4.0f), radius(0.01f, 2.0f);
  const auto sphere = [&](glm::vec3 c, float r) { o.spheres.push_back(o.geometry.add(makeSphere(c, r))); };
  for (const glm::vec4 s : {glm::vec4(0, 1, 5, 1), glm::vec4(0, 1.0000001f, 5, 1), glm::vec4(0, 0.9999999f, 5, 1),
                            glm::vec4(0, 0, 0, 1), glm::vec4(0, 0, -1, 1), glm::vec4(0.2f, 0.1f, 0, 3),
                            glm::vec4(1e5f, 0, 0, 1e-2f), glm::vec4(0, 0.009f, 1e5f, 1e-2f),
                            glm::vec4(0, 0, 1e6f, 5e5f), glm::vec4(0, 0, -5, 1), glm::vec4(3e-3f, 0, 4, 1e-3f),
                            glm::vec4(0, 0, 2, 1e-30f)})
    sphere(glm::vec3(s), s.w);
  for (int i = 0; i < 60; ++i) sphere({u(rng), u(rng), u(rng)}, radius(rng));

  const auto triangle = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    o.triangles.push_back(o.geometry.add(makeTriangle(a, b, c)));
  };
  for (const MeshAsset& m : {makeUvSphereMesh(glm::vec3(0.1f, -0.2f, 0.3f), 1.0f, 6, 8),
                             makeBoxMesh({glm::vec3(-1.0f), glm::vec3(1.0f)})})
    for (std::size_t i = 0; i < m.triangleCount(); ++i) {
      const Triangle t = m.triangle(i);
      triangle(t.v0, t.v1, t.v2);
    }
  const auto p = [&] { return glm::vec3(u(rng), u(rng), u(rng)); };
  for (int i = 0; i < 20; ++i) {
    const glm::vec3 a = p(), b = p();
    triangle(a, b, p());
    triangle(a, b, 0.5f * (a + b));  // collinear
    triangle(a, a, a);               // a point
    triangle(1e4f * a, 1e4f * b, 1e4f * p());
  }
  // A point and a speck a universe away: no ray of the tests hits them.
  o.missTriangle = o.geometry.add(makeTriangle(glm::vec3(3e7f), glm::vec3(3e7f), glm::vec3(3e7f)));
  o.missSphere = o.geometry.add(makeSphere(glm::vec3(-3e7f, 2e7f, 5e7f), 1e-3f));
  return o;
}

// Rays at vertices, through edges (their midpoints too), into faces, at
// sphere centres and rims, and anywhere; a fifth with a tMin/tMax window.
std::vector<Ray> hardRays(const HardObjects& o, std::size_t count) {
  std::mt19937_64 rng(1202);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), box(-5.0f, 5.0f);
  std::vector<Ray> rays{{{0, 0, 0}, {0, 0, 1}},      {{0, 0, 0}, {1, 0, 0}},      {{0, 0, 0}, {0, 0, -1}},
                        {{0, 0, 0}, {0, 1, 0}},      {{0, 0, -1e-7f}, {0, 0, 1}}, {{0, 0.009f, 0}, {1, 0, 0}},
                        {{0, 0, 0}, {1e-20f, 0, 1}}, {{0, 0, 0}, {0, 1e-3f, 1}},  {{0, 2, 0}, {0, 0, 1}}};
  while (rays.size() < count) {
    const glm::vec3 origin(box(rng), box(rng), box(rng));
    glm::vec3 target;
    const std::size_t k = rays.size();
    if (k % 2 == 0) {
      const HotShape& t = o.geometry.hot(o.triangles[k / 2 % o.triangles.size()]);
      switch (k / 2 % 4) {
        case 0: target = t.p0; break;
        case 1: target = t.p1 + (k % 8 == 2 ? 0.5f : u(rng)) * (t.p2 - t.p1); break;
        case 2: target = t.p0 + u(rng) * (t.p1 - t.p0) + u(rng) * (t.p2 - t.p0); break;
        default: target = glm::vec3(box(rng), box(rng), box(rng)); break;
      }
    } else {
      const HotShape& s = o.geometry.hot(o.spheres[k / 2 % o.spheres.size()]);
      // The centre, the rim (grazing) or near it.
      target = s.p0 + (k % 6 == 1 ? 0.0f : k % 6 == 3 ? 1.0f : 0.5f) * s.radius * randomUnit(rng);
    }
    if (target == origin) continue;
    Ray r{origin, (k % 3 == 0 ? 7.5f : 1.0f) * (target - origin)};
    if (k % 5 == 0) {
      r.tMin = 0.5f * u(rng);
      r.tMax = 0.9f + u(rng);
    }
    rays.push_back(r);
  }
  return rays;
}

std::vector<SimdPath> vectorPathsOfThisCpu() {
  std::vector<SimdPath> paths;
  for (SimdPath p : availableSimdPaths())
    if (p != SimdPath::Scalar) paths.push_back(p);
  return paths;
}

}  // namespace

TEST_CASE("SIMD paths: the paths parse, and the CPU check refuses what it lacks", "[accel][simd]") {
  for (SimdPath p : kAllSimdPaths) CHECK(parseSimdPath(simdPathName(p)) == p);
  CHECK_FALSE(parseSimdPath("avx3").has_value());
  CHECK(cpuHasSimdPath(SimdPath::Scalar));
  CHECK(cpuHasSimdPath(SimdPath::Sse2));
  for (SimdPath p : kAllSimdPaths)
    if (!cpuHasSimdPath(p)) CHECK_THROWS_AS(setSimdPath(p), std::invalid_argument);
  for (SimdPath p : availableSimdPaths()) {
    const ForcedSimdPath forced(p);
    CHECK(activeSimdPath() == p);
    CHECK(activeHotBatchKernels().path == p);
    CHECK(describeActiveSimdPath().rfind(std::string(simdPathName(p)), 0) == 0);
  }
}

TEST_CASE("SIMD paths: each lane of every width answers as the scalar kernels, to the bit", "[accel][simd][numerics]") {
  const HardObjects o = makeHardObjects();
  const std::vector<Ray> rays = hardRays(o, test::randomSamples(1000));
  const HotShape* hot = o.geometry.hotShapes();
  for (SimdPath path : vectorPathsOfThisCpu()) {
    INFO("path: " << simdPathName(path));
    const HotBatchKernels& k = hotBatchKernels(path);
    std::size_t sphereHits = 0, triangleHits = 0, wrong = 0;
    for (const Ray& r : rays) {
      const TraceRay ray(r);
      float unusedT;
      TriangleHit unusedHit;
      // The filler objects must miss, or the comparison below means nothing.
      REQUIRE_FALSE(intersectSphere(o.geometry.hot(o.missSphere).p0, o.geometry.hot(o.missSphere).radius, r, r.tMin,
                                    r.tMax, unusedT));
      for (int lane = 0; lane < kMaxHotBatch; ++lane) {
        GeometryId ids[kMaxHotBatch];
        for (GeometryId id : o.spheres) {
          std::fill(std::begin(ids), std::end(ids), o.missSphere);
          ids[lane] = id;
          float t = 0.0f;
          const bool scalarHit = intersectSphere(hot[id].p0, hot[id].radius, r, r.tMin, r.tMax, t);
          float best = r.tMax;
          const int winner = k.closestSphere(hot, ids, kMaxHotBatch, r, r.tMin, best);
          sphereHits += scalarHit;
          wrong += (winner == lane) != scalarHit || (scalarHit && bits(best) != bits(t)) ||
                   (!scalarHit && (winner != -1 || bits(best) != bits(r.tMax)));
          wrong += k.anySphere(hot, ids, kMaxHotBatch, r, r.tMin, r.tMax) != scalarHit;
        }
        for (GeometryId id : o.triangles) {
          std::fill(std::begin(ids), std::end(ids), o.missTriangle);
          ids[lane] = id;
          TriangleHit th;
          const bool scalarHit = intersectTriangle(hot[id].p0, hot[id].p1, hot[id].p2, ray, r.tMin, r.tMax, th);
          float best = r.tMax;
          TriangleHit lh;
          const int winner = k.closestTriangle(hot, ids, kMaxHotBatch, ray, r.tMin, best, lh);
          triangleHits += scalarHit;
          wrong += (winner == lane) != scalarHit ||
                   (scalarHit && (bits(best) != bits(th.t) || bits(lh.t) != bits(th.t) ||
                                  bits(lh.u) != bits(th.u) || bits(lh.v) != bits(th.v)));
          wrong += k.anyTriangle(hot, ids, kMaxHotBatch, ray, r.tMin, r.tMax) != scalarHit;
        }
      }
      (void)unusedHit;
    }
    INFO(sphereHits << " sphere and " << triangleHits << " triangle lane hits");
    CHECK(sphereHits > rays.size());
    CHECK(triangleHits > rays.size());
    CHECK(wrong == 0);
  }
}

TEST_CASE("SIMD paths: batches of every length give one scalar test after another's answer",
          "[accel][simd][numerics]") {
  const HardObjects o = makeHardObjects();
  const std::vector<Ray> rays = hardRays(o, 3000);
  const HotShape* hot = o.geometry.hotShapes();
  const HotBatchKernels& scalar = hotBatchKernels(SimdPath::Scalar);
  std::mt19937_64 rng(1203);
  for (SimdPath path : vectorPathsOfThisCpu()) {
    INFO("path: " << simdPathName(path));
    const HotBatchKernels& k = hotBatchKernels(path);
    std::size_t closestFound = 0, wrong = 0;
    for (const Ray& r : rays) {
      const TraceRay ray(r);
      for (int n = 1; n <= kMaxHotBatch; ++n) {
        GeometryId sphereIds[kMaxHotBatch], triangleIds[kMaxHotBatch];
        for (int i = 0; i < n; ++i) {
          sphereIds[i] = o.spheres[std::uniform_int_distribution<std::size_t>(0, o.spheres.size() - 1)(rng)];
          triangleIds[i] = o.triangles[std::uniform_int_distribution<std::size_t>(0, o.triangles.size() - 1)(rng)];
        }
        float bestScalar = r.tMax, bestLanes = r.tMax;
        const int a = scalar.closestSphere(hot, sphereIds, n, r, r.tMin, bestScalar);
        const int b = k.closestSphere(hot, sphereIds, n, r, r.tMin, bestLanes);
        closestFound += a >= 0;
        wrong += a != b || bits(bestScalar) != bits(bestLanes);
        wrong += scalar.anySphere(hot, sphereIds, n, r, r.tMin, r.tMax) !=
                 k.anySphere(hot, sphereIds, n, r, r.tMin, r.tMax);

        bestScalar = bestLanes = r.tMax;
        TriangleHit hs, hl;
        const int c = scalar.closestTriangle(hot, triangleIds, n, ray, r.tMin, bestScalar, hs);
        const int d = k.closestTriangle(hot, triangleIds, n, ray, r.tMin, bestLanes, hl);
        closestFound += c >= 0;
        wrong += c != d || bits(bestScalar) != bits(bestLanes) ||
                 (c >= 0 && (bits(hs.t) != bits(hl.t) || bits(hs.u) != bits(hl.u) || bits(hs.v) != bits(hl.v)));
        wrong += scalar.anyTriangle(hot, triangleIds, n, ray, r.tMin, r.tMax) !=
                 k.anyTriangle(hot, triangleIds, n, ray, r.tMin, r.tMax);
      }
    }
    INFO(closestFound << " batches hit");
    CHECK(closestFound > rays.size());
    CHECK(wrong == 0);
  }
}

namespace {

// Every structure under each path against brute force on the scalar path.
void requireEveryPathAgreesWithScalarBrute(const SceneGeometry& geometry, std::vector<Ray> rays) {
  std::vector<Answer> expected;
  {
    const ForcedSimdPath scalar(SimdPath::Scalar);
    BruteForce oracle;
    oracle.build(geometry);
    expected = closestHits(oracle, rays);
  }
  for (SimdPath path : availableSimdPaths()) {
    const ForcedSimdPath forced(path);
    std::vector<AccelConfig> configs{{AccelKind::Brute, {}, "brute"}};
    for (const AccelConfig& config : structuresUnderTest())
      if (config.kind != AccelKind::Embree) configs.push_back(config);
    for (const AccelConfig& config : configs) {
      INFO("path " << simdPathName(path) << ", structure " << config.label);
      auto accel = makeAccelerator(config.kind, config.settings);
      accel->build(geometry);
      accel->commit();
      const CheckReport report = checkAgainstAnswers(geometry, expected, *accel, rays, kBruteTolerance);
      for (const std::string& example : report.examples) UNSCOPED_INFO(example);
      CHECK(report.mismatches == 0);
      CHECK(report.occlusionMismatches == 0);
    }
  }
}

std::vector<Ray> randomAndHardRays(const SceneGeometry& geometry, std::size_t count, std::uint64_t seed) {
  std::vector<Ray> rays = randomRays(geometry.sceneBounds(), count, seed);
  const std::vector<Ray> hard = hardCaseRays(geometry, seed + 1);
  rays.insert(rays.end(), hard.begin(), hard.end());
  return rays;
}

}  // namespace

TEST_CASE("SIMD paths: every structure on every path agrees with scalar brute force on random scenes",
          "[accel][simd][differential]") {
  for (ShapeMix mix : {ShapeMix::Spheres, ShapeMix::Triangles, ShapeMix::Mixed}) {
    SceneGeometry geometry;
    populate(geometry, {.mix = mix, .count = 400, .minRelativeSize = 1e-3f, .maxRelativeSize = 0.3f, .seed = 41});
    requireEveryPathAgreesWithScalarBrute(geometry, randomAndHardRays(geometry, test::randomSamples(4000), 42));
  }
}

TEST_CASE("SIMD paths: every structure on every path agrees with scalar brute force on the built-in scenes",
          "[accel][simd]") {
  for (const char* name : {"sphereflake", "triangles"}) {
    INFO("scene " << name);
    const SceneGeometryView view = buildGeometry(makeBuiltinScene(name));
    requireEveryPathAgreesWithScalarBrute(view.geometry, randomAndHardRays(view.geometry, test::randomSamples(4000), 43));
  }
}
