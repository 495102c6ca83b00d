// The reference semantics of the session's edits (applyToScene), which the
// session tests use as their oracle: checked here against the fields they
// must change, by hand.
#include <catch2/catch.hpp>

#include "render/session_edit.h"
#include "scene/builtin_scenes.h"

namespace hgrid {
namespace {

SceneObject sphereAt(SceneObjectId id, glm::vec3 at) {
  SceneObject o;
  o.id = id;
  o.name = "sphere";
  o.kind = ShapeKind::Sphere;
  o.transform.translation = at;
  return o;
}

}  // namespace

TEST_CASE("applyToScene adds with the given id and rejects a duplicate", "[session][edit]") {
  Scene scene;
  REQUIRE(applyToScene(scene, edit::Add{sphereAt(7, {1, 2, 3})}));
  CHECK(scene.objects.size() == 1);
  CHECK(scene.nextId == 8);
  CHECK_FALSE(applyToScene(scene, edit::Add{sphereAt(7, {0, 0, 0})}));
  CHECK(scene.objects.size() == 1);
  CHECK(scene.objects[0].transform.translation == glm::vec3(1, 2, 3));
}

TEST_CASE("applyToScene moves, scales, rotates and assigns by id", "[session][edit]") {
  Scene scene;
  applyToScene(scene, edit::Add{sphereAt(1, {0, 0, 0})});
  applyToScene(scene, edit::Add{sphereAt(2, {5, 0, 0})});
  REQUIRE(applyToScene(scene, edit::Move{2, {9, 8, 7}}));
  REQUIRE(applyToScene(scene, edit::Scale{1, {3, 3, 3}}));
  const glm::quat turn = glm::angleAxis(0.5f, glm::vec3(0, 0, 1));
  REQUIRE(applyToScene(scene, edit::Rotate{2, turn}));
  CHECK(scene.find(2)->transform.translation == glm::vec3(9, 8, 7));
  CHECK(scene.find(1)->transform.translation == glm::vec3(0, 0, 0));
  CHECK(scene.find(1)->transform.scale == glm::vec3(3, 3, 3));
  CHECK(scene.find(2)->transform.rotation == turn);
  CHECK_FALSE(applyToScene(scene, edit::AssignMaterial{1, 1}));  // one material only
  REQUIRE(applyToScene(scene, edit::SetMaterial{1, Material{.name = "red"}}));
  REQUIRE(applyToScene(scene, edit::AssignMaterial{1, 1}));
  CHECK(scene.find(1)->material == 1);
  CHECK_FALSE(applyToScene(scene, edit::SetMaterial{5, Material{}}));
}

TEST_CASE("applyToScene deletes by id and ignores edits of a missing object", "[session][edit]") {
  Scene scene;
  applyToScene(scene, edit::Add{sphereAt(1, {0, 0, 0})});
  applyToScene(scene, edit::Add{sphereAt(2, {5, 0, 0})});
  scene.motions.push_back(MotionPath{.object = 2});
  REQUIRE(applyToScene(scene, edit::Delete{2}));
  CHECK(scene.find(2) == nullptr);
  CHECK(scene.motions.size() == 1);  // kept for an undo
  CHECK_FALSE(applyToScene(scene, edit::Move{2, {1, 1, 1}}));
  CHECK_FALSE(applyToScene(scene, edit::Delete{2}));
  REQUIRE(applyToScene(scene, edit::Add{sphereAt(2, {4, 4, 4})}));  // undo: the same id back
  CHECK(scene.find(2)->transform.translation == glm::vec3(4, 4, 4));
}

TEST_CASE("applyToScene replaces the scene on load and sets camera and accel", "[session][edit]") {
  Scene scene;
  applyToScene(scene, edit::Add{sphereAt(1, {0, 0, 0})});
  auto loaded = std::make_shared<const Scene>(makeTrianglesScene());
  REQUIRE(applyToScene(scene, edit::LoadScene{loaded}));
  CHECK(scene.objects.size() == loaded->objects.size());
  Camera camera;
  camera.from = {1, 2, 3};
  REQUIRE(applyToScene(scene, edit::SetCamera{camera}));
  CHECK(scene.camera.from == glm::vec3(1, 2, 3));
  REQUIRE(applyToScene(scene, edit::SwitchAccel{AccelKind::Bvh, AccelSettings{}}));
  CHECK(scene.settings.accel == AccelKind::Bvh);
  CHECK(editName(edit::SwitchAccel{}) == "switch accel");
  CHECK(editTarget(edit::Move{4, {}}) == std::optional<SceneObjectId>(4));
  CHECK_FALSE(editTarget(edit::SetCamera{}).has_value());
}

}  // namespace hgrid
