#include "scene/scene_edit.h"

#include <algorithm>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "geometry/input_check.h"
#include "scene/scene_checks.h"
#include "scene/scene_shapes.h"

namespace hgrid {

ObjectPositions::ObjectPositions(const Scene& scene) {
  m_at.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (!m_at.emplace(scene.objects[i].id, i).second)
      throw std::invalid_argument("scene: object " + std::to_string(scene.objects[i].id) + " appears twice");
}

std::optional<std::size_t> ObjectPositions::find(SceneObjectId id) const {
  const auto it = m_at.find(id);
  return it == m_at.end() ? std::nullopt : std::optional<std::size_t>(it->second);
}

void ObjectPositions::reindexFrom(const Scene& scene, std::size_t first, std::optional<SceneObjectId> removed) {
  if (removed) m_at.erase(*removed);
  for (std::size_t i = first; i < scene.objects.size(); ++i) m_at.insert_or_assign(scene.objects[i].id, i);
}

namespace {

std::string objectLabel(SceneObjectId id) { return "object " + std::to_string(id); }

// How the one implementation finds objects: through the caller's positions
// (constant time), or by linear search when it keeps none.
class ObjectFinder {
 public:
  ObjectFinder(const Scene& scene, ObjectPositions* positions) : m_scene(scene), m_positions(positions) {}

  std::optional<std::size_t> find(SceneObjectId id) const {
    const auto& objects = m_scene.objects;
    if (!m_positions) {
      const auto it = std::find_if(objects.begin(), objects.end(), [&](const SceneObject& o) { return o.id == id; });
      return it == objects.end() ? std::nullopt : std::optional<std::size_t>(std::distance(objects.begin(), it));
    }
    const auto at = m_positions->find(id);
    if (at && (*at >= objects.size() || objects[*at].id != id))
      throw std::logic_error("ObjectPositions out of step with the scene at " + objectLabel(id));
    return at;
  }
  // The objects from `first` on have moved (and `removed` is gone).
  void moved(std::size_t first, std::optional<SceneObjectId> removed = std::nullopt) {
    if (m_positions) m_positions->reindexFrom(m_scene, first, removed);
  }

 private:
  const Scene& m_scene;
  ObjectPositions* m_positions;
};

EditResult missing(std::string_view what, SceneObjectId id) {
  return {EditResult::Status::Missing, std::string(what) + " of " + objectLabel(id) + ": no such object", {}};
}

// Throws std::invalid_argument, naming the edit and the object, for a shape
// the engine cannot hold.
void requireShape(const Scene& scene, const SceneObject& object, std::string_view what) {
  try {
    shapeOf(scene, object);
  } catch (const InvalidGeometry& e) {
    throw std::invalid_argument(std::string(what) + " of " + objectLabel(object.id) + ": " + e.what());
  }
}

// Checks throw std::invalid_argument before anything changes, or put back
// what they changed; applyEdit turns the throw into Refused.
class EditApplier {
 public:
  EditApplier(Scene& scene, ObjectPositions* positions) : m_scene(scene), m_objects(scene, positions) {}

  EditResult operator()(const edit::Add& e) {
    const SceneObject& object = e.object;
    const std::string what = "add of " + objectLabel(object.id);
    // nextId goes one past the largest id, so the largest itself is out.
    if (object.id == std::numeric_limits<SceneObjectId>::max()) throw std::invalid_argument(what + ": the id is reserved");
    const std::size_t count = m_scene.objects.size();
    const std::size_t position = e.position.value_or(count);
    if (position > count)
      throw std::invalid_argument(what + " at position " + std::to_string(position) + ": the scene has " +
                                  std::to_string(count) + " objects");
    requireMaterialIndex(object.material, what);
    checkRotation(object.transform.rotation, what + " rotation");
    if (m_objects.find(object.id)) throw std::invalid_argument(what + ": the id is in use");
    requireShape(m_scene, object, "add");

    m_scene.objects.insert(m_scene.objects.begin() + std::ptrdiff_t(position), object);
    m_scene.nextId = std::max(m_scene.nextId, object.id + 1);
    m_objects.moved(position);
    return applied(position < count ? std::optional<std::size_t>(position) : std::nullopt);
  }

  EditResult operator()(const edit::Delete& e) {
    const auto at = m_objects.find(e.id);
    if (!at) return missing("delete", e.id);
    if (e.nextId) {  // linear, but only for the undo of an add
      const bool above = std::all_of(m_scene.objects.begin(), m_scene.objects.end(), [&](const SceneObject& o) {
        return o.id == e.id || o.id < *e.nextId;
      });
      if (!above)
        throw std::invalid_argument("delete of " + objectLabel(e.id) + ": next id " + std::to_string(*e.nextId) +
                                    " is not above every id left");
      m_scene.nextId = *e.nextId;
    }
    m_scene.objects.erase(m_scene.objects.begin() + std::ptrdiff_t(*at));  // keeps the order; the motion path stays
    m_objects.moved(*at, e.id);
    return applied(*at);
  }

  EditResult operator()(const edit::Move& e) {
    requireFinite(e.translation, "move of " + objectLabel(e.id));
    return changeTransform(e.id, "move", [&](Transform& t) { t.translation = e.translation; });
  }
  EditResult operator()(const edit::Scale& e) {
    requireFinite(e.scale, "scale of " + objectLabel(e.id));
    return changeTransform(e.id, "scale", [&](Transform& t) { t.scale = e.scale; });
  }
  EditResult operator()(const edit::Rotate& e) {
    checkRotation(e.rotation, "rotation of " + objectLabel(e.id));
    return changeTransform(e.id, "rotation", [&](Transform& t) { t.rotation = e.rotation; });
  }

  EditResult operator()(const edit::Rename& e) {
    const auto at = m_objects.find(e.id);
    if (!at) return missing("rename", e.id);
    m_scene.objects[*at].name = e.name;
    return applied();
  }

  EditResult operator()(const edit::AssignMaterial& e) {
    requireMaterialIndex(e.material, "material of " + objectLabel(e.id));
    const auto at = m_objects.find(e.id);
    if (!at) return missing("material", e.id);
    m_scene.objects[*at].material = e.material;
    return applied();
  }

  EditResult operator()(const edit::SetMaterial& e) {
    const std::size_t count = m_scene.materials.size();
    if (e.index > count)
      throw std::invalid_argument("set material " + std::to_string(e.index) + ": the scene has " +
                                  std::to_string(count) + " materials");
    checkMaterial(e.material);
    if (e.index == count)
      m_scene.materials.push_back(e.material);
    else
      m_scene.materials[e.index] = e.material;
    return applied();
  }

  EditResult operator()(const edit::AddMesh& e) {
    if (!e.mesh.blas) throw std::invalid_argument("add mesh '" + e.mesh.name + "': it has no geometry");
    m_scene.meshes.push_back(e.mesh);
    return applied();
  }

  EditResult operator()(const edit::RemoveLastMesh&) {
    if (m_scene.meshes.empty()) throw std::invalid_argument("remove last mesh: the scene has none");
    const auto last = std::uint32_t(m_scene.meshes.size() - 1);
    const auto user = std::find_if(m_scene.objects.begin(), m_scene.objects.end(), [&](const SceneObject& o) {
      return o.kind == ShapeKind::Mesh && o.mesh == last;
    });
    if (user != m_scene.objects.end())
      throw std::invalid_argument("remove last mesh '" + m_scene.meshes.back().name + "': " + objectLabel(user->id) +
                                  " uses it");
    m_scene.meshes.pop_back();
    return applied();
  }

  EditResult operator()(const edit::SetCamera& e) {
    checkCamera(e.camera);
    m_scene.camera = e.camera;
    return applied();
  }

  EditResult operator()(const edit::SwitchAccel& e) {
    const SceneSettings settings{e.kind, e.settings};
    checkSceneSettings(settings);
    m_scene.settings = settings;
    return applied();
  }

 private:
  static EditResult applied(std::optional<std::size_t> firstMoved = std::nullopt) {
    return {EditResult::Status::Applied, {}, firstMoved};
  }

  void requireMaterialIndex(std::uint32_t material, const std::string& what) const {
    if (material >= m_scene.materials.size())
      throw std::invalid_argument(what + ": material " + std::to_string(material) + " is past the end (the scene has " +
                                  std::to_string(m_scene.materials.size()) + ")");
  }

  // Tries the change on the object's transform; puts it back if the engine
  // cannot hold the resulting shape.
  template <class Change>
  EditResult changeTransform(SceneObjectId id, std::string_view what, Change&& change) {
    const auto at = m_objects.find(id);
    if (!at) return missing(what, id);
    SceneObject& object = m_scene.objects[*at];
    const Transform before = object.transform;
    change(object.transform);
    try {
      requireShape(m_scene, object, what);
    } catch (...) {
      object.transform = before;
      throw;
    }
    return applied();
  }

  Scene& m_scene;
  ObjectFinder m_objects;
};

EditResult applyWith(Scene& scene, ObjectPositions* positions, const SceneEdit& edit) {
  try {
    return std::visit(EditApplier(scene, positions), edit);
  } catch (const std::invalid_argument& refused) {  // InvalidGeometry included; nothing has changed
    return {EditResult::Status::Refused, refused.what(), {}};
  }
}

}  // namespace

EditResult applyEdit(Scene& scene, const SceneEdit& edit) { return applyWith(scene, nullptr, edit); }

EditResult applyEdit(Scene& scene, ObjectPositions& positions, const SceneEdit& edit) {
  return applyWith(scene, &positions, edit);
}

std::string_view editName(const SceneEdit& edit) {
  return std::visit(Overloaded{
                        [](const edit::Add&) { return "add"; },
                        [](const edit::Delete&) { return "delete"; },
                        [](const edit::Move&) { return "move"; },
                        [](const edit::Scale&) { return "scale"; },
                        [](const edit::Rotate&) { return "rotate"; },
                        [](const edit::Rename&) { return "rename"; },
                        [](const edit::AssignMaterial&) { return "assign material"; },
                        [](const edit::SetMaterial&) { return "set material"; },
                        [](const edit::AddMesh&) { return "add mesh"; },
                        [](const edit::RemoveLastMesh&) { return "remove last mesh"; },
                        [](const edit::SetCamera&) { return "set camera"; },
                        [](const edit::SwitchAccel&) { return "switch accel"; },
                    },
                    edit);
}

std::optional<SceneObjectId> editTarget(const SceneEdit& edit) {
  return std::visit(Overloaded{
                        [](const edit::Add& e) -> std::optional<SceneObjectId> { return e.object.id; },
                        [](const edit::SetMaterial&) -> std::optional<SceneObjectId> { return std::nullopt; },
                        [](const edit::AddMesh&) -> std::optional<SceneObjectId> { return std::nullopt; },
                        [](const edit::RemoveLastMesh&) -> std::optional<SceneObjectId> { return std::nullopt; },
                        [](const edit::SetCamera&) -> std::optional<SceneObjectId> { return std::nullopt; },
                        [](const edit::SwitchAccel&) -> std::optional<SceneObjectId> { return std::nullopt; },
                        [](const auto& e) -> std::optional<SceneObjectId> { return e.id; },  // the rest aim at one
                    },
                    edit);
}

}  // namespace hgrid
