// The edits a RenderSession consumes (DESIGN.md, "Data flow"): what the
// studio's document posts when the user changes the scene, and the requests
// it answers in queue order (pick, snapshot). Every edit aimed at an object
// carries the object's stable id; the poster assigns the id of an added
// object (the document is the editor-side truth), and an id deleted and
// added again (undo) is the same object back.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <variant>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "render/progressive_renderer.h"
#include "scene/scene.h"

namespace hgrid::edit {

struct Add {
  SceneObject object;  // object.id: the id it gets, unused in the scene
};
struct Move {
  SceneObjectId id = 0;
  glm::vec3 translation{0.0f};
};
struct Scale {
  SceneObjectId id = 0;
  glm::vec3 scale{1.0f};
};
struct Rotate {
  SceneObjectId id = 0;
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
};
struct Delete {
  SceneObjectId id = 0;
};
struct AssignMaterial {  // the object's material index
  SceneObjectId id = 0;
  std::uint32_t material = 0;
};
struct SetMaterial {  // a material's parameters; index == count appends one
  std::uint32_t index = 0;
  Material material;
};
struct SetCamera {
  Camera camera;
};
struct SetRenderOptions {  // size, spp, mode, seed, trace depth, previews
  RenderOptions options;
};
struct SwitchAccel {  // another structure or other settings: a rebuild
  AccelKind kind = AccelKind::HierarchicalGrid;
  AccelSettings settings;
};
struct LoadScene {  // replaces everything but the render options
  std::shared_ptr<const Scene> scene;
};
struct SetPlaying {  // the motion paths play (moves through the queue) or pause
  bool playing = false;
};
struct Select {  // the object whose cells the grid overlay marks
  std::optional<SceneObjectId> id;
};
struct SetOverlay {  // publish a grid overlay with each changed structure
  bool enabled = false;
  std::size_t cellCapPerLevel = 4096;
};
// Requests, answered by the worker in queue order (a pick with nothing
// queued before it is answered between two tiles of a pass).
struct Pick {  // the object seen through pixel (x, y) of the render size
  int x = 0, y = 0;
  std::function<void(std::optional<SceneObjectId>)> done;
};
struct Snapshot {  // a copy of the worker's scene
  std::function<void(Scene)> done;
};

}  // namespace hgrid::edit

namespace hgrid {

using Edit = std::variant<edit::Add, edit::Move, edit::Scale, edit::Rotate, edit::Delete, edit::AssignMaterial,
                          edit::SetMaterial, edit::SetCamera, edit::SetRenderOptions, edit::SwitchAccel,
                          edit::LoadScene, edit::SetPlaying, edit::Select, edit::SetOverlay, edit::Pick,
                          edit::Snapshot>;

// A visitor made of lambdas, for std::visit over an Edit.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};

std::string_view editName(const Edit& edit);  // "add", "move", ...

// Whether an edit aims at one object, and which (add, move, scale, rotate,
// delete, assign material).
std::optional<SceneObjectId> editTarget(const Edit& edit);

// The reference semantics of the scene edits, by plain linear search: what
// the session must end up with (the tests' oracle, and the document's own
// model). Render-side edits and requests change nothing here. Returns false,
// changing nothing, for an edit aimed at an object that is not there (or an
// add of an id that is), or a material index past the end. A delete keeps
// the object's motion path, so an undone delete plays again.
bool applyToScene(Scene& scene, const Edit& edit);

}  // namespace hgrid
