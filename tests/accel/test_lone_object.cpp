// An object alone in a wrapped grid is tested without the walk
// (wrapped_grid_lone.cpp). Against two oracles, bit for bit: the same grid's
// counted query, which still walks, and brute force. For a lone sphere,
// triangle and rotated mesh instance, over camera rays in tiles (the single
// rays, the batch calls and the packet calls), random rays and every
// hard-case family; and through edits that make an object lone, move it,
// and add another beside it, in both wrapped grids.
#include <catch2/catch.hpp>

#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "accel/brute_force.h"
#include "accel/grid/hierarchical_grid.h"
#include "check/hit_check.h"
#include "check/ray_families.h"
#include "accel/grid/wrapped_grid.h"
#include "check/ray_batch.h"

using namespace hgrid;

namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

bool sameHit(bool foundA, const Hit& a, bool foundB, const Hit& b) {
  if (foundA != foundB) return false;
  return !foundA || (sameBits(a.t, b.t) && a.object == b.object && a.primitive == b.primitive &&
                     sameBits(a.u, b.u) && sameBits(a.v, b.v));
}

std::vector<Ray> lonelyRays(const SceneGeometry& g) {
  const Aabb b = g.sceneBounds();
  const glm::vec3 eye = b.center() + glm::vec3(0.4f, 0.3f, 1.1f) * std::max(b.diagonal(), 1.0f);
  const Camera camera{eye, b.center(), {0, 1, 0}, 45.0f};
  std::vector<Ray> rays = inTileOrder(cameraRays(camera, 64, 64), 64, 64);
  for (const auto& family : {randomRays(b, 3000, 3), hardCaseRays(g, 4)}) rays.insert(rays.end(), family.begin(), family.end());
  return rays;
}

struct Differences {
  std::size_t walk = 0, brute = 0, occlusion = 0, batches = 0, hits = 0;
  std::string example;
};

// Every query of `accel` on `rays` against its counted walk and brute force.
Differences compareLone(const SceneGeometry& g, const Accelerator& accel, std::span<const Ray> rays) {
  BruteForce brute;
  brute.build(g);
  Differences d;
  const WrappedGrid& grid = dynamic_cast<const WrappedGridAccelerator&>(accel).grid();
  std::vector<Hit> packetHits(rays.size()), batchHits(rays.size());
  std::vector<std::uint8_t> packetBlocked(rays.size()), batchBlocked(rays.size());
  for (std::size_t first = 0; first < rays.size(); first += 256) {
    const std::size_t n = std::min<std::size_t>(256, rays.size() - first);
    grid.intersectPackets(rays.subspan(first, n), std::span(packetHits).subspan(first, n));
    grid.occludedPackets(rays.subspan(first, n), std::span(packetBlocked).subspan(first, n));
    accel.intersectBatch(rays.subspan(first, n), std::span(batchHits).subspan(first, n), RayCoherence::Coherent);
    accel.occludedBatch(rays.subspan(first, n), std::span(batchBlocked).subspan(first, n), RayCoherence::Coherent);
  }
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Hit direct, walked, expected;
    TraversalCounters counters;
    const bool found = accel.intersect(rays[i], direct);
    const bool foundWalking = accel.intersect(rays[i], walked, &counters);
    const bool foundBrute = brute.intersect(rays[i], expected);
    d.hits += found;
    d.walk += !sameHit(found, direct, foundWalking, walked);
    const bool wrong = !sameHit(found, direct, foundBrute, expected);
    if (wrong && d.brute++ == 0) d.example = "ray " + std::to_string(i) + " [" + describeRay(rays[i]) + "]";
    const bool blocked = brute.occluded(rays[i]);
    d.occlusion += accel.occluded(rays[i]) != blocked;
    d.batches += !sameHit(packetHits[i].valid(), packetHits[i], foundBrute, expected) ||
                 !sameHit(batchHits[i].valid(), batchHits[i], foundBrute, expected) ||
                 packetBlocked[i] != std::uint8_t(blocked) || batchBlocked[i] != std::uint8_t(blocked);
  }
  return d;
}

void requireSame(const Differences& d) {
  INFO(d.example);
  CHECK(d.walk == 0);
  CHECK(d.brute == 0);
  CHECK(d.occlusion == 0);
  CHECK(d.batches == 0);
  CHECK(d.hits > 0);
}

Shape loneShape(int kind) {
  switch (kind) {
    case 0: return makeSphere({0.3f, -0.2f, 0.1f}, 1.3f);
    case 1: return makeTriangle({-1.0f, -1.0f, 0.2f}, {1.5f, -0.8f, -0.1f}, {0.1f, 1.2f, 0.4f});
    default: {
      const auto blas = std::make_shared<const MeshBlas>(makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 24, 48));
      return makeMeshInstance(blas, glm::rotate(glm::scale(glm::mat4(1.0f), {1.0f, 0.6f, 1.4f}), 0.8f,
                                                glm::vec3(0.2f, 1.0f, 0.3f)));
    }
  }
}

}  // namespace

TEST_CASE("Lone object: tested without the walk, as the walk and brute force answer", "[accel][grid][lone]") {
  const int kind = GENERATE(0, 1, 2);
  const AccelKind grid = GENERATE(AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid);
  INFO("kind " << kind << ", " << (grid == AccelKind::HierarchicalGrid ? "hgrid" : "igrid"));
  SceneGeometry g;
  g.add(loneShape(kind));
  const auto accel = makeAccelerator(grid);
  accel->build(g);
  accel->commit();
  requireSame(compareLone(g, *accel, lonelyRays(g)));
}

TEST_CASE("Lone object: made lone by removals, moved, then joined", "[accel][grid][lone]") {
  const AccelKind kind = GENERATE(AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid);
  SceneGeometry g;
  const GeometryId a = g.add(loneShape(2));
  const GeometryId b = g.add(makeSphere({4.0f, 0.0f, 0.0f}, 0.5f));
  const GeometryId c = g.add(loneShape(1));
  const auto accel = makeAccelerator(kind);
  accel->build(g);
  accel->commit();
  BruteForce brute;
  const auto step = [&](auto&& edit) {
    edit();
    accel->commit();
    brute.build(g);
    const std::vector<Ray> rays = lonelyRays(g);
    const CheckReport report = checkAgainstOracle(g, brute, *accel, rays, kBruteTolerance);
    for (const std::string& e : report.examples) UNSCOPED_INFO(e);
    CHECK(report.mismatches == 0);
    CHECK(report.occlusionMismatches == 0);
    if (g.liveCount() == 1) requireSame(compareLone(g, *accel, rays));
  };
  // The middle one removed first, then the first: c is left, held by id.
  step([&] {
    accel->remove(b);
    g.remove(b);
  });
  step([&] {
    accel->remove(a);
    g.remove(a);
  });
  step([&] {
    g.set(c, makeTriangle({-3.0f, 1.0f, 0.5f}, {-1.0f, 1.5f, 0.0f}, {-2.0f, 3.0f, 1.0f}));
    accel->update(c);
  });
  step([&] { accel->insert(g.add(loneShape(0))); });
  step([&] {
    accel->remove(c);
    g.remove(c);
  });
}
