// The document and its undo commands: every command done and undone gives
// back the scene it started from (the whole scene compared), a drag is one
// step, a delete's undo restores the objects as they were, the modified flag
// follows the stack's clean state, and save -> load -> save is byte-identical.
#include <catch2/catch.hpp>

#include <QSignalSpy>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "document_commands.h"
#include "geometry/mesh_asset.h"
#include "io/project_file.h"
#include "scene/builtin_scenes.h"
#include "scene_document.h"
#include "temp_file.h"

namespace hgrid::studio {
namespace {

Scene smallScene() {
  Scene scene = makeBuiltinScene("sphereflake:1");
  scene.materials.push_back(Material{.name = "red", .baseColor = {1, 0, 0}});
  return scene;
}

std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `push` on a fresh document, then checks undo gives the scene before
// and redo the scene after, twice over.
void checkUndoRedo(const std::function<void(SceneDocument&)>& push) {
  SceneDocument doc(smallScene());
  std::vector<Edit> posted;
  doc.setPoster([&](Edit e) { posted.push_back(std::move(e)); });
  const Scene before = doc.scene();
  push(doc);
  REQUIRE(doc.undoStack()->count() == 1);
  const Scene after = doc.scene();
  CHECK_FALSE(after == before);
  CHECK_FALSE(posted.empty());  // the change reached the session
  for (int round = 0; round < 2; ++round) {
    doc.undoStack()->undo();
    CHECK(doc.scene() == before);
    doc.undoStack()->redo();
    CHECK(doc.scene() == after);
  }
}

}  // namespace

TEST_CASE("document: every undo command undone gives back the whole scene", "[studio][document]") {
  SECTION("transform of one object") {
    checkUndoRedo([](SceneDocument& doc) {
      Transform t = doc.scene().objects[1].transform;
      t.translation += glm::vec3(0.5f, -0.25f, 1.0f);
      t.scale *= 2.0f;
      pushTransforms(doc, {{doc.scene().objects[1].id, t}}, newInteraction());
    });
  }
  SECTION("transform of several objects") {
    checkUndoRedo([](SceneDocument& doc) {
      ObjectTransforms after;
      for (int i : {0, 2, 3}) {
        Transform t = doc.scene().objects[std::size_t(i)].transform;
        t.rotation = glm::angleAxis(0.3f * float(i + 1), glm::vec3(0, 0, 1));
        after.push_back({doc.scene().objects[std::size_t(i)].id, t});
      }
      pushTransforms(doc, after, newInteraction());
    });
  }
  SECTION("add") {
    checkUndoRedo([](SceneDocument& doc) {
      SceneObject o;
      o.name = "new";
      o.transform.translation = {3, 3, 3};
      o.transform.scale = glm::vec3(0.2f);
      pushAdd(doc, {o}, "Add");
    });
  }
  SECTION("delete several") {
    checkUndoRedo([](SceneDocument& doc) {
      pushDelete(doc, {doc.scene().objects[4].id, doc.scene().objects[0].id, doc.scene().objects[7].id});
    });
  }
  SECTION("duplicate") {
    checkUndoRedo([](SceneDocument& doc) { pushDuplicate(doc, {doc.scene().objects[2].id}); });
  }
  SECTION("a mesh and its instance") {
    checkUndoRedo([](SceneDocument& doc) {
      MeshResource ball{"ball", "", std::make_shared<const MeshBlas>(makeUvSphereMesh({0, 0, 0}, 1.0f, 6, 8))};
      Transform t;
      t.translation = {0.5f, 0.5f, 2.0f};
      pushMeshInstance(doc, ball, t);
    });
  }
  SECTION("rename") {
    checkUndoRedo([](SceneDocument& doc) { pushRename(doc, doc.scene().objects[3].id, "renamed"); });
  }
  SECTION("material") {
    checkUndoRedo([](SceneDocument& doc) {
      Material m = doc.scene().materials[0];
      m.mirror = 0.9f;
      m.baseColor = {0.1f, 0.2f, 0.3f};
      pushMaterial(doc, 0, m, newInteraction());
    });
  }
  SECTION("structure settings") {
    checkUndoRedo([](SceneDocument& doc) {
      SceneSettings s = doc.scene().settings;
      s.accel = AccelKind::Bvh;
      pushSettings(doc, s);
    });
    checkUndoRedo([](SceneDocument& doc) {
      SceneSettings s = doc.scene().settings;
      s.accelSettings.branching = 4;
      s.accelSettings.rebuildThreshold = 3.5f;
      pushSettings(doc, s);
    });
  }
  SECTION("field of view") {
    checkUndoRedo([](SceneDocument& doc) {
      pushFieldOfView(doc, 30.0f, newInteraction());
    });
  }
}

TEST_CASE("document: render settings are undone too", "[studio][document]") {
  SceneDocument doc(smallScene());
  const RenderOptions before = doc.renderOptions();
  RenderOptions after = before;
  after.spp = 64;
  after.trace.maxDepth = 2;
  after.mode = RenderMode::Normals;
  pushRenderOptions(doc, after, newInteraction());
  CHECK(doc.renderOptions() == after);
  doc.undoStack()->undo();
  CHECK(doc.renderOptions() == before);
}

TEST_CASE("document: undoing the field of view leaves the camera where it was moved", "[studio][document]") {
  SceneDocument doc(smallScene());
  const float before = doc.scene().camera.fovDegrees;
  pushFieldOfView(doc, 30.0f, newInteraction());
  Camera moved = doc.scene().camera;
  moved.from += glm::vec3(0.5f, -1.0f, 0.25f);  // the viewport's orbit: no undo step
  REQUIRE(doc.setCamera(moved));
  doc.undoStack()->undo();
  CHECK(doc.scene().camera.fovDegrees == before);
  CHECK(doc.scene().camera.from == moved.from);
}

TEST_CASE("document: a 100-move drag is one undo step, a drag back to the start none", "[studio][document]") {
  SceneDocument doc(smallScene());
  const SceneObjectId id = doc.scene().objects[1].id;
  const Scene before = doc.scene();
  const Transform start = doc.scene().objects[1].transform;
  const auto drag = newInteraction();
  for (int i = 1; i <= 100; ++i) {
    Transform t = start;
    t.translation.x += 0.01f * float(i);
    pushTransforms(doc, {{id, t}}, drag);
  }
  CHECK(doc.undoStack()->count() == 1);
  CHECK(doc.scene().find(id)->transform.translation.x == Approx(start.translation.x + 1.0f));
  doc.undoStack()->undo();
  CHECK(doc.scene() == before);
  doc.undoStack()->redo();

  // A second drag, another step; one that ends where it began leaves none.
  const auto second = newInteraction();
  Transform t = doc.scene().find(id)->transform;
  const Transform secondStart = t;
  t.translation.y += 1.0f;
  pushTransforms(doc, {{id, t}}, second);
  CHECK(doc.undoStack()->count() == 2);
  pushTransforms(doc, {{id, secondStart}}, second);
  CHECK(doc.undoStack()->count() == 1);
  CHECK(doc.scene().find(id)->transform == secondStart);
}

TEST_CASE("document: undoing a delete restores id, name, material, transform and place", "[studio][document]") {
  SceneDocument doc(smallScene());
  const Scene before = doc.scene();
  const SceneObjectId id = doc.scene().objects[5].id;
  pushRename(doc, id, "distinct");
  REQUIRE(doc.apply(edit::AssignMaterial{id, 1}).applied());
  const Scene edited = doc.scene();
  pushDelete(doc, {id});
  CHECK(doc.scene().find(id) == nullptr);
  CHECK(doc.scene().objects.size() == edited.objects.size() - 1);
  doc.undoStack()->undo();
  REQUIRE(doc.positionOf(id) == std::optional<std::size_t>(5));
  CHECK(doc.scene() == edited);
  CHECK(doc.selection() == ObjectIds{id});  // what comes back is selected
  const SceneObject& back = *doc.scene().find(id);
  CHECK(back.name == "distinct");
  CHECK(back.material == 1);
  CHECK(back.transform == before.objects[5].transform);
}

TEST_CASE("document: a refused edit leaves no undo step and posts nothing", "[studio][document]") {
  SceneDocument doc(smallScene());
  int posted = 0;
  doc.setPoster([&](Edit) { ++posted; });
  QSignalSpy refused(&doc, &SceneDocument::editRefused);
  const Scene before = doc.scene();
  Transform t = doc.scene().objects[0].transform;
  t.translation.x = std::numeric_limits<float>::quiet_NaN();
  pushTransforms(doc, {{doc.scene().objects[0].id, t}}, newInteraction());
  CHECK(doc.undoStack()->count() == 0);
  CHECK(posted == 0);
  CHECK(refused.count() == 1);
  CHECK(doc.scene() == before);
}

TEST_CASE("document: the modified flag follows the undo stack's clean state", "[studio][document]") {
  SceneDocument doc(smallScene());
  QSignalSpy modified(&doc, &SceneDocument::modifiedChanged);
  CHECK_FALSE(doc.isModified());
  pushRename(doc, doc.scene().objects[0].id, "a");
  CHECK(doc.isModified());
  doc.undoStack()->undo();
  CHECK_FALSE(doc.isModified());
  doc.undoStack()->redo();
  CHECK(doc.isModified());
  test::TempFile file("hgrid_studio_modified.hgrid");
  doc.saveAs(QString::fromStdString(file.path.string()));
  CHECK_FALSE(doc.isModified());
  doc.undoStack()->undo();
  CHECK(doc.isModified());  // the saved state is the one with the rename
  CHECK(modified.count() >= 4);
  // The camera moving (the viewport's orbit) is not an undo step.
  Camera c = doc.scene().camera;
  c.from += glm::vec3(1, 0, 0);
  doc.undoStack()->redo();
  const int steps = doc.undoStack()->count();
  REQUIRE(doc.setCamera(c));
  CHECK(doc.undoStack()->count() == steps);
  CHECK_FALSE(doc.isModified());
}

TEST_CASE("document: save, load, save gives the same bytes", "[studio][document]") {
  SceneDocument doc(smallScene());
  pushRename(doc, doc.scene().objects[2].id, "kept");
  pushDelete(doc, {doc.scene().objects[0].id});
  test::TempFile first("hgrid_studio_first.hgrid"), second("hgrid_studio_second.hgrid");
  doc.saveAs(QString::fromStdString(first.path.string()));
  SceneDocument loaded(loadProject(first.path));
  CHECK(loaded.scene() == doc.scene());
  loaded.saveAs(QString::fromStdString(second.path.string()));
  CHECK(readFile(first.path) == readFile(second.path));
}

}  // namespace hgrid::studio
