// The scene edits and their one meaning (design.md, "Data flow"): add,
// delete, move, scale, rotate, rename, material, camera and the structure's
// settings. The studio's document and the render session's world both call
// applyEdit, so they agree on every edit, the refused ones included: an edit
// that is refused changes nothing, and says why.
//
// Object order is the document's: ids are stable, a delete keeps the order
// of the others and an add may name the position it goes to (the undo of a
// delete puts the object back where it was). With ObjectPositions an edit of
// one object finds it in constant time; an add before the end or a delete
// moves the objects after it, which the caller learns from firstMoved.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace hgrid::edit {

struct Add {
  SceneObject object;                   // object.id: the id it gets, unused in the scene
  std::optional<std::size_t> position;  // where in scene.objects; none: at the end
};
struct Delete {
  SceneObjectId id = 0;
  // The scene's nextId afterwards, if given (the undo of an add gives the id
  // counter back); refused unless it is above every id left in the scene.
  std::optional<SceneObjectId> nextId;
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
struct Rename {  // any name: names need not be unique
  SceneObjectId id = 0;
  std::string name;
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
struct AddMesh {  // a mesh asset appended to scene.meshes, for instances to use
  MeshResource mesh;
};
struct RemoveLastMesh {  // the undo of AddMesh; refused while an object uses it
};
struct SwitchAccel {  // another structure or other settings: the worker rebuilds
  AccelKind kind = AccelKind::HierarchicalGrid;
  AccelSettings settings;
};

}  // namespace hgrid::edit

namespace hgrid {

using SceneEdit = std::variant<edit::Add, edit::Delete, edit::Move, edit::Scale, edit::Rotate, edit::Rename,
                               edit::AssignMaterial, edit::SetMaterial, edit::AddMesh, edit::RemoveLastMesh,
                               edit::SetCamera, edit::SwitchAccel>;

// A visitor made of lambdas, for std::visit over an edit.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
// Spelled out for clang 15 (the libFuzzer build), which does not deduce an
// aggregate's template arguments by itself (C++20's P1816).
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

struct EditResult {
  enum class Status {
    Applied,
    Missing,  // aimed at an object that is not there (deleted earlier)
    Refused,  // a bad value: non-finite, an absurd size, an id in use, an index past the end
  };
  Status status = Status::Applied;
  std::string reason;  // Missing, Refused: what is wrong, naming the object and the field
  // Applied: from this index of scene.objects on, each index holds another
  // object than before (an add before the end: its position; a delete: the
  // position it had, even the last); none for every other edit.
  std::optional<std::size_t> firstMoved;

  bool applied() const { return status == Status::Applied; }
};

// Where each object sits in scene.objects, by id; applyEdit keeps it in step.
class ObjectPositions {
 public:
  ObjectPositions() = default;
  // Throws std::invalid_argument for an id that appears twice.
  explicit ObjectPositions(const Scene& scene);

  std::optional<std::size_t> find(SceneObjectId id) const;
  // The objects from `first` on have moved; `removed` (if any) is gone.
  void reindexFrom(const Scene& scene, std::size_t first, std::optional<SceneObjectId> removed = std::nullopt);

 private:
  std::unordered_map<SceneObjectId, std::size_t> m_at;
};

// Applies `edit` to `scene`, or changes nothing and says why. Every value is
// checked as a project file's is (scene_checks.h): finite transforms whose
// shape the engine can hold (shapeOf), unit rotations, material indices in
// range, materials, the camera, the structure's settings; an added object's
// id is unused and below the largest id. Values are checked before the
// object is looked for, so a bad value aimed at a deleted object is still
// Refused. A delete keeps the object's motion path, so an undone delete
// plays again.
EditResult applyEdit(Scene& scene, const SceneEdit& edit);                              // by linear search
EditResult applyEdit(Scene& scene, ObjectPositions& positions, const SceneEdit& edit);  // constant time per object

std::string_view editName(const SceneEdit& edit);                 // "add", "move", ...
std::optional<SceneObjectId> editTarget(const SceneEdit& edit);   // the object an edit aims at, if one

}  // namespace hgrid
