// Mesh instances' BVHs walked by packets of rays (wide_bvh_packet.h,
// MeshBlas::intersectPacket / occludedPacket) against the single-ray path:
// per ray, MeshBlas::intersect and occluded on the same object-space ray,
// bit for bit (t, u, v, triangle) wherever the packet reports no near tie,
// and for a near tie the single ray's hit within the margin of the packet's
// best. Over camera packets (8x8 tiles) of a closed UV sphere and a box
// built here, of the teapot and the bunny (HGRID_DATA_DIR), rays aimed at
// shared vertices and edges, packets with rays that miss, cut intervals, and
// short packets. Then worlds of transformed instances among spheres and
// triangles through WrappedGrid's packets, every answer the grid's single
// ray's bit for bit, and the batch calls against brute force.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "accel/brute_force.h"
#include "check/hit_check.h"
#include "accel/bvh/mesh_blas.h"
#include "check/ray_families.h"
#include "accel/grid/wrapped_grid.h"
#include "io/mesh_import.h"
#include "check/ray_batch.h"
#include "test_data.h"

using namespace hgrid;

namespace {

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// Camera rays over the whole of `bounds` from `eye`, in 8x8 tiles: the
// packets a grid hands a lone instance.
std::vector<Ray> tiledCameraRays(const Aabb& bounds, const glm::vec3& eyeOffset, int side, float fov = 40.0f) {
  const glm::vec3 centre = bounds.center();
  const glm::vec3 eye = centre + eyeOffset * bounds.diagonal();
  return inTileOrder(cameraRays(Camera{eye, centre, {0.0f, 1.0f, 0.0f}, fov}, side, side), side, side);
}

// Rays from a few eyes aimed exactly at the mesh's vertices and at points on
// its edges (where two triangles meet), 64 neighbouring targets a packet.
std::vector<Ray> sharedEdgeRays(const MeshAsset& mesh, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Aabb b = mesh.bounds();
  std::vector<Ray> rays;
  for (std::size_t tri = 0; rays.size() < count; tri = (tri + 1) % mesh.triangleCount()) {
    if (rays.size() % kMaxPacketRays == 0) tri = std::size_t(u(rng) * float(mesh.triangleCount())) % mesh.triangleCount();
    const glm::vec3 eye = b.center() + glm::vec3(1.1f, 0.7f, 1.6f + float(rays.size() / 512)) * b.diagonal();
    const Triangle t = mesh.triangle(tri);
    const glm::vec3 targets[] = {t.v0, 0.5f * (t.v0 + t.v1), t.v1 + 0.25f * (t.v2 - t.v1)};
    const glm::vec3 target = targets[rays.size() % 3];
    rays.push_back({eye, target - eye});
  }
  return rays;
}

// Intervals cut in turn: tMin past the origin, tMax short, both, none.
std::vector<Ray> withWindows(std::vector<Ray> rays, float scale, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Ray& r = rays[i];
    switch (i % 4) {
      case 0: r.tMin = scale * u(rng); break;
      case 1: r.tMax = scale * (0.5f + u(rng)); break;
      case 2:
        r.tMin = scale * (0.5f + 0.5f * u(rng));
        r.tMax = r.tMin + 0.3f * scale * u(rng);
        break;
      default:
        if (i % 16 == 3) r.tMax = r.tMin;  // an empty interval
    }
  }
  return rays;
}

struct PacketTally {
  std::size_t rays = 0, hits = 0, ties = 0, differences = 0, occlusionDifferences = 0, blocked = 0;
  std::string example;
};

// The rays in packets of `packetSize` through the BLAS, each against its
// single-ray answers.
PacketTally comparePackets(const MeshBlas& blas, std::span<const Ray> rays, std::size_t packetSize) {
  PacketTally tally;
  std::vector<BlasPacketRay> packet;
  for (std::size_t first = 0; first < rays.size(); first += packetSize) {
    const std::span<const Ray> part = rays.subspan(first, std::min(packetSize, rays.size() - first));
    packet.clear();
    for (const Ray& r : part) packet.emplace_back(r, r.tMin, r.tMax);
    const RayMask blocked = blas.occludedPacket(packet);
    blas.intersectPacket(packet);
    for (std::size_t i = 0; i < part.size(); ++i) {
      const Ray& r = part[i];
      const TraceRay ray(r);
      const BlasPacketRay& a = packet[i];
      Hit single;
      const bool found = blas.intersect(ray, r.tMin, r.tMax, single, nullptr);
      ++tally.rays;
      tally.hits += found;
      bool same;
      if (a.nearTie()) {
        // The caller asks the single ray: it must have hit within the margin.
        ++tally.ties;
        same = found && single.t < a.bound && a.hit.t < nearTieBound(single.t, r.tMax);
      } else {
        same = a.found == found && (!found || (sameBits(a.hit.t, single.t) && sameBits(a.hit.u, single.u) &&
                                               sameBits(a.hit.v, single.v) && a.primitive == single.primitive));
      }
      if (!same && tally.differences++ == 0)
        tally.example = "ray " + std::to_string(first + i) + " [" + describeRay(r) + "]: single " +
                        (found ? "t " + std::to_string(single.t) + " triangle " + std::to_string(single.primitive)
                               : "miss") +
                        ", packet " +
                        (a.found ? "t " + std::to_string(a.hit.t) + " triangle " + std::to_string(a.primitive) +
                                       (a.nearTie() ? " (near tie)" : "")
                                 : "miss");
      const bool packetBlocked = (blocked >> i & 1) != 0;
      tally.blocked += packetBlocked;
      tally.occlusionDifferences += packetBlocked != blas.occluded(ray, r.tMin, r.tMax);
    }
  }
  return tally;
}

void requireSameAnswers(const PacketTally& t) {
  INFO(t.example);
  CHECK(t.differences == 0);
  CHECK(t.occlusionDifferences == 0);
}

// Camera packets (with rays past the silhouette that miss), the same with
// cut intervals, and short packets.
void requireCameraPacketsMatch(const MeshAsset& mesh, int side) {
  const MeshBlas blas(mesh);
  const std::vector<Ray> camera = tiledCameraRays(mesh.bounds(), {0.45f, 0.35f, 1.0f}, side);
  const PacketTally full = comparePackets(blas, camera, kMaxPacketRays);
  requireSameAnswers(full);
  CHECK(full.hits > full.rays / 10);
  CHECK(full.hits < full.rays);      // some rays miss
  CHECK(full.ties <= full.hits / 50);  // a tie is a rare exception, not the path taken
  CHECK(full.blocked == full.hits);
  requireSameAnswers(comparePackets(blas, withWindows(camera, mesh.bounds().diagonal() * 1.4f, 3), kMaxPacketRays));
  requireSameAnswers(comparePackets(blas, camera, 7));
  requireSameAnswers(comparePackets(blas, std::span(camera).subspan(0, 1), 1));
  // Random rays: packets of unrelated directions are still answered right.
  requireSameAnswers(comparePackets(blas, randomRays(mesh.bounds(), 2000, 5), kMaxPacketRays));
}

MeshAsset closedSphere() { return makeUvSphereMesh(glm::vec3(0.1f, -0.2f, 0.3f), 1.5f, 40, 80); }

}  // namespace

TEST_CASE("BVH packets: camera packets over a closed sphere and a box", "[accel][bvh][packets]") {
  requireCameraPacketsMatch(closedSphere(), 128);
  requireCameraPacketsMatch(makeBoxMesh({{-1.0f, -0.5f, -2.0f}, {1.0f, 0.5f, 2.0f}}), 64);
}

TEST_CASE("BVH packets: rays through shared vertices and edges", "[accel][bvh][packets]") {
  for (const MeshAsset& mesh : {closedSphere(), makeBoxMesh({{-1.0f, -1.0f, -1.0f}, {1.0f, 1.0f, 1.0f}})}) {
    INFO(mesh.name);
    const MeshBlas blas(mesh);
    const std::vector<Ray> rays = sharedEdgeRays(mesh, 3000, 11);
    const PacketTally t = comparePackets(blas, rays, kMaxPacketRays);
    requireSameAnswers(t);
    CHECK(t.hits > t.rays / 2);
    requireSameAnswers(comparePackets(blas, withWindows(rays, 2.0f * mesh.bounds().diagonal(), 4), kMaxPacketRays));
  }
}

TEST_CASE("BVH packets: the teapot and the bunny", "[accel][bvh][packets][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  for (const char* file : {"teapot.obj", "stanford-bunny.obj"}) {
    INFO(file);
    const MeshAsset mesh = importMesh(data / file);
    requireCameraPacketsMatch(mesh, 160);
    const MeshBlas blas(mesh);
    requireSameAnswers(comparePackets(blas, sharedEdgeRays(mesh, 2000, 13), kMaxPacketRays));
  }
}

namespace {

// Instances of `assets`, rotated, scaled unevenly and moved, among a few
// spheres and triangles.
SceneGeometry instanceWorld(std::span<const MeshBlasPtr> assets, std::size_t instances, std::uint64_t seed,
                            float diagonal = 1.5f) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  SceneGeometry g;
  for (std::size_t i = 0; i < instances; ++i) {
    const MeshBlasPtr& asset = assets[i % assets.size()];
    const glm::vec3 at(6.0f * u(rng), 3.0f * u(rng), 6.0f * u(rng));
    const float size = diagonal / asset->bounds().diagonal();
    const glm::mat4 m = glm::translate(glm::mat4(1.0f), at) *
                        glm::rotate(glm::mat4(1.0f), 6.2831853f * u(rng), glm::vec3(u(rng), 1.0f, u(rng) - 0.5f)) *
                        glm::scale(glm::mat4(1.0f), size * glm::vec3(1.0f, 0.5f + u(rng), 0.8f));
    g.add(makeMeshInstance(asset, m));
  }
  for (int i = 0; i < 3; ++i) {
    const glm::vec3 c(6.0f * u(rng), 3.0f * u(rng), 6.0f * u(rng));
    g.add(makeSphere(c, 0.4f));
    g.add(makeTriangle(c + glm::vec3(-1, 0, 0), c + glm::vec3(1, 0.2f, 0), c + glm::vec3(0, 1, 0.3f)));
  }
  return g;
}

// Camera packets over the world, the rays from a light towards their hits
// (shadow-like, coherent from one point), rays aimed at the instances'
// vertices, and the camera rays with cut intervals.
std::vector<Ray> worldRays(const SceneGeometry& g, int side) {
  const Aabb b = g.sceneBounds();
  std::vector<Ray> rays = tiledCameraRays(b, {0.3f, 0.5f, 0.9f}, side, 50.0f);
  const std::size_t cameraCount = rays.size();
  BruteForce brute;
  brute.build(g);
  const glm::vec3 light = b.center() + glm::vec3(-0.4f, 1.0f, 0.3f) * b.diagonal();
  for (std::size_t i = 0; i < cameraCount; ++i) {
    Hit hit;
    if (brute.intersect(rays[i], hit)) rays.push_back({light, rays[i].at(hit.t) - light, 0.0f, 0.999f});
  }
  const glm::vec3 eye = b.center() + glm::vec3(0.3f, 0.5f, 0.9f) * b.diagonal();
  for (GeometryId id : g.liveIds()) {
    const auto* inst = std::get_if<MeshInstance>(&g.shape(id));
    if (inst == nullptr) continue;
    const MeshAsset& mesh = inst->blas->mesh();
    for (std::size_t k = 0; k < std::min<std::size_t>(mesh.positions.size(), 256); ++k) {
      const glm::vec3 p = glm::vec3(inst->objectToWorld * glm::vec4(mesh.positions[k], 1.0f));
      rays.push_back({eye, p - eye});
    }
  }
  const std::vector<Ray> windows = withWindows({rays.begin(), rays.begin() + std::ptrdiff_t(cameraCount)},
                                               b.diagonal(), 7);
  rays.insert(rays.end(), windows.begin(), windows.end());
  return rays;
}

void requireGridPacketsMatch(const SceneGeometry& g, std::span<const Ray> rays) {
  BruteForce brute;
  brute.build(g);
  const std::vector<Answer> bruteAnswers = closestHits(brute, rays);
  struct Config {
    AccelKind kind;
    AccelSettings settings;
    const char* label;
  };
  for (const Config& config : {Config{AccelKind::HierarchicalGrid, {}, "hgrid"},
                               Config{AccelKind::HierarchicalGrid, {.branching = 4}, "hgrid (branching 4)"},
                               Config{AccelKind::InteractiveGrid, {}, "igrid"}}) {
    INFO(config.label);
    const auto accel = makeAccelerator(config.kind, config.settings);
    accel->build(g);
    accel->commit();
    const WrappedGrid& grid = dynamic_cast<const WrappedGridAccelerator&>(*accel).grid();
    std::vector<Hit> hits(rays.size());
    std::vector<std::uint8_t> blocked(rays.size());
    for (std::size_t first = 0; first < rays.size(); first += 256) {
      const std::size_t n = std::min<std::size_t>(256, rays.size() - first);
      grid.intersectPackets(rays.subspan(first, n), std::span(hits).subspan(first, n));
      grid.occludedPackets(rays.subspan(first, n), std::span(blocked).subspan(first, n));
    }
    std::size_t differences = 0, occlusionDifferences = 0, meshHits = 0;
    std::string example;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      Hit single;
      const bool found = accel->intersect(rays[i], single);
      if (!found) single = Hit{};
      meshHits += found && g.kind(single.object) == ShapeKind::Mesh;
      const Hit& p = hits[i];
      const bool same = p.valid() == found && sameBits(p.t, single.t) && p.object == single.object &&
                        p.primitive == single.primitive && sameBits(p.u, single.u) && sameBits(p.v, single.v);
      if (!same && differences++ == 0)
        example = "ray " + std::to_string(i) + " [" + describeRay(rays[i]) + "]: single " +
                  (found ? "object " + std::to_string(single.object) + " t " + std::to_string(single.t) : "miss") +
                  ", packet " + (p.valid() ? "object " + std::to_string(p.object) + " t " + std::to_string(p.t) : "miss");
      occlusionDifferences += blocked[i] != std::uint8_t(accel->occluded(rays[i]));
    }
    INFO(example);
    CHECK(differences == 0);
    CHECK(occlusionDifferences == 0);
    CHECK(meshHits > rays.size() / 20);  // the instances are really hit
    const CheckReport report =
        checkAgainstAnswers(g, bruteAnswers, *accel, rays, kBruteTolerance, true, RayCoherence::Coherent);
    for (const std::string& e : report.examples) UNSCOPED_INFO(e);
    CHECK(report.mismatches == 0);
    CHECK(report.occlusionMismatches == 0);
  }
}

}  // namespace

TEST_CASE("BVH packets: transformed instances through the grids' packets", "[accel][bvh][packets]") {
  const std::vector<MeshBlasPtr> assets = {
      std::make_shared<const MeshBlas>(closedSphere()),
      std::make_shared<const MeshBlas>(makeBoxMesh({{-1.0f, -0.5f, -0.7f}, {1.0f, 0.5f, 0.7f}})),
      std::make_shared<const MeshBlas>(makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 12, 20))};
  SECTION("several instances") {
    const SceneGeometry g = instanceWorld(assets, 12, 3);
    requireGridPacketsMatch(g, worldRays(g, 96));
  }
  SECTION("an instance on a ground of two triangles") {
    SceneGeometry g;
    g.add(makeMeshInstance(assets[0], glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 1.3f, 0.9f))));
    g.add(makeTriangle({-4, -2.5f, -4}, {4, -2.5f, -4}, {4, -2.5f, 4}));
    g.add(makeTriangle({-4, -2.5f, -4}, {4, -2.5f, 4}, {-4, -2.5f, 4}));
    requireGridPacketsMatch(g, worldRays(g, 96));
  }
  SECTION("one instance alone (wrapped_grid_lone.cpp: the BVH without the walk)") {
    SceneGeometry g;
    g.add(makeMeshInstance(assets[0], glm::rotate(glm::mat4(1.0f), 0.7f, glm::vec3(0.3f, 1.0f, 0.2f))));
    requireGridPacketsMatch(g, worldRays(g, 96));
  }
}

TEST_CASE("BVH packets: the teapot and the bunny as instances through the grids' packets",
          "[accel][bvh][packets][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  const std::vector<MeshBlasPtr> assets = {std::make_shared<const MeshBlas>(importMesh(data / "teapot.obj")),
                                           std::make_shared<const MeshBlas>(importMesh(data / "stanford-bunny.obj"))};
  SceneGeometry alone;
  alone.add(makeMeshInstance(assets[1], glm::mat4(1.0f)));
  requireGridPacketsMatch(alone, worldRays(alone, 128));
  const SceneGeometry world = instanceWorld(assets, 6, 5, 3.0f);
  requireGridPacketsMatch(world, worldRays(world, 96));
}
