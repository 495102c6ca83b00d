// Coherent packets through the wrapped grids (wrapped_grid_packets.cpp)
// against two oracles: the same grid's single-ray walk, bit for bit (hit or
// miss, distance, object, primitive, barycentrics, and the occluded flag),
// and brute force by `hgrid check`'s rule through the batch calls. Over the
// built-in scenes' camera rays in 8x8 tiles (the renderer's packets) and
// their shadow rays, closed meshes and the teapot as triangle objects with
// rays through their vertices and edges (the triangle kernel's exact-zero
// edge functions), random scenes after random edits (far moves wrap
// objects outside the physical box), every hard-case family, packets mixing
// directions, rays with tMin/tMax limits and zero, negative-zero and
// denormal direction components mixed into the same batches.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include "accel/accel_oracle_check.h"
#include "accel/grid/hierarchical_grid.h"
#include "accel/grid/interactive_grid.h"
#include "accel/scene_fixtures.h"
#include "geometry/mesh_asset.h"
#include "io/mesh_import.h"
#include "check/ray_batch.h"
#include "render/tracer.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_shapes.h"
#include "test_data.h"
#include "test_budget.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

struct GridConfig {
  AccelKind kind;
  AccelSettings settings;
  const char* label;
};

std::vector<GridConfig> wrappedGrids() {
  return {{AccelKind::HierarchicalGrid, {}, "hgrid (branching 2)"},
          {AccelKind::HierarchicalGrid, {.branching = 4}, "hgrid (branching 4)"},
          {AccelKind::HierarchicalGrid, {.cellsPerAxis = 2}, "hgrid (2 cells per axis)"},
          {AccelKind::HierarchicalGrid, {.bricks = false}, "hgrid (pure)"},
          {AccelKind::InteractiveGrid, {}, "igrid"}};
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// The camera's rays in tiles, then shadow rays from the hits to each point
// light (as the renderer starts them), grouped by light.
std::vector<Ray> cameraAndShadowRays(const Scene& scene, const SceneGeometryView& view, int side) {
  std::vector<Ray> rays = inTileOrder(cameraRays(scene.camera, side, side), side, side);
  BruteForce brute;
  brute.build(view.geometry);
  const Tracer tracer(scene, view, brute);
  const std::size_t primaryCount = rays.size();
  for (const PointLight& light : scene.pointLights)
    for (std::size_t i = 0; i < primaryCount; ++i) {
      Hit hit;
      if (!brute.intersect(rays[i], hit)) continue;
      const SurfacePoint s = tracer.surfaceAt(rays[i], hit);
      rays.push_back(shadowRayTo(offsetRayOrigin(s.position, s.normal), light.position));
    }
  return rays;
}

// Packets against single rays (bit for bit) and against brute force.
void requirePacketsMatch(const SceneGeometry& g, std::span<const Ray> rays, std::size_t batchSize = 256) {
  BruteForce brute;
  brute.build(g);
  const std::vector<Answer> bruteAnswers = closestHits(brute, rays);
  std::size_t packetRays = 0;
  for (const Ray& ray : rays) packetRays += packetOctant(ray) >= 0;
  CHECK(packetRays > rays.size() / 2);  // most rays go through packets: the check is not vacuous
  for (const GridConfig& config : wrappedGrids()) {
    DYNAMIC_SECTION(config.label) {
      const auto accel = makeAccelerator(config.kind, config.settings);
      accel->build(g);
      accel->commit();
      std::vector<Hit> hits(rays.size());
      std::vector<std::uint8_t> blocked(rays.size(), 2);
      for (std::size_t first = 0; first < rays.size(); first += batchSize) {
        const std::size_t n = std::min(batchSize, rays.size() - first);
        // The packet walk itself, as the coherent batch calls take it.
        const WrappedGrid& grid = dynamic_cast<const WrappedGridAccelerator&>(*accel).grid();
        grid.intersectPackets(rays.subspan(first, n), std::span(hits).subspan(first, n));
        grid.occludedPackets(rays.subspan(first, n), std::span(blocked).subspan(first, n));
      }
      std::size_t differences = 0, occlusionDifferences = 0, hitCount = 0;
      std::string example;
      for (std::size_t i = 0; i < rays.size(); ++i) {
        Hit single;
        const bool found = accel->intersect(rays[i], single);
        if (!found) single = Hit{};
        hitCount += found;
        const Hit& packet = hits[i];
        const bool same = packet.valid() == found && sameBits(packet.t, single.t) && packet.object == single.object &&
                          packet.primitive == single.primitive && sameBits(packet.u, single.u) &&
                          sameBits(packet.v, single.v);
        if (!same && differences++ == 0)
          example = "ray " + std::to_string(i) + " [" + describeRay(rays[i]) + "]: single " +
                    (found ? "object " + std::to_string(single.object) + " t " + std::to_string(single.t) : "miss") +
                    ", packet " +
                    (packet.valid() ? "object " + std::to_string(packet.object) + " t " + std::to_string(packet.t)
                                    : "miss");
        if (blocked[i] != std::uint8_t(accel->occluded(rays[i]))) ++occlusionDifferences;
      }
      INFO(example);
      CHECK(differences == 0);
      CHECK(occlusionDifferences == 0);
      CHECK(hitCount > 0);

      const CheckReport report = checkAgainstAnswers(g, bruteAnswers, *accel, rays, kBruteTolerance, true,
                                                     RayCoherence::Coherent);
      for (const std::string& e : report.examples) UNSCOPED_INFO(e);
      CHECK(report.mismatches == 0);
      CHECK(report.occlusionMismatches == 0);
    }
  }
}

void requireSceneMatches(const Scene& scene, int side) {
  const SceneGeometryView view = buildGeometry(scene);
  std::vector<Ray> rays = cameraAndShadowRays(scene, view, side);
  const std::vector<Ray> hard = hardCaseRays(view.geometry, 3);
  rays.insert(rays.end(), hard.begin(), hard.end());
  requirePacketsMatch(view.geometry, rays);
}

// Rays with their intervals cut: tMin past the origin, tMax short of the
// scene, some empty, one a point.
std::vector<Ray> limitedRays(std::vector<Ray> rays, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Ray& r = rays[i];
    switch (i % 4) {
      case 0: r.tMin = 20.0f * u(rng); break;
      case 1: r.tMax = 0.1f + 20.0f * u(rng); break;
      case 2:
        r.tMin = 10.0f * u(rng);
        r.tMax = r.tMin + 5.0f * u(rng);
        break;
      default:
        if (i % 64 == 3) r.tMax = r.tMin;  // an empty interval
        if (i % 64 == 7) r.tMax = r.tMin - 1.0f;
    }
  }
  return rays;
}

}  // namespace

TEST_CASE("Grid packets: the sphereflake's camera and shadow rays", "[accel][packets]") {
  requireSceneMatches(makeSphereflakeScene(3), 96);
}

TEST_CASE("Grid packets: the triangles and Cornell scenes", "[accel][packets]") {
  requireSceneMatches(makeTrianglesScene(), 96);
  requireSceneMatches(makeCornellScene(), 96);
}

TEST_CASE("Grid packets: random scenes after random edits, objects wrapped outside the box", "[accel][packets]") {
  const ShapeMix mix = GENERATE(ShapeMix::Mixed, ShapeMix::Spheres, ShapeMix::Triangles, ShapeMix::Meshes);
  // Never rebuilt, the grids keep every far move wrapped; at the default
  // threshold they rebuild on the way.
  const float threshold = GENERATE(1e30f, AccelSettings{}.rebuildThreshold);
  INFO("mix " << int(mix) << ", rebuild threshold " << threshold);
  // Built first, then edited: far moves leave objects outside the physical
  // box, held wrapped (a rebuild from scratch would hold none outside).
  SceneGeometry base;
  populate(base, {.mix = mix, .count = 400, .minRelativeSize = 1e-3f, .maxRelativeSize = 0.3f, .seed = 17});
  BruteForce brute;
  brute.build(base);
  RandomEditor editor(base, 23);
  editor.addStructure(brute);
  std::vector<std::unique_ptr<Accelerator>> grids;
  for (GridConfig config : wrappedGrids()) {
    config.settings.rebuildThreshold = threshold;
    grids.push_back(makeAccelerator(config.kind, config.settings));
    grids.back()->build(base);
    editor.addStructure(*grids.back());
  }
  editor.run(1000);
  brute.commit();
  for (auto& grid : grids) grid->commit();
  std::size_t outside = 0;
  for (GeometryId id : base.liveIds()) outside += dynamic_cast<const WrappedGridAccelerator&>(*grids[0]).grid().isOutside(id);
  if (threshold > 1e29f) CHECK(outside > 0);

  const std::vector<Ray> rays = oracleRays(base, test::randomSamples(4000), 29);  // random (mixed directions), then the hard cases
  const std::vector<Answer> bruteAnswers = closestHits(brute, rays);
  for (std::size_t k = 0; k < grids.size(); ++k) {
    INFO(wrappedGrids()[k].label);
    const Accelerator& grid = *grids[k];
    std::vector<Hit> hits(rays.size());
    std::vector<std::uint8_t> blocked(rays.size());
    const WrappedGrid& packets = dynamic_cast<const WrappedGridAccelerator&>(grid).grid();
    packets.intersectPackets(rays, hits);
    packets.occludedPackets(rays, blocked);
    std::size_t differences = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      Hit single;
      if (!grid.intersect(rays[i], single)) single = Hit{};
      differences += !(sameBits(hits[i].t, single.t) && hits[i].object == single.object &&
                       hits[i].primitive == single.primitive && sameBits(hits[i].u, single.u) &&
                       sameBits(hits[i].v, single.v)) ||
                     blocked[i] != std::uint8_t(grid.occluded(rays[i]));
    }
    CHECK(differences == 0);
    const CheckReport report =
        checkAgainstAnswers(base, bruteAnswers, grid, rays, kBruteTolerance, true, RayCoherence::Coherent);
    for (const std::string& e : report.examples) UNSCOPED_INFO(e);
    CHECK(report.mismatches == 0);
    CHECK(report.occlusionMismatches == 0);
  }
}

TEST_CASE("Grid packets: mixed directions, interval limits and zero components in one batch", "[accel][packets]") {
  SceneGeometry g;
  populate(g, {.mix = ShapeMix::Mixed, .count = 500, .minRelativeSize = 1e-3f, .maxRelativeSize = 0.2f, .seed = 3});
  // Random rays (every octant, interleaved), the same with cut intervals,
  // and axis rays with 0, -0 and denormal components between them, so each
  // batch mixes packet rays with rays the single-ray walk takes.
  const std::vector<Ray> random = randomRays(g.sceneBounds(), 3000, 5);
  const std::vector<Ray> limited = limitedRays(random, 6);
  const std::vector<Ray> zeros = zeroComponentRays(600, true);
  std::vector<Ray> rays;
  for (std::size_t i = 0; i < random.size(); ++i) {
    rays.push_back(random[i]);
    rays.push_back(limited[i]);
    if (i < zeros.size()) rays.push_back(zeros[i]);
  }
  requirePacketsMatch(g, rays, 200);
  requirePacketsMatch(g, rays, 7);  // short batches: packets of a few rays
}

// Rays from one eye at every vertex and edge midpoint of the scene's
// triangles, in object order, so neighbouring triangles' shared vertices
// and edges come in the same packets (their edge functions are exactly 0
// there, and the packets' triangle kernel hands those lanes to the scalar
// test).
std::vector<Ray> raysAtVertices(const SceneGeometry& g, const glm::vec3& eye) {
  std::vector<Ray> rays;
  for (GeometryId id : g.liveIds()) {
    const Triangle* t = std::get_if<Triangle>(&g.shape(id));
    if (t == nullptr) continue;
    for (const glm::vec3& p : {t->v0, 0.5f * (t->v0 + t->v1), t->v1 + 0.25f * (t->v2 - t->v1)})
      if (p != eye) rays.push_back(Ray{eye, p - eye});
  }
  return rays;
}

TEST_CASE("Grid packets: closed meshes as triangle objects, rays through their vertices and edges",
          "[accel][packets]") {
  Scene scene;
  addTriangleObjects(scene, makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 16, 24));
  addTriangleObjects(scene, makeBoxMesh({glm::vec3(1.5f, -0.5f, -0.5f), glm::vec3(2.5f, 0.5f, 0.5f)}));
  scene.camera = Camera{{0.4f, -5.0f, 0.7f}, {0.8f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 40.0f};
  scene.pointLights.push_back(PointLight{{3.0f, -4.0f, 5.0f}});
  const SceneGeometryView view = buildGeometry(scene);
  std::vector<Ray> rays = cameraAndShadowRays(scene, view, 64);
  for (const glm::vec3& eye : {scene.camera.from, glm::vec3(-3.0f, 2.0f, -2.5f)}) {
    const std::vector<Ray> atVertices = raysAtVertices(view.geometry, eye);
    rays.insert(rays.end(), atVertices.begin(), atVertices.end());
  }
  requirePacketsMatch(view.geometry, rays);
}

TEST_CASE("Grid packets: the teapot as triangle objects, camera and shadow rays", "[accel][packets][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  Scene scene;
  addTriangleObjects(scene, importMesh(data / "teapot.obj"));
  const SceneGeometryView bare = buildGeometry(scene);
  const Aabb b = bare.geometry.sceneBounds();
  const glm::vec3 centre = 0.5f * (b.lo + b.hi);
  const float size = glm::length(b.extent());
  scene.camera = Camera{centre + glm::vec3(0.4f, 0.5f, 1.6f) * size, centre, {0.0f, 1.0f, 0.0f}, 35.0f};
  scene.pointLights.push_back(PointLight{centre + glm::vec3(-1.0f, 1.5f, 0.8f) * size});
  const SceneGeometryView view = buildGeometry(scene);
  std::vector<Ray> rays = cameraAndShadowRays(scene, view, test::imageSide(80));
  const std::vector<Ray> atVertices = raysAtVertices(view.geometry, scene.camera.from);
  rays.insert(rays.end(), atVertices.begin(), atVertices.end());
  requirePacketsMatch(view.geometry, rays);
}

TEST_CASE("Grid packets: a real mesh as triangle objects", "[accel][packets][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  Scene scene;
  addTriangleObjects(scene, importMesh(data / "bunny-decimated.off"));
  const SceneGeometryView view = buildGeometry(scene);
  const Aabb b = view.geometry.sceneBounds();
  const glm::vec3 centre = 0.5f * (b.lo + b.hi);
  constexpr int kSide = test::imageSide(96);
  const Camera camera{centre + glm::vec3(0.3f, 0.4f, 2.2f) * glm::length(b.extent()), centre, {0, 1, 0}, 35.0f};
  const std::vector<Ray> scanlines = cameraRays(camera, kSide, kSide);
  std::vector<Ray> rays = inTileOrder(scanlines, kSide, kSide);
  const std::vector<Ray> hard = hardCaseRays(view.geometry, 9);
  rays.insert(rays.end(), hard.begin(), hard.end());
  requirePacketsMatch(view.geometry, rays);
}
