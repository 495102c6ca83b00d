// One triangle against four rays (geometry/ray_lanes.h at four lanes) lane for
// lane against the scalar intersectTriangle: hit or miss, t, u and v to the
// bit, each lane over its own interval. The rays come in groups of four:
// from one point at a triangle's vertices and edges (shared edges of closed
// meshes, an axis-aligned box whose edge functions come out exactly 0),
// groups whose rays differ in their dominant axis (kz) with the same
// signs, axis-parallel rays, and random ones; their intervals are windows
// around the aimed-at triangle's hit (tMax at the hit, refused; one float
// beyond, kept; tMin at it, refused; empty). Lanes with an edge function of
// exactly 0 are handed back (and do occur); masked lanes never report; and
// the grids' helper over a whole packet (accel/kernels/packet_shape_test.h),
// which decides those lanes by the scalar test, answers as the scalar test
// for every ray on every SIMD path the CPU has.
#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cstring>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "accel/kernels/packet_shape_test.h"
#include "geometry/mesh_asset.h"
#include "geometry/lanes_sse2.h"
#include "geometry/ray_lanes.h"

using namespace hgrid;

namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

HotShape hotTriangle(const Triangle& t) {
  HotShape h;
  h.p0 = t.v0;
  h.p1 = t.v1;
  h.p2 = t.v2;
  h.kind = ShapeKind::Triangle;
  return h;
}

std::vector<Triangle> testTriangles() {
  std::vector<Triangle> tris;
  const auto addMesh = [&](const MeshAsset& m) {
    for (std::size_t i = 0; i < m.triangleCount(); ++i) tris.push_back(m.triangle(i));
  };
  addMesh(makeUvSphereMesh(glm::vec3(0.1f, -0.2f, 0.3f), 1.0f, 8, 10));
  addMesh(makeBoxMesh({glm::vec3(-1.0f), glm::vec3(1.0f)}));  // axis-aligned: edge functions hit 0
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  const auto p = [&] { return glm::vec3(u(rng), u(rng), u(rng)); };
  for (int i = 0; i < 12; ++i) {
    const glm::vec3 a = p(), b = p();
    tris.push_back({a, b, p()});
    tris.push_back({a, b, 0.5f * (a + b)});  // collinear
    tris.push_back({a, a, a});               // a point
    tris.push_back({1e4f * a, 1e4f * b, 1e4f * p()});
  }
  return tris;
}

// The rays of one packet test and the triangle each one aims at.
struct RayCase {
  std::vector<Ray> rays;
  std::vector<std::size_t> aimedAt;
};

// A point of triangle t: a vertex, a point of an edge (its midpoint: on the
// edge a neighbour shares exactly) or of the interior, by `which`.
glm::vec3 pointOf(const Triangle& t, int which, float s, float r) {
  switch (which % 5) {
    case 0: return t.v0;
    case 1: return t.v1;
    case 2: return 0.5f * (t.v1 + t.v2);
    case 3: return t.v0 + s * (t.v2 - t.v0);
    default: return t.v0 + s * (t.v1 - t.v0) + (1.0f - s) * r * (t.v2 - t.v0);
  }
}

RayCase testRays(const std::vector<Triangle>& tris, std::size_t groups) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), box(-4.0f, 4.0f);
  std::uniform_int_distribution<std::size_t> pick(0, tris.size() - 1);
  RayCase c;
  const auto add = [&](const Ray& r, std::size_t tri) {
    c.rays.push_back(r);
    c.aimedAt.push_back(tri);
  };
  for (std::size_t g = 0; g < groups; ++g) {
    switch (g % 4) {
      case 0: {  // one origin at four points of one triangle: mostly one kz
        const std::size_t t = pick(rng);
        const glm::vec3 o(box(rng), box(rng), box(rng));
        for (int i = 0; i < 4; ++i) {
          const glm::vec3 target = pointOf(tris[t], int(g / 4) + i, u(rng), u(rng));
          add(Ray{o, target == o ? glm::vec3(0.3f, 0.2f, 1.0f) : target - o}, t);
        }
        break;
      }
      case 1: {  // the same signs, the dominant axis differing lane by lane
        const std::size_t t = pick(rng);
        const glm::vec3 target = pointOf(tris[t], int(g / 4), u(rng), u(rng));
        const glm::vec3 d0 = glm::vec3(1.0f, 0.8f + 0.1f * u(rng), 0.6f) * glm::vec3(u(rng) < 0.5f ? -1.0f : 1.0f,
                                                                                        u(rng) < 0.5f ? -1.0f : 1.0f,
                                                                                        u(rng) < 0.5f ? -1.0f : 1.0f);
        const std::array<glm::vec3, 4> dirs = {d0, glm::vec3(d0.y, d0.x, d0.z), glm::vec3(d0.z, d0.y, d0.x),
                                               glm::vec3(d0.x, d0.z, d0.y)};
        for (const glm::vec3& d : dirs) add(Ray{target - 3.0f * d, d}, t);
        break;
      }
      case 2: {  // axis-parallel rays through a vertex or edge of the box
        const std::size_t t = pick(rng);
        for (int i = 0; i < 4; ++i) {
          const int axis = (int(g) + i) % 3;
          glm::vec3 o = pointOf(tris[t], i + int(g / 4), 0.5f, 0.5f);
          glm::vec3 d(0.0f);
          d[axis] = i % 2 == 0 ? 1.0f : -1.0f;
          o[axis] -= 5.0f * d[axis];
          add(Ray{o, d}, t);
        }
        break;
      }
      default:  // random
        for (int i = 0; i < 4; ++i) {
          const glm::vec3 o(box(rng), box(rng), box(rng));
          glm::vec3 d(box(rng), box(rng), box(rng));
          if (d == glm::vec3(0.0f)) d = glm::vec3(1.0f);
          add(Ray{o, d}, pick(rng));
        }
    }
  }
  // Intervals: windows around each ray's hit on its triangle, when it hits.
  for (std::size_t i = 0; i < c.rays.size(); ++i) {
    Ray& r = c.rays[i];
    TriangleHit h;
    const bool hit = intersectTriangle(tris[c.aimedAt[i]], TraceRay(r), 0.0f, kInfinity, h);
    switch (i % 7) {
      case 0: break;  // the whole ray
      case 1:
        if (hit) r.tMax = h.t;  // at the hit: refused (the interval is open)
        break;
      case 2:
        if (hit) r.tMax = nextFloatUp(h.t);  // just beyond: kept
        break;
      case 3:
        if (hit) r.tMin = h.t;  // refused
        break;
      case 4:
        if (hit) {
          r.tMin = nextFloatDown(h.t);  // a window one float either side
          r.tMax = nextFloatUp(h.t);
        }
        break;
      case 5:
        r.tMin = 0.5f * u(rng);
        r.tMax = 0.9f + 4.0f * u(rng);
        break;
      default:
        r.tMin = r.tMax = 1.0f;  // empty
    }
  }
  return c;
}

struct Tally {
  std::size_t compared = 0, hits = 0, nearTMax = 0, fallbacks = 0, mixedGroups = 0, uniformGroups = 0;
  std::size_t wrong = 0, wrongMasked = 0, wrongHelper = 0;
};

// Every triangle against every packet of rays, group by group (with a few
// lane masks) through the kernel, and over the whole packet through the
// helper.
Tally compareLanes(const std::vector<Triangle>& tris, const RayCase& c) {
  Tally tally;
  constexpr int kCap = TrianglePacketRays::kCapacity;
  for (std::size_t first = 0; first < c.rays.size(); first += kCap) {
    const int count = int(std::min<std::size_t>(kCap, c.rays.size() - first));
    TrianglePacketRays packet;
    std::vector<TraceRay> traceRays;
    PacketObjectRays objects;  // the same rays, for the helper
    alignas(64) float tMin[kCap] = {}, tMax[kCap] = {};
    for (int i = 0; i < count; ++i) {
      const Ray& r = c.rays[first + std::size_t(i)];
      traceRays.emplace_back(r);
      packet.set(i, traceRays.back());
      objects.add(r);
      tMin[i] = r.tMin;
      tMax[i] = r.tMax;
    }
    packet.finish(count);
    objects.finish();
    for (int g = 0; 4 * g < count; ++g)
      ++(packet.groupAxes[g] == TrianglePacketRays::kMixedAxes ? tally.mixedGroups : tally.uniformGroups);

    for (std::size_t k = 0; k < tris.size(); ++k) {
      const HotShape hot = hotTriangle(tris[k]);
      for (int g = 0; 4 * g < count; ++g) {
        const int valid = count - 4 * g >= 4 ? 0xF : (1 << (count - 4 * g)) - 1;
        const int lanes = valid & ((g + int(k)) % 3 == 0 ? 0b1010 : 0b1111);
        TriangleRayLanesHits<lanes_sse2::Lanes> h;
        intersectTriangleRayLanes<lanes_sse2::Lanes>(packet, 4 * g, hot.row(0), tMin, tMax, lanes, h);
        tally.wrongMasked += ((h.hit | h.fallback) & ~lanes) != 0;
        tally.wrongMasked += (h.hit & h.fallback) != 0;
        for (int lane = 0; lane < 4; ++lane) {
          if (!(lanes >> lane & 1)) continue;
          const int r = 4 * g + lane;
          if (h.fallback >> lane & 1) {
            ++tally.fallbacks;
            continue;
          }
          ++tally.compared;
          TriangleHit th;
          const bool scalarHit = intersectTriangle(tris[k], traceRays[std::size_t(r)], tMin[r], tMax[r], th);
          const bool laneHit = h.hit >> lane & 1;
          tally.hits += scalarHit;
          tally.nearTMax += scalarHit && nextFloatUp(th.t) == tMax[r];
          if (scalarHit != laneHit ||
              (scalarHit && !(sameBits(th.t, h.t[lane]) && sameBits(th.u, h.u[lane]) && sameBits(th.v, h.v[lane]))))
            ++tally.wrong;
        }
      }

      // The helper over the whole packet, a few rays left out.
      RayMask rays = count == kCap ? ~RayMask(0) : (RayMask(1) << count) - 1;
      rays &= ~(RayMask(0x2481) << (k % 7));
      for (SimdPath path : availableSimdPaths()) {
        std::array<int, kCap> reported{};
        std::array<TriangleHit, kCap> found{};
        PacketObjectHits scratch;
        testPacketShape(packetObjectKernels(path), objects, hot, rays, tMax, scratch,
                        [&](int r, float t, float u, float v) {
                          ++reported[std::size_t(r)];
                          found[std::size_t(r)] = TriangleHit{t, u, v};
                        });
        for (int r = 0; r < count; ++r) {
          TriangleHit th;
          const bool wanted = rays >> r & 1;
          const bool scalarHit =
              wanted && intersectTriangle(tris[k], traceRays[std::size_t(r)], tMin[r], tMax[r], th);
          const TriangleHit& f = found[std::size_t(r)];
          if (reported[std::size_t(r)] != int(scalarHit) ||
              (scalarHit && !(sameBits(th.t, f.t) && sameBits(th.u, f.u) && sameBits(th.v, f.v))))
            ++tally.wrongHelper;
        }
      }
    }
  }
  return tally;
}

}  // namespace

TEST_CASE("Triangle ray packet: each lane answers as the scalar watertight test", "[geometry][triangle][simd][packets]") {
  const std::vector<Triangle> tris = testTriangles();
  // 61 rays: the packet's last group is a partial one.
  RayCase c = testRays(tris, 400);
  c.rays.resize(c.rays.size() - 3);
  const Tally t = compareLanes(tris, c);
  INFO(t.compared << " lanes compared, " << t.hits << " hits (" << t.nearTMax << " one float short of tMax), "
                  << t.fallbacks << " handed to the scalar test; groups " << t.uniformGroups << " with one shear, "
                  << t.mixedGroups << " mixed");
  CHECK(t.hits > t.compared / 200);
  CHECK(t.nearTMax > 0);
  CHECK(t.fallbacks > 0);
  CHECK(t.mixedGroups > 0);
  CHECK(t.uniformGroups > 0);
  CHECK(t.wrong == 0);
  CHECK(t.wrongMasked == 0);
  CHECK(t.wrongHelper == 0);
}

TEST_CASE("Triangle ray packet: a closed mesh seen from one point is watertight lane for lane",
          "[geometry][triangle][simd][packets][numerics]") {
  // Rays from one eye at every vertex and edge midpoint of a closed mesh, as
  // a packet's rays: each lane as the scalar test, and every ray at a point
  // of the mesh hits some triangle (through the helper, edge cases included)
  // unless it grazes the silhouette, where the rounded direction may miss.
  const MeshAsset mesh = makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 10, 12);
  std::vector<Triangle> tris;
  for (std::size_t i = 0; i < mesh.triangleCount(); ++i) tris.push_back(mesh.triangle(i));
  const glm::vec3 eye(0.37f, 0.21f, 4.0f);
  RayCase c;
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (const glm::vec3& p : {tris[i].v0, 0.5f * (tris[i].v0 + tris[i].v1)}) {
      if (glm::dot(glm::normalize(p), glm::normalize(eye - p)) < 0.2f) continue;  // the back or the silhouette
      c.rays.push_back(Ray{eye, p - eye});
      c.aimedAt.push_back(i);
    }
  const Tally t = compareLanes(tris, c);
  INFO(t.compared << " lanes compared, " << t.fallbacks << " handed to the scalar test");
  CHECK(t.wrong == 0);
  CHECK(t.wrongMasked == 0);
  CHECK(t.wrongHelper == 0);

  std::size_t missed = 0;
  constexpr int kCap = TrianglePacketRays::kCapacity;
  for (std::size_t first = 0; first < c.rays.size(); first += kCap) {
    const int count = int(std::min<std::size_t>(kCap, c.rays.size() - first));
    PacketObjectRays objects;
    alignas(64) float tMax[kCap] = {};
    for (int i = 0; i < count; ++i) {
      objects.add(c.rays[first + std::size_t(i)]);
      objects.tMin[i] = 0.0f;
      tMax[i] = kInfinity;
    }
    objects.finish();
    const RayMask all = count == kCap ? ~RayMask(0) : (RayMask(1) << count) - 1;
    for (SimdPath path : availableSimdPaths()) {
      RayMask hitAny = 0;
      PacketObjectHits scratch;
      for (const Triangle& tri : tris)
        testPacketShape(packetObjectKernels(path), objects, hotTriangle(tri), all, tMax, scratch,
                        [&](int r, float, float, float) { hitAny |= RayMask(1) << r; });
      missed += std::size_t(std::popcount(all & ~hitAny));
    }
  }
  CHECK(missed == 0);
}
