// The mesh BLAS's 4-wide BVH and leaf-ordered triangles against two oracles:
// the binary SAH tree it is collapsed from, traversed as the BLAS did before
// (scalar slab test, triangles read through the index array), and brute
// force over every triangle. Closest hits must agree bit for bit in t (and in
// u, v and the triangle when there is no tie), any-hits exactly. Rays are
// random, aimed at vertices and at points on edges, started on vertices, and
// axis-parallel with 0 / -0 / denormal components along a lattice of boxes'
// faces. Also the collapsed tree's shape: every leaf run once, children
// inside their parents, no deeper than the binary tree.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <random>
#include <sstream>
#include <string>

#include "accel/accel_oracle_check.h"
#include "accel/bvh/mesh_blas.h"
#include "accel/bvh/wide_bvh.h"
#include "io/mesh_import.h"
#include "test_data.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

struct MeshAnswer {
  bool hit = false;
  float t = 0.0f, u = 0.0f, v = 0.0f;
  std::uint32_t primitive = 0;
};

std::vector<Aabb> triangleBoxes(const MeshAsset& mesh) {
  std::vector<Aabb> boxes(mesh.triangleCount());
  for (std::size_t i = 0; i < boxes.size(); ++i) boxes[i] = mesh.triangle(i).bounds();
  return boxes;
}

// The BLAS as it was: the binary tree over the indexed mesh.
struct BinaryOracle {
  const MeshAsset& mesh;
  BvhTree tree;

  explicit BinaryOracle(const MeshAsset& m) : mesh(m) { tree.build(triangleBoxes(m)); }

  MeshAnswer closest(const TraceRay& ray, float tMin, float tMax) const {
    MeshAnswer a;
    tree.closestHit(ray, tMin, tMax, [&](std::uint32_t tri, float& tBest) {
      TriangleHit th;
      if (!intersectTriangle(mesh.triangle(tri), ray, tMin, tBest, th)) return false;
      tBest = th.t;
      a = {true, th.t, th.u, th.v, tri};
      return true;
    });
    return a;
  }
  bool any(const TraceRay& ray, float tMin, float tMax) const {
    return tree.anyHit(ray, tMin, tMax, [&](std::uint32_t tri) {
      TriangleHit th;
      return intersectTriangle(mesh.triangle(tri), ray, tMin, tMax, th);
    });
  }
};

MeshAnswer bruteClosest(const MeshAsset& mesh, const TraceRay& ray, float tMin, float tMax) {
  MeshAnswer a;
  for (std::uint32_t tri = 0; tri < mesh.triangleCount(); ++tri) {
    TriangleHit th;
    if (!intersectTriangle(mesh.triangle(tri), ray, tMin, tMax, th)) continue;
    tMax = th.t;
    a = {true, th.t, th.u, th.v, tri};
  }
  return a;
}

bool bruteAny(const MeshAsset& mesh, const TraceRay& ray, float tMin, float tMax) {
  for (std::uint32_t tri = 0; tri < mesh.triangleCount(); ++tri) {
    TriangleHit th;
    if (intersectTriangle(mesh.triangle(tri), ray, tMin, tMax, th)) return true;
  }
  return false;
}

MeshAnswer blasClosest(const MeshBlas& blas, const TraceRay& ray, float tMin, float tMax,
                       TraversalCounters* counters = nullptr) {
  Hit h;
  if (!blas.intersect(ray, tMin, tMax, h, counters)) return {};
  return {true, h.t, h.u, h.v, h.primitive};
}

// Float steps between two finite floats of the same sign.
std::uint32_t ulpsBetween(float a, float b) {
  const auto ia = std::bit_cast<std::int32_t>(a), ib = std::bit_cast<std::int32_t>(b);
  return ia > ib ? std::uint32_t(ia - ib) : std::uint32_t(ib - ia);
}

// The reported triangle, re-tested on its own, gives the reported t, u, v to
// the bit, and t is the expected one. Where several triangles meet (a shared
// vertex or edge) each has its own t an ulp or two apart, and which of them
// a search keeps depends on the order it tests them in: the watertight test
// compares the scaled distance against tMax * |det| before dividing, so a
// triangle at t' = tBest - 1 ulp can be refused. Such a near tie agrees when
// the expected triangle really is hit at the expected t and the two are
// within kTieUlps.
constexpr std::uint32_t kTieUlps = 4;

bool agrees(const MeshAsset& mesh, const TraceRay& ray, float tMin, float tMax, const MeshAnswer& expected,
            const MeshAnswer& actual) {
  if (expected.hit != actual.hit) return false;
  if (!expected.hit) return true;
  if (actual.primitive >= mesh.triangleCount()) return false;
  TriangleHit th;
  if (!intersectTriangle(mesh.triangle(actual.primitive), ray, tMin, tMax, th)) return false;
  if (th.t != actual.t || th.u != actual.u || th.v != actual.v) return false;
  if (actual.t == expected.t) return true;
  TriangleHit te;
  return intersectTriangle(mesh.triangle(expected.primitive), ray, tMin, tMax, te) && te.t == expected.t &&
         ulpsBetween(actual.t, expected.t) <= kTieUlps;
}

// Random rays, rays at vertices and at points on edges (from outside and
// from the mesh's centre), and rays leaving a vertex, some with a finite
// interval so tMin and tMax clip inside the mesh.
std::vector<Ray> meshRays(const MeshAsset& mesh, std::size_t count, std::uint64_t seed) {
  const Aabb b = mesh.bounds();
  std::vector<Ray> rays = randomRays(b, count / 4, seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::uniform_int_distribution<std::size_t> pickTri(0, mesh.triangleCount() - 1);
  const glm::vec3 lo = b.lo - b.extent(), span = 3.0f * b.extent();
  while (rays.size() < count) {
    const Triangle tri = mesh.triangle(pickTri(rng));
    const glm::vec3 corners[] = {tri.v0, tri.v1, tri.v2};
    const int k = int(rays.size() % 3);
    const float s = rays.size() % 2 ? 0.5f : u(rng);
    glm::vec3 target;
    switch ((rays.size() / 3) % 3) {
      case 0: target = corners[k]; break;
      case 1: target = corners[k] + s * (corners[(k + 1) % 3] - corners[k]); break;
      default: target = tri.v0 + u(rng) * (tri.v1 - tri.v0) + u(rng) * (tri.v2 - tri.v0); break;
    }
    glm::vec3 o = lo + span * glm::vec3(u(rng), u(rng), u(rng));
    if (rays.size() % 5 == 0 && b.center() != target) o = b.center();
    if (rays.size() % 7 == 0) {
      // Leaving the vertex: the hit at t ~ 0 is excluded by tMin = 0 or not.
      rays.push_back({corners[k], o - corners[k]});
      continue;
    }
    if (glm::length(target - o) == 0.0f) continue;
    Ray r{o, target - o};
    if (rays.size() % 4 == 0) {
      r.tMin = 0.3f * u(rng);
      r.tMax = 0.7f + u(rng);
    }
    rays.push_back(r);
  }
  return rays;
}

struct Mismatches {
  std::size_t binary = 0, brute = 0, any = 0, counted = 0, hits = 0;
  std::string examples;
  void note(const std::string& what, const Ray& r, const MeshAnswer& expected, const MeshAnswer& actual) {
    if (examples.size() > 2000) return;
    std::ostringstream out;
    out.precision(9);
    out << what << " on " << describeRay(r) << ": expected " << (expected.hit ? "hit" : "miss") << " t " << expected.t
        << " triangle " << expected.primitive << ", got " << (actual.hit ? "hit" : "miss") << " t " << actual.t
        << " triangle " << actual.primitive << "\n";
    examples += out.str();
  }
};

// bruteEvery: brute force on every bruteEvery-th ray (it costs a test per
// triangle), never for 0.
Mismatches compare(const MeshAsset& mesh, std::span<const Ray> rays, std::size_t bruteEvery) {
  const MeshBlas blas(mesh);
  const BinaryOracle binary(mesh);
  Mismatches m;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Ray& r = rays[i];
    const TraceRay ray(r);
    const MeshAnswer wide = blasClosest(blas, ray, r.tMin, r.tMax);
    m.hits += wide.hit;
    const MeshAnswer fromBinary = binary.closest(ray, r.tMin, r.tMax);
    if (!agrees(mesh, ray, r.tMin, r.tMax, fromBinary, wide)) {
      ++m.binary;
      m.note("binary BVH", r, fromBinary, wide);
    }
    const bool occluded = blas.occluded(ray, r.tMin, r.tMax);
    m.any += occluded != binary.any(ray, r.tMin, r.tMax) || occluded != wide.hit;
    TraversalCounters counters;
    const MeshAnswer counted = blasClosest(blas, ray, r.tMin, r.tMax, &counters);
    m.counted += !agrees(mesh, ray, r.tMin, r.tMax, wide, counted) ||
                 (counted.hit && (counters.cellsVisited == 0 || counters.objectsTested == 0));
    if (bruteEvery == 0 || i % bruteEvery != 0) continue;
    const MeshAnswer brute = bruteClosest(mesh, ray, r.tMin, r.tMax);
    if (!agrees(mesh, ray, r.tMin, r.tMax, brute, wide)) {
      ++m.brute;
      m.note("brute force", r, brute, wide);
    }
    if (occluded != bruteAny(mesh, ray, r.tMin, r.tMax)) {
      ++m.any;
      m.note("brute-force any hit", r, {!occluded}, {occluded});
    }
  }
  return m;
}

// minHitFraction: the rays must really exercise the mesh.
void requireAgreement(const MeshAsset& mesh, std::span<const Ray> rays, std::size_t bruteEvery,
                      double minHitFraction = 0.1) {
  const Mismatches m = compare(mesh, rays, bruteEvery);
  INFO(m.examples);
  INFO(mesh.name << ": " << mesh.triangleCount() << " triangles, " << rays.size() << " rays, " << m.hits << " hits");
  CHECK(double(m.hits) > minHitFraction * double(rays.size()));
  CHECK(m.binary == 0);
  CHECK(m.brute == 0);
  CHECK(m.any == 0);
  CHECK(m.counted == 0);
}

MeshAsset appended(MeshAsset a, const MeshAsset& b) {
  const auto base = std::uint32_t(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (std::uint32_t i : b.indices) a.indices.push_back(base + i);
  return a;
}

// Unit boxes on the integer lattice of [first, 7]^3 (every other cell),
// whose faces lie on the planes that zeroComponentRays run along.
MeshAsset boxLattice(int first = 0) {
  MeshAsset mesh;
  mesh.name = "box lattice from " + std::to_string(first);
  for (int x = first; x < 7; ++x)
    for (int y = first; y < 7; ++y)
      for (int z = first; z < 7; ++z)
        if ((x + y + z) % 2 == 0) {
          const glm::vec3 lo{float(x), float(y), float(z)};
          mesh = appended(std::move(mesh), makeBoxMesh({lo, lo + glm::vec3(1.0f)}));
        }
  return mesh;
}

void checkTreeShape(const MeshAsset& mesh) {
  BvhTree binary;
  binary.build(triangleBoxes(mesh));
  const WideBvh wide(binary);
  std::vector<int> covered(mesh.triangleCount(), 0);
  const auto nodes = wide.nodes();
  REQUIRE(!nodes.empty());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const WideBvhNode& n = nodes[k];
    REQUIRE(n.childCount >= 1);
    REQUIRE(n.childCount <= WideBvhNode::kWidth);
    CHECK((n.childCount >= 2 || nodes.size() == 1));
    for (int i = 0; i < n.childCount; ++i) {
      if (n.isLeaf(i)) {
        Aabb leafBox;
        for (std::uint32_t p = n.child[i]; p < n.child[i] + n.count[i]; ++p) {
          ++covered[binary.primitiveOrder()[p]];
          leafBox.extend(mesh.triangle(binary.primitiveOrder()[p]).bounds());
        }
        CHECK(n.childBounds(i).contains(leafBox));
        continue;
      }
      REQUIRE(n.child[i] > k);
      REQUIRE(n.child[i] < nodes.size());
      const WideBvhNode& c = nodes[n.child[i]];
      for (int j = 0; j < c.childCount; ++j) CHECK(n.childBounds(i).contains(c.childBounds(j)));
    }
  }
  CHECK(std::all_of(covered.begin(), covered.end(), [](int c) { return c == 1; }));
  CHECK(nodes.size() <= binary.nodeCount());
  CHECK(wide.depth() <= BvhTree::kMaxDepth);
}

}  // namespace

TEST_CASE("Wide BVH: the collapsed tree holds every triangle once, children inside parents", "[accel][bvh][wide]") {
  checkTreeShape(makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 16, 24));
  checkTreeShape(boxLattice());
  checkTreeShape(makeBoxMesh({glm::vec3(0.0f), glm::vec3(1.0f)}));  // 12 triangles: a leafy root
  MeshAsset one;
  one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.indices = {0, 1, 2};
  checkTreeShape(one);  // the root is a leaf
}

TEST_CASE("Wide BVH: the test meshes agree with the binary BVH and brute force", "[accel][bvh][wide]") {
  for (const MeshBlasPtr& blas : twoTestMeshes()) requireAgreement(blas->mesh(), meshRays(blas->mesh(), 20000, 3), 1);
  const MeshAsset lattice = boxLattice();
  requireAgreement(lattice, meshRays(lattice, 20000, 4), 1);
}

TEST_CASE("Wide BVH: rays with zero, negative-zero and denormal components along box faces",
          "[accel][bvh][wide][numerics]") {
  const std::vector<Ray> rays = zeroComponentRays(20000, true);
  // On the lattice through 0, zeroComponentRays starts rays 20 denormals off
  // the plane 0 with a denormal component towards it, which reach the boxes
  // on the plane at t = 20: both slab tests keep a box within the ray's
  // reach along such an axis (math/float_util.h, negligibleDirectionReach).
  requireAgreement(boxLattice(0), rays, 1);
  requireAgreement(boxLattice(1), rays, 1);
}

TEST_CASE("Wide BVH: a single triangle and an empty mesh", "[accel][bvh][wide]") {
  MeshAsset one;
  one.name = "one triangle";
  one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  one.indices = {0, 1, 2};
  requireAgreement(one, meshRays(one, 2000, 5), 1, 0.03);

  const MeshBlas empty{MeshAsset{}};
  Hit h;
  const TraceRay ray(Ray{{0, 0, -1}, {0, 0, 1}});
  CHECK_FALSE(empty.intersect(ray, 0.0f, kInfinity, h, nullptr));
  CHECK_FALSE(empty.occluded(ray, 0.0f, kInfinity));
}

TEST_CASE("Wide BVH: real meshes agree with the binary BVH and brute force", "[accel][bvh][wide][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  const MeshAsset decimated = importMesh(data / "bunny-decimated.off");
  requireAgreement(decimated, meshRays(decimated, 20000, 6), 4);
  const MeshAsset teapot = importMesh(data / "teapot.obj");
  requireAgreement(teapot, meshRays(teapot, 20000, 7), 4);
  // 69k triangles: brute force on one ray in 100.
  const MeshAsset bunny = importMesh(data / "stanford-bunny.obj");
  requireAgreement(bunny, meshRays(bunny, 30000, 8), 100);
}
