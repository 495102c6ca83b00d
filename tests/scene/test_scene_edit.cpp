// applyEdit, the one meaning of a scene edit that the studio's document and
// the render session's world share: each edit's fields checked by hand, the
// document's object order (positioned adds, deletes that keep the order),
// and refusals that leave the scene exactly as it was.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "accel/bvh/mesh_blas.h"
#include "geometry/mesh_asset.h"
#include "scene/scene_edit.h"

namespace hgrid {
namespace {

SceneObject sphereAt(SceneObjectId id, glm::vec3 at, float radius = 1.0f) {
  SceneObject o;
  o.id = id;
  o.name = "sphere " + std::to_string(id);
  o.kind = ShapeKind::Sphere;
  o.transform.translation = at;
  o.transform.scale = glm::vec3(radius);
  return o;
}

// Spheres 0..3 at x = 0, 2, 4, 6, a triangle (id 4) and a mesh instance
// (id 5); two materials; a motion path on sphere 1.
Scene smallScene() {
  Scene scene;
  scene.materials.push_back(Material{.name = "red", .baseColor = {1, 0, 0}});
  for (SceneObjectId id = 0; id < 4; ++id) scene.objects.push_back(sphereAt(id, {2.0f * float(id), 0, 0}, 0.5f));
  SceneObject triangle;
  triangle.id = 4;
  triangle.kind = ShapeKind::Triangle;
  triangle.vertices[0] = {0, 0, 0};
  triangle.vertices[1] = {1, 0, 0};
  triangle.vertices[2] = {0, 1, 0};
  scene.objects.push_back(triangle);
  scene.meshes.push_back({"ball", "", std::make_shared<const MeshBlas>(makeUvSphereMesh({0, 0, 0}, 1.0f, 6, 8))});
  SceneObject mesh;
  mesh.id = 5;
  mesh.kind = ShapeKind::Mesh;
  mesh.mesh = 0;
  mesh.transform.translation = {0, 4, 0};
  scene.objects.push_back(mesh);
  scene.nextId = 6;
  scene.motions.push_back(MotionPath{.object = 1, .amplitude = {0, 0, 1}, .frequency = 1.0f});
  return scene;
}

std::vector<SceneObjectId> idsOf(const Scene& scene) {
  std::vector<SceneObjectId> ids;
  for (const SceneObject& o : scene.objects) ids.push_back(o.id);
  return ids;
}

// The positions agree with the scene, object by object.
void requireInStep(const Scene& scene, const ObjectPositions& positions) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    REQUIRE(positions.find(scene.objects[i].id) == std::optional<std::size_t>(i));
}

// Both overloads refuse, say why, and change nothing.
void requireRefused(const Scene& start, const SceneEdit& edit, const std::string& hint) {
  INFO(editName(edit) << ", expecting '" << hint << "'");
  Scene scene = start;
  const EditResult linear = applyEdit(scene, edit);
  CHECK(linear.status == EditResult::Status::Refused);
  CHECK_THAT(linear.reason, Catch::Contains(hint));
  CHECK_FALSE(linear.firstMoved);
  CHECK(scene == start);
  ObjectPositions positions(scene);
  const EditResult fast = applyEdit(scene, positions, edit);
  CHECK(fast.status == EditResult::Status::Refused);
  CHECK(fast.reason == linear.reason);
  CHECK(scene == start);
  requireInStep(scene, positions);
}

}  // namespace

TEST_CASE("applyEdit adds with the given id, at the end or at a position", "[scene][edit]") {
  Scene scene = smallScene();
  ObjectPositions positions(scene);
  EditResult r = applyEdit(scene, positions, edit::Add{sphereAt(9, {1, 2, 3})});
  REQUIRE(r.applied());
  CHECK_FALSE(r.firstMoved);  // at the end: nothing moved
  CHECK(scene.objects.back() == sphereAt(9, {1, 2, 3}));
  CHECK(scene.nextId == 10);
  r = applyEdit(scene, positions, edit::Add{sphereAt(7, {0, 0, 5}), 2});
  REQUIRE(r.applied());
  CHECK(r.firstMoved == std::optional<std::size_t>(2));
  CHECK(idsOf(scene) == std::vector<SceneObjectId>{0, 1, 7, 2, 3, 4, 5, 9});
  CHECK(scene.nextId == 10);  // an id below nextId keeps it
  r = applyEdit(scene, positions, edit::Add{sphereAt(8, {0, 0, 6}), 0});
  CHECK(r.firstMoved == std::optional<std::size_t>(0));
  r = applyEdit(scene, positions, edit::Add{sphereAt(11, {0, 0, 7}), scene.objects.size()});  // at the end, named
  CHECK_FALSE(r.firstMoved);
  CHECK(idsOf(scene) == std::vector<SceneObjectId>{8, 0, 1, 7, 2, 3, 4, 5, 9, 11});
  CHECK(scene.nextId == 12);
  requireInStep(scene, positions);
}

TEST_CASE("applyEdit moves, scales, rotates, renames and assigns by id", "[scene][edit]") {
  Scene scene = smallScene();
  const Scene before = scene;
  ObjectPositions positions(scene);
  const glm::quat turn = glm::angleAxis(0.5f, glm::vec3(0, 0, 1));
  for (const SceneEdit& e : std::vector<SceneEdit>{
           edit::Move{2, {9, 8, 7}}, edit::Scale{1, glm::vec3(3)}, edit::Rotate{4, turn},
           edit::Rename{3, "renamed"}, edit::AssignMaterial{5, 1}}) {
    const EditResult r = applyEdit(scene, positions, e);
    INFO(editName(e));
    CHECK(r.applied());
    CHECK(r.reason.empty());
    CHECK_FALSE(r.firstMoved);
  }
  CHECK(scene.find(2)->transform.translation == glm::vec3(9, 8, 7));
  CHECK(scene.find(1)->transform.scale == glm::vec3(3));
  CHECK(scene.find(4)->transform.rotation == turn);
  CHECK(scene.find(3)->name == "renamed");
  CHECK(scene.find(5)->material == 1);
  // Everything else as it was.
  Scene undone = scene;
  for (const SceneEdit& e : std::vector<SceneEdit>{
           edit::Move{2, before.find(2)->transform.translation}, edit::Scale{1, before.find(1)->transform.scale},
           edit::Rotate{4, before.find(4)->transform.rotation}, edit::Rename{3, before.find(3)->name},
           edit::AssignMaterial{5, 0}})
    REQUIRE(applyEdit(undone, e).applied());
  CHECK(undone == before);
  CHECK(idsOf(scene) == idsOf(before));
}

TEST_CASE("applyEdit sets materials, the camera and the structure", "[scene][edit]") {
  Scene scene = smallScene();
  Material blue{.name = "blue", .baseColor = {0, 0, 1}, .phongExponent = 1e6f};
  REQUIRE(applyEdit(scene, edit::SetMaterial{2, blue}).applied());  // index == count appends
  CHECK(scene.materials.size() == 3);
  CHECK(scene.materials[2] == blue);
  blue.mirror = 0.5f;
  REQUIRE(applyEdit(scene, edit::SetMaterial{0, blue}).applied());
  CHECK(scene.materials[0] == blue);
  Camera camera;
  camera.from = {1, 2, 3};
  camera.fovDegrees = 179.5f;
  REQUIRE(applyEdit(scene, edit::SetCamera{camera}).applied());
  CHECK(scene.camera == camera);
  const AccelSettings settings{.resolution = 64, .levels = 3, .branching = 4, .rebuildThreshold = 1.0f};
  REQUIRE(applyEdit(scene, edit::SwitchAccel{AccelKind::Bvh, settings}).applied());
  CHECK(scene.settings.accel == AccelKind::Bvh);
  CHECK(scene.settings.accelSettings == settings);
}

TEST_CASE("applyEdit deletes keeping the order, and an undo puts the object back", "[scene][edit]") {
  const Scene start = smallScene();
  Scene scene = start;
  ObjectPositions positions(scene);
  EditResult r = applyEdit(scene, positions, edit::Delete{1});
  REQUIRE(r.applied());
  CHECK(r.firstMoved == std::optional<std::size_t>(1));
  CHECK(idsOf(scene) == std::vector<SceneObjectId>{0, 2, 3, 4, 5});
  CHECK(scene.motions == start.motions);  // kept for the undo
  r = applyEdit(scene, positions, edit::Delete{5});  // the last: nothing behind it
  CHECK(r.firstMoved == std::optional<std::size_t>(4));
  requireInStep(scene, positions);
  // The document deletes a selection from the last position down.
  Scene linear = start;
  for (SceneObjectId id : {4u, 2u, 0u}) REQUIRE(applyEdit(linear, edit::Delete{id}).applied());
  CHECK(idsOf(linear) == std::vector<SceneObjectId>{1, 3, 5});

  // What aims at a deleted object is Missing, and changes nothing.
  const Scene afterDeletes = scene;
  for (const SceneEdit& e : std::vector<SceneEdit>{edit::Move{1, {1, 1, 1}}, edit::Delete{1}, edit::Scale{1, glm::vec3(2)},
                                                   edit::Rotate{1, {1, 0, 0, 0}}, edit::Rename{1, "x"},
                                                   edit::AssignMaterial{1, 0}, edit::Move{77, {}}}) {
    INFO(editName(e));
    r = applyEdit(scene, positions, e);
    CHECK(r.status == EditResult::Status::Missing);
    CHECK_THAT(r.reason, Catch::Contains("no such object"));
    CHECK(scene == afterDeletes);
  }
  // Undo, newest first: the same ids back at their positions.
  REQUIRE(applyEdit(scene, positions, edit::Add{start.objects[5], 4}).applied());
  r = applyEdit(scene, positions, edit::Add{start.objects[1], 1});
  REQUIRE(r.applied());
  CHECK(r.firstMoved == std::optional<std::size_t>(1));
  CHECK(scene == start);
  requireInStep(scene, positions);
}

TEST_CASE("applyEdit refuses bad values and leaves the scene as it was", "[scene][edit][input]") {
  const Scene start = smallScene();
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  constexpr float inf = std::numeric_limits<float>::infinity();
  constexpr float huge = 3e38f;

  // Transforms: non-finite, a shape the engine cannot hold, bounds past the float range.
  requireRefused(start, edit::Move{2, {nan, 0, 0}}, "move of object 2");
  requireRefused(start, edit::Move{2, {inf, 0, 0}}, "finite");
  requireRefused(start, edit::Scale{2, glm::vec3(inf)}, "scale of object 2");
  requireRefused(start, edit::Scale{2, glm::vec3(0)}, "sphere radius");      // a sphere of radius 0
  requireRefused(start, edit::Scale{5, glm::vec3(0)}, "scale of object 5");  // a singular mesh transform
  // Singular in float: a determinant that is a denormal, an inverse past the
  // float range (fuzz_edits: Embree, inverting it itself, aborted).
  requireRefused(start, edit::Scale{5, {6.875f, 6.875f, 1.4e-45f}}, "inverse exceeds the float range");
  Scene flat = start;  // tiny, but invertible in float
  REQUIRE(applyEdit(flat, edit::Scale{5, {6.875f, 6.875f, 1e-30f}}).applied());
  Scene far = start;  // a sphere and a triangle at 3e38 are fine, their bounds are finite...
  REQUIRE(applyEdit(far, edit::Move{2, {huge, 0, 0}}).applied());
  REQUIRE(applyEdit(far, edit::Move{4, {huge, 0, 0}}).applied());
  requireRefused(far, edit::Scale{2, glm::vec3(1e38f)}, "float range");  // ...until they grow past the float range
  requireRefused(far, edit::Scale{4, glm::vec3(1e38f)}, "scale of object 4");  // a vertex at 4e38
  requireRefused(start, edit::Rotate{4, {nan, 0, 0, 0}}, "rotation of object 4");
  requireRefused(start, edit::Rotate{4, {0, 0, 0, 0}}, "unit quaternion");
  requireRefused(start, edit::Rotate{2, {2, 0, 0, 0}}, "unit quaternion");  // as a project file would refuse it
  requireRefused(start, edit::Move{1, {nan, 0, 0}}, "move of object 1");    // values before the lookup

  // Adds: an id in use, the reserved id, a position past the end, what the object refers to.
  requireRefused(start, edit::Add{sphereAt(3, {0, 0, 9})}, "in use");
  requireRefused(start, edit::Add{sphereAt(std::numeric_limits<SceneObjectId>::max(), {})}, "reserved");
  requireRefused(start, edit::Add{sphereAt(9, {}), start.objects.size() + 1}, "position 7");
  SceneObject bad = sphereAt(9, {});
  bad.material = 2;
  requireRefused(start, edit::Add{bad}, "material 2");
  bad = sphereAt(9, {nan, 0, 0});
  requireRefused(start, edit::Add{bad}, "add of object 9");
  bad = sphereAt(9, {});
  bad.transform.rotation = {0, 0, 0, 0};
  requireRefused(start, edit::Add{bad}, "unit quaternion");
  bad = sphereAt(9, {});
  bad.kind = ShapeKind::Mesh;
  bad.mesh = 4;
  requireRefused(start, edit::Add{bad}, "mesh 4");

  // Materials.
  requireRefused(start, edit::AssignMaterial{2, 2}, "material 2");
  requireRefused(start, edit::AssignMaterial{77, 9}, "material 9");  // a bad index of a missing object
  requireRefused(start, edit::SetMaterial{3, Material{}}, "set material 3");
  requireRefused(start, edit::SetMaterial{0, Material{.diffuse = nan}}, "diffuse");
  requireRefused(start, edit::SetMaterial{1, Material{.emission = glm::vec3(inf)}}, "emission");
  requireRefused(start, edit::SetMaterial{1, Material{.phongExponent = -1.0f}}, "phongExponent");
  requireRefused(start, edit::SetMaterial{1, Material{.phongExponent = 2e6f}}, "phongExponent");

  // Cameras.
  Camera camera = start.camera;
  camera.at = camera.from;
  requireRefused(start, edit::SetCamera{camera}, "same point");
  camera = start.camera;
  camera.up = glm::normalize(camera.at - camera.from);
  requireRefused(start, edit::SetCamera{camera}, "'up'");
  camera.up = glm::vec3(0);
  requireRefused(start, edit::SetCamera{camera}, "'up'");
  for (float fov : {0.0f, -5.0f, 180.0f, nan}) {
    camera = start.camera;
    camera.fovDegrees = fov;
    requireRefused(start, edit::SetCamera{camera}, "field of view");
  }
  camera = start.camera;
  camera.from.y = nan;
  requireRefused(start, edit::SetCamera{camera}, "camera 'from'");
  camera = start.camera;
  camera.from = {-huge, 0, 0};
  camera.at = {huge, 0, 0};
  requireRefused(start, edit::SetCamera{camera}, "far apart");

  // The structure's settings, at the project file's limits.
  const auto with = [](auto change) {
    AccelSettings s;
    change(s);
    return edit::SwitchAccel{AccelKind::HierarchicalGrid, s};
  };
  requireRefused(start, with([](AccelSettings& s) { s.branching = 3; }), "branching");
  requireRefused(start, with([](AccelSettings& s) { s.resolution = -1; }), "resolution");
  requireRefused(start, with([](AccelSettings& s) { s.resolution = 65537; }), "resolution");
  requireRefused(start, with([](AccelSettings& s) { s.levels = 33; }), "levels");
  requireRefused(start, with([](AccelSettings& s) { s.rebuildThreshold = 0.5f; }), "rebuildThreshold");
  requireRefused(start, with([](AccelSettings& s) { s.rebuildThreshold = nan; }), "rebuildThreshold");
  requireRefused(start, edit::SwitchAccel{AccelKind(42), {}}, "unknown structure");
}

TEST_CASE("applyEdit's two overloads agree edit by edit", "[scene][edit]") {
  Scene fast = smallScene(), linear = fast;
  ObjectPositions positions(fast);
  const std::vector<SceneEdit> edits{
      edit::Add{sphereAt(6, {0, 0, 3}), 0}, edit::Delete{3},          edit::Move{6, {1, 1, 1}},
      edit::Add{sphereAt(3, {0, 0, 4}), 2}, edit::Delete{0},          edit::Scale{3, glm::vec3(0)},
      edit::Move{0, {1, 2, 3}},             edit::Delete{5},          edit::Add{sphereAt(9, {}), 9},
      edit::Rename{4, "tri"},               edit::AssignMaterial{6, 1}, edit::Add{sphereAt(5, {}), 1}};
  for (const SceneEdit& e : edits) {
    INFO(editName(e));
    const EditResult a = applyEdit(fast, positions, e), b = applyEdit(linear, e);
    CHECK(a.status == b.status);
    CHECK(a.reason == b.reason);
    CHECK(a.firstMoved == b.firstMoved);
    REQUIRE(fast == linear);
    requireInStep(fast, positions);
  }
  CHECK(idsOf(fast) == std::vector<SceneObjectId>{6, 5, 3, 1, 2, 4});
}

TEST_CASE("ObjectPositions refuses a scene with an id twice", "[scene][edit][input]") {
  Scene scene = smallScene();
  scene.objects[3].id = 1;
  CHECK_THROWS_WITH(ObjectPositions(scene), Catch::Contains("object 1 appears twice"));
}

TEST_CASE("editName and editTarget of the scene edits", "[scene][edit]") {
  CHECK(editName(edit::SwitchAccel{}) == "switch accel");
  CHECK(editName(edit::Add{}) == "add");
  CHECK(editName(edit::Rename{}) == "rename");
  CHECK(editTarget(edit::Move{4, {}}) == std::optional<SceneObjectId>(4));
  CHECK(editTarget(edit::Add{sphereAt(8, {})}) == std::optional<SceneObjectId>(8));
  CHECK(editTarget(edit::Rename{3, "x"}) == std::optional<SceneObjectId>(3));
  CHECK_FALSE(editTarget(edit::SetCamera{}).has_value());
  CHECK_FALSE(editTarget(edit::SetMaterial{}).has_value());
}

}  // namespace hgrid

namespace hgrid {

TEST_CASE("applyEdit: the undo of an add gives the id counter back, never below an id in use", "[scene][edit]") {
  Scene scene;
  REQUIRE(applyEdit(scene, edit::Add{SceneObject{.id = 0, .name = "a"}, {}}).applied());
  const Scene before = scene;  // nextId 1
  REQUIRE(applyEdit(scene, edit::Add{SceneObject{.id = 1, .name = "b"}, {}}).applied());
  CHECK(scene.nextId == 2);
  REQUIRE(applyEdit(scene, edit::Delete{1, SceneObjectId(1)}).applied());
  CHECK(scene == before);
  // A counter at or below an id left in the scene is refused, changing nothing.
  REQUIRE(applyEdit(scene, edit::Add{SceneObject{.id = 5, .name = "c"}, {}}).applied());
  const Scene withFive = scene;
  const EditResult r = applyEdit(scene, edit::Delete{0, SceneObjectId(5)});
  CHECK(r.status == EditResult::Status::Refused);
  CHECK_THAT(r.reason, Catch::Contains("next id 5"));
  CHECK(scene == withFive);
}

}  // namespace hgrid

namespace hgrid {

TEST_CASE("applyEdit adds a mesh for instances and takes the last back while unused", "[scene][edit]") {
  Scene scene;
  const Scene empty = scene;
  CHECK(applyEdit(scene, edit::AddMesh{MeshResource{"none", "", nullptr}}).status == EditResult::Status::Refused);
  CHECK(applyEdit(scene, edit::RemoveLastMesh{}).status == EditResult::Status::Refused);
  CHECK(scene == empty);
  const MeshResource ball{"ball", "ball.obj", std::make_shared<const MeshBlas>(makeUvSphereMesh({0, 0, 0}, 1.0f, 6, 8))};
  REQUIRE(applyEdit(scene, edit::AddMesh{ball}).applied());
  REQUIRE(scene.meshes.size() == 1);
  CHECK(scene.meshes[0] == ball);
  SceneObject instance{.id = 0, .name = "ball", .kind = ShapeKind::Mesh};
  instance.mesh = 0;
  REQUIRE(applyEdit(scene, edit::Add{instance, {}}).applied());
  const Scene used = scene;
  const EditResult r = applyEdit(scene, edit::RemoveLastMesh{});
  CHECK(r.status == EditResult::Status::Refused);
  CHECK_THAT(r.reason, Catch::Contains("object 0 uses it"));
  CHECK(scene == used);
  REQUIRE(applyEdit(scene, edit::Delete{0, SceneObjectId(0)}).applied());
  REQUIRE(applyEdit(scene, edit::RemoveLastMesh{}).applied());
  CHECK(scene == empty);
}

}  // namespace hgrid
