#include "render/session_edit.h"

#include <algorithm>
#include <type_traits>

namespace hgrid {

namespace {

SceneObject* findObject(Scene& scene, SceneObjectId id) {
  const auto it = std::find_if(scene.objects.begin(), scene.objects.end(),
                               [&](const SceneObject& o) { return o.id == id; });
  return it == scene.objects.end() ? nullptr : &*it;
}

}  // namespace

std::string_view editName(const Edit& edit) {
  return std::visit(Overloaded{
                        [](const edit::Add&) { return "add"; },
                        [](const edit::Move&) { return "move"; },
                        [](const edit::Scale&) { return "scale"; },
                        [](const edit::Rotate&) { return "rotate"; },
                        [](const edit::Delete&) { return "delete"; },
                        [](const edit::AssignMaterial&) { return "assign material"; },
                        [](const edit::SetMaterial&) { return "set material"; },
                        [](const edit::SetCamera&) { return "set camera"; },
                        [](const edit::SetRenderOptions&) { return "set render options"; },
                        [](const edit::SwitchAccel&) { return "switch accel"; },
                        [](const edit::LoadScene&) { return "load scene"; },
                        [](const edit::SetPlaying&) { return "set playing"; },
                        [](const edit::Select&) { return "select"; },
                        [](const edit::SetOverlay&) { return "set overlay"; },
                        [](const edit::Pick&) { return "pick"; },
                        [](const edit::Snapshot&) { return "snapshot"; },
                    },
                    edit);
}

std::optional<SceneObjectId> editTarget(const Edit& edit) {
  return std::visit(Overloaded{
                        [](const edit::Add& e) -> std::optional<SceneObjectId> { return e.object.id; },
                        [](const edit::Move& e) -> std::optional<SceneObjectId> { return e.id; },
                        [](const edit::Scale& e) -> std::optional<SceneObjectId> { return e.id; },
                        [](const edit::Rotate& e) -> std::optional<SceneObjectId> { return e.id; },
                        [](const edit::Delete& e) -> std::optional<SceneObjectId> { return e.id; },
                        [](const edit::AssignMaterial& e) -> std::optional<SceneObjectId> { return e.id; },
                        [](const auto&) -> std::optional<SceneObjectId> { return std::nullopt; },
                    },
                    edit);
}

bool applyToScene(Scene& scene, const Edit& edit) {
  return std::visit(
      Overloaded{
          [&](const edit::Add& e) {
            if (findObject(scene, e.object.id)) return false;
            scene.objects.push_back(e.object);
            scene.nextId = std::max(scene.nextId, e.object.id + 1);
            return true;
          },
          [&](const edit::Move& e) {
            SceneObject* o = findObject(scene, e.id);
            if (o) o->transform.translation = e.translation;
            return o != nullptr;
          },
          [&](const edit::Scale& e) {
            SceneObject* o = findObject(scene, e.id);
            if (o) o->transform.scale = e.scale;
            return o != nullptr;
          },
          [&](const edit::Rotate& e) {
            SceneObject* o = findObject(scene, e.id);
            if (o) o->transform.rotation = e.rotation;
            return o != nullptr;
          },
          [&](const edit::Delete& e) {
            const auto removed = std::erase_if(scene.objects, [&](const SceneObject& o) { return o.id == e.id; });
            return removed > 0;
          },
          [&](const edit::AssignMaterial& e) {
            SceneObject* o = findObject(scene, e.id);
            if (!o || e.material >= scene.materials.size()) return false;
            o->material = e.material;
            return true;
          },
          [&](const edit::SetMaterial& e) {
            if (e.index > scene.materials.size()) return false;
            if (e.index == scene.materials.size())
              scene.materials.push_back(e.material);
            else
              scene.materials[e.index] = e.material;
            return true;
          },
          [&](const edit::SetCamera& e) {
            scene.camera = e.camera;
            return true;
          },
          [&](const edit::SwitchAccel& e) {
            scene.settings.accel = e.kind;
            scene.settings.accelSettings = e.settings;
            return true;
          },
          [&](const edit::LoadScene& e) {
            if (!e.scene) return false;
            scene = *e.scene;
            return true;
          },
          [](const auto&) { return true; },  // render-side edits and requests
      },
      edit);
}

}  // namespace hgrid
