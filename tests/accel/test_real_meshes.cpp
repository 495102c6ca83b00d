// The real meshes of ../shared/data (HGRID_DATA_DIR), each triangle a world
// object, checked for every structure against an oracle: brute force where
// it is affordable, Embree for the 69k-triangle bunnies (Embree itself is
// checked against brute force on the decimated bunny first). Skips visibly
// when the data folder is missing.
#include <catch2/catch.hpp>

#include "accel/brute_force.h"
#include "check/hit_check.h"
#include "check/ray_families.h"
#include "accel/scene_fixtures.h"
#include "io/mesh_import.h"
#include "test_data.h"
#include "test_budget.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

constexpr std::size_t kBruteLimit = 10000;  // triangles; above this Embree is the oracle

SceneGeometry trianglesOf(const MeshAsset& mesh) {
  SceneGeometry g;
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const Triangle tri = mesh.triangle(t);
    g.add(makeTriangle(tri.v0, tri.v1, tri.v2));
  }
  return g;
}

std::vector<Ray> raysFor(const SceneGeometry& g, std::uint64_t seed) {
  std::vector<Ray> rays = randomRays(g.sceneBounds(), test::randomSamples(10000), seed);
  const Aabb b = g.sceneBounds();
  const glm::vec3 eye = b.center() + glm::vec3(0.9f, 0.6f, 1.2f) * b.diagonal();
  const auto camera = cameraRays(Camera{eye, b.center(), {0, 1, 0}, 40.0f}, test::imageSide(64), test::imageSide(64));
  const auto hard = hardCaseRays(g, seed + 1);
  rays.insert(rays.end(), camera.begin(), camera.end());
  rays.insert(rays.end(), hard.begin(), hard.end());
  return rays;
}

void checkMesh(const std::filesystem::path& file, std::size_t expectedTriangles) {
  const MeshAsset mesh = importMesh(file);
  REQUIRE(mesh.triangleCount() == expectedTriangles);
  const SceneGeometry g = trianglesOf(mesh);
  const bool useBrute = mesh.triangleCount() <= kBruteLimit;
  std::unique_ptr<Accelerator> oracle = makeAccelerator(useBrute ? AccelKind::Brute : AccelKind::Embree);
  oracle->build(g);
  oracle->commit();
  const std::vector<Ray> rays = raysFor(g, 5);
  const std::vector<Answer> expected = closestHits(*oracle, rays);
  std::size_t hits = 0;
  for (const Answer& a : expected) hits += a.hit;
  CHECK(hits > rays.size() / 10);  // the rays really exercise the mesh
  for (const AccelConfig& config : structuresUnderTest()) {
    if (!useBrute && config.kind == AccelKind::Embree) continue;  // it is the oracle
    INFO(file.filename().string() << " on " << config.label);
    auto accel = makeAccelerator(config.kind, config.settings);
    accel->build(g);
    accel->commit();
    const Tolerance tol = useBrute ? toleranceFor(config.kind) : kEmbreeOracleTolerance;
    const CheckReport r = checkAgainstAnswers(g, expected, *accel, rays, tol);
    for (const std::string& example : r.examples) UNSCOPED_INFO(example);
    CHECK(r.mismatches == 0);
    CHECK(r.occlusionMismatches == 0);
  }
}

}  // namespace

TEST_CASE("Real meshes: small files against brute force", "[accel][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  checkMesh(data / "bunny-decimated.off", 6966);
  checkMesh(data / "teapot.obj", 6320);
  checkMesh(data / "suzanne.obj", 968);
  checkMesh(data / "spider-binary.stl", 1368);
  checkMesh(data / "BoxTextured.glb", 12);
  checkMesh(data / "CornellBox" / "CornellBox-Original.obj", 36);
}

TEST_CASE("Real meshes: the full Stanford bunny against Embree", "[accel][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  checkMesh(data / "stanford-bunny.obj", 69451);
  checkMesh(data / "stanford-bunny-binary.ply", 69451);
}

TEST_CASE("Real meshes: a mesh as one instance equals its triangles as objects", "[accel][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  const MeshAsset mesh = importMesh(data / "bunny-decimated.off");
  const SceneGeometry triangles = trianglesOf(mesh);
  SceneGeometry instance;
  instance.add(makeMeshInstance(std::make_shared<const MeshBlas>(mesh), glm::mat4(1.0f)));
  BruteForce oracle;
  oracle.build(triangles);
  const std::vector<Ray> rays = raysFor(triangles, 9);
  const std::vector<Answer> expected = closestHits(oracle, rays);
  for (const AccelConfig& config : structuresUnderTest()) {
    INFO("structure: " << config.label);
    auto accel = makeAccelerator(config.kind, config.settings);
    accel->build(instance);
    accel->commit();
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      // One instance against many triangle objects: the instance's
      // triangle index plays the part of the object id.
      Answer a = closestHit(*accel, rays[i]);
      a.data.object = a.data.primitive;
      const bool same =
          compareAnswers(triangles, rays[i], expected[i], a, toleranceFor(config.kind)) != Agreement::Mismatch;
      wrong += !same;
    }
    CHECK(wrong == 0);
  }
}
