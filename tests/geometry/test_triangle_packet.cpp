// The four-lane watertight test against the scalar one, lane for lane: hit or
// miss, t, u and v to the bit, for rays at vertices, through edges and at
// random over closed meshes, degenerate and far-off triangles; lanes with an
// edge function of exactly 0 are handed to the scalar test (and do occur);
// masked lanes never report; re-deciding a hit against a smaller tMax
// (packetHitBefore) answers as the scalar test with that tMax.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "geometry/mesh_asset.h"
#include "geometry/triangle_packet.h"

using namespace hgrid;

namespace {

std::vector<Triangle> testTriangles() {
  std::vector<Triangle> tris;
  const auto addMesh = [&](const MeshAsset& m) {
    for (std::size_t i = 0; i < m.triangleCount(); ++i) tris.push_back(m.triangle(i));
  };
  addMesh(makeUvSphereMesh(glm::vec3(0.1f, -0.2f, 0.3f), 1.0f, 12, 16));
  addMesh(makeBoxMesh({glm::vec3(-1.0f), glm::vec3(1.0f)}));  // axis-aligned: edge functions hit 0
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  const auto p = [&] { return glm::vec3(u(rng), u(rng), u(rng)); };
  for (int i = 0; i < 40; ++i) {
    const glm::vec3 a = p(), b = p();
    tris.push_back({a, b, p()});
    tris.push_back({a, b, 0.5f * (a + b)});  // collinear
    tris.push_back({a, a, a});               // a point
    tris.push_back({1e4f * a, 1e4f * b, 1e4f * p()});
  }
  while (tris.size() % 4 != 0) tris.push_back(tris.front());
  return tris;
}

std::vector<Ray> testRays(const std::vector<Triangle>& tris, std::size_t count) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), box(-4.0f, 4.0f);
  std::uniform_int_distribution<std::size_t> pick(0, tris.size() - 1);
  std::vector<Ray> rays;
  while (rays.size() < count) {
    const Triangle& t = tris[pick(rng)];
    const glm::vec3 o(box(rng), box(rng), box(rng));
    glm::vec3 target;
    switch (rays.size() % 4) {
      case 0: target = t.v0; break;
      case 1: target = t.v1 + (rays.size() % 8 == 1 ? 0.5f : u(rng)) * (t.v2 - t.v1); break;
      case 2: target = t.v0 + u(rng) * (t.v1 - t.v0) + u(rng) * (t.v2 - t.v0); break;
      default: target = glm::vec3(box(rng), box(rng), box(rng)); break;
    }
    if (target == o) continue;
    Ray r{o, target - o};
    if (rays.size() % 5 == 0) {
      r.tMin = 0.5f * u(rng);
      r.tMax = 0.9f + u(rng);
    }
    rays.push_back(r);
  }
  return rays;
}

}  // namespace

TEST_CASE("Triangle packet: each lane answers as the scalar watertight test", "[geometry][triangle][simd]") {
  const std::vector<Triangle> tris = testTriangles();
  std::vector<TrianglePacket> packets(tris.size() / 4);
  for (std::size_t i = 0; i < tris.size(); ++i) packets[i / 4].set(int(i % 4), tris[i]);
  const std::vector<Ray> rays = testRays(tris, 4000);

  std::size_t compared = 0, hits = 0, fallbacks = 0, wrong = 0, wrongMasked = 0, wrongBefore = 0;
  for (const Ray& r : rays) {
    const TraceRay ray(r);
    const PacketRay packetRay(ray);
    for (std::size_t k = 0; k < packets.size(); ++k) {
      const int lanes = k % 3 == 0 ? 0b0101 : 0b1111;
      PacketHits h;
      intersectTrianglePacket(packets[k], packetRay, r.tMin, r.tMax, lanes, h);
      wrongMasked += ((h.hit | h.fallback) & ~lanes) != 0;
      wrongMasked += (h.hit & h.fallback) != 0;
      for (int lane = 0; lane < 4; ++lane) {
        if (!((lanes >> lane) & 1)) continue;
        const Triangle& tri = tris[4 * k + std::size_t(lane)];
        CHECK(packets[k].get(lane).v2 == tri.v2);
        if ((h.fallback >> lane) & 1) {
          ++fallbacks;
          continue;
        }
        ++compared;
        TriangleHit th;
        const bool scalarHit = intersectTriangle(tri, ray, r.tMin, r.tMax, th);
        const bool laneHit = (h.hit >> lane) & 1;
        hits += scalarHit;
        if (scalarHit != laneHit || (scalarHit && (th.t != h.t[lane] || th.u != h.u[lane] || th.v != h.v[lane]))) {
          ++wrong;
          continue;
        }
        if (!scalarHit) continue;
        // A smaller tMax: the lane's own t (refused, the interval is open),
        // one float above it (kept) and a random one below the old tMax.
        const float tMaxes[] = {th.t, nextFloatUp(th.t), th.t + 0.5f * (std::min(r.tMax, 1e30f) - th.t)};
        for (float tBest : tMaxes) {
          if (tBest > r.tMax) continue;
          TriangleHit again;
          wrongBefore += packetHitBefore(h, lane, tBest) != intersectTriangle(tri, ray, r.tMin, tBest, again);
        }
      }
    }
  }
  INFO(compared << " lanes compared, " << hits << " hits, " << fallbacks << " handed to the scalar test");
  CHECK(hits > compared / 100);
  CHECK(fallbacks > 0);
  CHECK(wrong == 0);
  CHECK(wrongMasked == 0);
  CHECK(wrongBefore == 0);
}
