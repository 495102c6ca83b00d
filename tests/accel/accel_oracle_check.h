// Shared helpers of the per-structure tests (test_bvh.cpp, test_embree.cpp):
// random objects of every kind (two distinct mesh assets, so instancing and
// sharing are exercised), targeted edits that follow the protocol of
// accelerator.h on the structure and its brute-force oracle alike, and the
// one assertion every test ends in: the structure agrees with brute force on
// random and hard-case rays.
#pragma once

#include <catch2/catch.hpp>

#include <limits>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "accel/brute_force.h"
#include "check/hit_check.h"
#include "check/random_edits.h"
#include "check/ray_families.h"

namespace hgrid::test {

// Two assets of different tessellation, each meant to be instanced many times.
inline std::vector<MeshBlasPtr> twoTestMeshes() {
  return {std::make_shared<const MeshBlas>(makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 8, 12)),
          std::make_shared<const MeshBlas>(makeUvSphereMesh(glm::vec3(0.2f, 0.0f, -0.1f), 0.8f, 16, 24))};
}

// One random object of the given kind with its centre in the region and a
// size up to maxSize.
inline Shape randomShape(std::mt19937_64& rng, ShapeKind kind, const Aabb& region, float maxSize,
                         std::span<const MeshBlasPtr> meshes) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::vec3 c = region.lo + region.extent() * glm::vec3(u(rng), u(rng), u(rng));
  const float size = maxSize * (0.05f + 0.95f * u(rng));
  switch (kind) {
    case ShapeKind::Sphere: return makeSphere(c, 0.5f * size);
    case ShapeKind::Triangle: {
      const auto corner = [&] { return c + size * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f); };
      return makeTriangle(corner(), corner(), corner());
    }
    case ShapeKind::Mesh: break;
  }
  const glm::mat4 m = glm::translate(glm::mat4(1.0f), c) *
                      glm::rotate(glm::mat4(1.0f), 6.2831853f * u(rng), glm::vec3(u(rng), 1.0f, u(rng))) *
                      glm::scale(glm::mat4(1.0f), 0.5f * size * glm::vec3(1.0f, 0.6f, 0.8f));
  return makeMeshInstance(meshes[std::size_t(u(rng) * float(meshes.size())) % meshes.size()], m);
}

// A mixed scene: kinds in turn, so every kind is present.
inline void addRandomObjects(SceneGeometry& geometry, std::mt19937_64& rng, std::size_t count, const Aabb& region,
                             float maxSize, std::span<const MeshBlasPtr> meshes) {
  for (std::size_t i = 0; i < count; ++i)
    geometry.add(randomShape(rng, ShapeKind(i % 3), region, maxSize, meshes));
}

// The edits, applied to the geometry first and then to every structure given.
inline GeometryId insertObject(SceneGeometry& geometry, Shape shape, std::initializer_list<Accelerator*> structures) {
  const GeometryId id = geometry.add(std::move(shape));
  for (Accelerator* s : structures) s->insert(id);
  return id;
}

inline void setObject(SceneGeometry& geometry, GeometryId id, Shape shape,
                      std::initializer_list<Accelerator*> structures) {
  geometry.set(id, std::move(shape));
  for (Accelerator* s : structures) s->update(id);
}

inline void removeObject(SceneGeometry& geometry, GeometryId id, std::initializer_list<Accelerator*> structures) {
  for (Accelerator* s : structures) s->remove(id);  // before the geometry forgets it
  geometry.remove(id);
}

// Random rays over the scene bounds plus every hard-case family.
inline std::vector<Ray> oracleRays(const SceneGeometry& geometry, std::size_t randomCount, std::uint64_t seed) {
  Aabb bounds = geometry.sceneBounds();
  if (bounds.isEmpty()) bounds = {glm::vec3(-1.0f), glm::vec3(1.0f)};
  std::vector<Ray> rays = randomRays(bounds, randomCount, seed);
  const std::vector<Ray> hard = hardCaseRays(geometry, seed + 1);
  rays.insert(rays.end(), hard.begin(), hard.end());
  return rays;
}

// Collinear, zero-area and single-point triangles mixed with real ones,
// inserted into every structure given (commit() is the caller's).
inline void insertDegenerateTriangles(SceneGeometry& g, std::initializer_list<Accelerator*> structures) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 4.0f);
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 p(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng));
    switch (i % 4) {
      case 0: insertObject(g, makeTriangle(p, q, 0.5f * (p + q)), structures); break;
      case 1: insertObject(g, makeTriangle(p, p, q), structures); break;
      case 2: insertObject(g, makeTriangle(p, p, p), structures); break;
      default: insertObject(g, makeTriangle(p, q, glm::vec3(u(rng), u(rng), u(rng))), structures);
    }
  }
}

// Axis-dominant rays whose other two components are 0, -0, the smallest
// denormal or 1e-39 in every combination, from origins in [-1, 8]^3 (on the
// half-unit lattice when onLattice), so they run along box faces and slabs.
inline std::vector<Ray> zeroComponentRays(std::size_t count, bool onLattice) {
  const float denorm = std::numeric_limits<float>::denorm_min();
  const float zeros[] = {0.0f, -0.0f, denorm, -denorm, 1e-39f, -1e-39f};
  std::vector<Ray> rays;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<float> u(-1.0f, 8.0f);
  while (rays.size() < count) {
    const float a = zeros[rays.size() % 6], b = zeros[(rays.size() / 6) % 6];
    const float sign = rays.size() % 2 ? 1.0f : -1.0f;
    glm::vec3 d;
    switch ((rays.size() / 36) % 3) {
      case 0: d = {sign, a, b}; break;
      case 1: d = {a, sign, b}; break;
      default: d = {a, b, sign}; break;
    }
    glm::vec3 o(u(rng), u(rng), u(rng));
    if (onLattice && rays.size() % 4 < 2) o = glm::round(o * 2.0f) * 0.5f;
    rays.push_back({o - 20.0f * d, d, 0.0f, kInfinity});
  }
  return rays;
}

// The assertion: no closest-hit or any-hit disagreement with brute force.
inline void requireMatchesBrute(const SceneGeometry& geometry, const Accelerator& accel, std::span<const Ray> rays,
                                Tolerance tolerance) {
  BruteForce oracle;
  oracle.build(geometry);
  const CheckReport report = checkAgainstOracle(geometry, oracle, accel, rays, tolerance);
  std::string examples;
  for (const std::string& e : report.examples) examples += e + "\n";
  INFO(examples);
  CHECK(report.rays == rays.size());
  CHECK(report.mismatches == 0);
  CHECK(report.occlusionMismatches == 0);
}

inline void requireMatchesBrute(const SceneGeometry& geometry, const Accelerator& accel, std::size_t randomRayCount,
                                std::uint64_t seed, Tolerance tolerance) {
  const std::vector<Ray> rays = oracleRays(geometry, randomRayCount, seed);
  requireMatchesBrute(geometry, accel, rays, tolerance);
}

}  // namespace hgrid::test
