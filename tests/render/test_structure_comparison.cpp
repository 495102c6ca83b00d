// The structure comparison (check/structure_comparison.h) against its
// oracle, brute force: every structure of the engine's list agrees with it
// on every primary and shadow ray of the sphereflake and of the Stanford
// bunny (as the studio opens a mesh file: one instance; and as the bench
// loads it: one object per triangle), with the figures that go with them
// present; the ray grid is capped, the sample past the oracle's budget is
// every k-th ray, progress counts its steps, a cancel stops the run, and a
// scene without point lights has no shadow figures.
#include <catch2/catch.hpp>

#include <cmath>

#include <glm/geometric.hpp>

#include "accel/accelerator.h"
#include "io/import_worker.h"
#include "io/mesh_import.h"
#include "io/scene_import.h"
#include "check/structure_comparison.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_shapes.h"
#include "test_data.h"

using namespace hgrid;

namespace {

ComparisonRequest requestFor(Scene scene, int width, int height) {
  ComparisonRequest request;
  request.camera = scene.camera;
  request.scene = std::move(scene);
  request.width = width;
  request.height = height;
  request.repeats = 1;
  return request;
}

// What every row of a finished comparison must show: the engine's
// structures in order, each built, timed and checked on every ray.
void requireAllAgree(const ComparisonResult& result) {
  REQUIRE_FALSE(result.cancelled);
  REQUIRE(result.rows.size() == comparedAccelKinds().size());
  for (std::size_t k = 0; k < result.rows.size(); ++k) {
    const StructureRow& row = result.rows[k];
    INFO(accelName(row.kind) << ": " << row.failure);
    CHECK(row.kind == comparedAccelKinds()[k]);
    CHECK(row.failure.empty());
    CHECK(row.checkedRays == result.setup.checkedRays);
    CHECK(row.mismatches == 0);
    CHECK(row.ties + row.ambiguous <= row.checkedRays / 100);  // rare, as `hgrid check` finds them
    CHECK(std::isfinite(row.primaryMrays));
    CHECK(row.primaryMrays > 0.0);
    CHECK(row.shadowMrays.has_value() == (result.setup.shadowRays > 0));
    CHECK(row.memoryBytes > 0);
  }
}

// The way `hgrid` frames a mesh file: from above and in front, with a light
// beside the camera.
void frame(Scene& scene, const Aabb& bounds) {
  const glm::vec3 toEye = glm::normalize(glm::vec3(0.45f, 0.35f, 1.0f));
  scene.camera = {bounds.center() + 1.4f * bounds.diagonal() * toEye, bounds.center(), {0.0f, 1.0f, 0.0f}, 45.0f};
  scene.pointLights.push_back({scene.camera.from + 0.5f * bounds.diagonal() * scene.camera.up, glm::vec3(1.0f), false});
}

}  // namespace

TEST_CASE("structure comparison: every structure agrees with brute force on the sphereflake", "[comparison]") {
  Scene scene = makeBuiltinScene("sphereflake");
  ComparisonRequest request = requestFor(scene, 80, 60);
  // Two spheres and an id that is not in the scene: the update moves the two.
  request.moved = {scene.objects[1].id, scene.objects[40].id, scene.nextId + 5};
  const ComparisonResult result = compareStructures(request);

  const ComparisonSetup& setup = result.setup;
  CHECK(setup.width == 80);
  CHECK(setup.height == 60);
  CHECK(setup.primaryRays == 80u * 60u);
  CHECK(setup.pointLights == scene.pointLights.size());
  REQUIRE(setup.shadowRays > 0);
  CHECK(setup.shadowRays <= setup.primaryRays * setup.pointLights);
  CHECK(setup.checkStride == 1);  // within the oracle's budget: every ray checked
  CHECK(setup.checkedRays == setup.primaryRays + setup.shadowRays);
  CHECK(setup.moved == 2);
  CHECK(setup.threads >= 1);
  CHECK(setup.repeats == 1);
  requireAllAgree(result);
  for (const StructureRow& row : result.rows) {
    INFO(accelName(row.kind));
    REQUIRE(row.updateMs.has_value());
    CHECK(*row.updateMs >= 0.0);
  }
}

TEST_CASE("structure comparison: every structure agrees with brute force on the bunny", "[comparison][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  const std::filesystem::path file = data / "stanford-bunny.obj";

  SECTION("as the studio opens it: one mesh instance") {
    Scene scene;
    const std::vector<SceneObjectId> ids = appendImport(scene, importScene(file));
    REQUIRE(!ids.empty());
    frame(scene, buildGeometry(scene).geometry.sceneBounds());
    ComparisonRequest request = requestFor(scene, 80, 60);
    request.moved = ids;
    const ComparisonResult result = compareStructures(request);
    CHECK(result.setup.checkStride == 1);
    CHECK(result.setup.shadowRays > 0);
    requireAllAgree(result);
    for (const StructureRow& row : result.rows) CHECK(row.updateMs.has_value());
  }
  SECTION("as the bench loads it: one object per triangle, brute force on a sample") {
    const MeshAsset mesh = importMesh(file);
    Scene scene;
    addTriangleObjects(scene, mesh);
    frame(scene, mesh.bounds());
    ComparisonRequest request = requestFor(scene, 64, 64);
    request.oracleBudget = 50'000'000;
    const ComparisonResult result = compareStructures(request);
    // 69,451 objects a ray: past the budget, every k-th ray of each kind.
    const ComparisonSetup& setup = result.setup;
    const auto sampled = [&](std::uint64_t n) { return (n + setup.checkStride - 1) / setup.checkStride; };
    CHECK(setup.checkStride > 1);
    CHECK(setup.checkedRays == sampled(setup.primaryRays) + sampled(setup.shadowRays));
    CHECK(double(setup.checkedRays) <= double(request.oracleBudget) / double(mesh.triangleCount()) + 2.0);
    requireAllAgree(result);
  }
}

TEST_CASE("structure comparison: the ray grid keeps the view's aspect within the cap", "[comparison]") {
  CHECK(fittedRaySize(1024, 768, 512).width == 512);
  CHECK(fittedRaySize(1024, 768, 512).height == 384);
  CHECK(fittedRaySize(300, 2000, 512).width == 77);
  CHECK(fittedRaySize(300, 2000, 512).height == 512);
  CHECK(fittedRaySize(200, 100, 512).width == 200);  // never scaled up
  CHECK(fittedRaySize(5000, 1, 512).height == 1);
  CHECK_THROWS_WITH(fittedRaySize(0, 10, 512), Catch::Contains("0x10"));

  ComparisonRequest request = requestFor(makeBuiltinScene("sphereflake:1"), 1600, 400);
  request.maxSide = 64;
  const ComparisonResult result = compareStructures(request);
  CHECK(result.setup.width == 64);
  CHECK(result.setup.height == 16);
  CHECK(result.setup.primaryRays == 64u * 16u);
}

TEST_CASE("structure comparison: without point lights there are no shadow rays, without a selection no update",
          "[comparison]") {
  Scene scene = makeBuiltinScene("sphereflake:2");
  scene.pointLights.clear();
  const ComparisonResult result = compareStructures(requestFor(scene, 40, 30));
  CHECK(result.setup.pointLights == 0);
  CHECK(result.setup.shadowRays == 0);
  CHECK(result.setup.moved == 0);
  requireAllAgree(result);
  for (const StructureRow& row : result.rows) {
    CHECK_FALSE(row.shadowMrays.has_value());
    CHECK_FALSE(row.updateMs.has_value());
  }
}

TEST_CASE("structure comparison: progress counts every step and a cancel stops the run", "[comparison]") {
  const ComparisonRequest request = requestFor(makeBuiltinScene("sphereflake:2"), 32, 32);
  std::vector<ComparisonProgress> steps;
  ComparisonCallbacks callbacks;
  callbacks.onProgress = [&](const ComparisonProgress& p) { steps.push_back(p); };
  SECTION("a whole run reports steps 0 .. total - 1, once each") {
    const ComparisonResult result = compareStructures(request, callbacks);
    requireAllAgree(result);
    REQUIRE(!steps.empty());
    for (std::size_t i = 0; i < steps.size(); ++i) {
      INFO(steps[i].step);
      CHECK(steps[i].done == int(i));
      CHECK(steps[i].total == steps.back().total);
      CHECK(!steps[i].step.empty());
    }
    CHECK(int(steps.size()) == steps.back().total);
  }
  SECTION("cancelled after three steps: no rows") {
    callbacks.cancelled = [&] { return steps.size() >= 3; };
    const ComparisonResult result = compareStructures(request, callbacks);
    CHECK(result.cancelled);
    CHECK(result.rows.empty());
    CHECK(steps.size() == 3);
  }
}

TEST_CASE("structure comparison: bad requests are refused with the reason", "[comparison]") {
  ComparisonRequest request = requestFor(makeBuiltinScene("sphereflake:1"), 16, 16);
  request.repeats = 0;
  CHECK_THROWS_WITH(compareStructures(request), Catch::Contains("repeats"));
  request.repeats = 1;
  request.height = -3;
  CHECK_THROWS_WITH(compareStructures(request), Catch::Contains("16x-3"));
}
