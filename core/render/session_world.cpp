#include "render/session_world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <glm/geometric.hpp>

#include "geometry/input_check.h"

namespace hgrid {

namespace {

std::string objectLabel(SceneObjectId id) { return "object " + std::to_string(id); }

}  // namespace

std::unique_ptr<Accelerator> makeLiveAccelerator(const SceneSettings& settings) {
  AccelSettings live = settings.accelSettings;
  if (isWrappedGrid(settings.accel)) live.rebuildThreshold = std::numeric_limits<float>::infinity();
  return makeAccelerator(settings.accel, live);
}

void checkCamera(const Camera& camera) {
  requireFinite(camera.from, "camera position");
  requireFinite(camera.at, "camera target");
  requireFinite(camera.up, "camera up vector");
  const glm::vec3 forward = camera.at - camera.from;
  if (!(glm::length(forward) > 0.0f)) throw std::invalid_argument("camera: the eye is at its target");
  if (!(glm::length(glm::cross(glm::normalize(forward), camera.up)) > 1e-6f))
    throw std::invalid_argument("camera: the up vector is zero or along the view direction");
  if (!(camera.fovDegrees > 0.0f && camera.fovDegrees < 180.0f))
    throw std::invalid_argument("camera: field of view " + std::to_string(camera.fovDegrees) +
                                " is outside (0, 180) degrees");
}

SessionWorld::SessionWorld(Scene scene) { rebuildAll(std::move(scene)); }

void SessionWorld::rebuildAll(Scene scene) {
  checkCamera(scene.camera);
  std::unordered_map<SceneObjectId, Slot> slots;
  slots.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (!slots.emplace(scene.objects[i].id, Slot{std::uint32_t(i), ObjectId(i)}).second)
      throw std::invalid_argument("scene: " + objectLabel(scene.objects[i].id) + " appears twice");
  auto view = std::make_unique<SceneGeometryView>(buildGeometry(scene));  // ids in object order
  auto accel = makeLiveAccelerator(scene.settings);
  accel->build(view->geometry);
  accel->commit();
  // Nothing below throws: the world changes all at once.
  m_accel.reset();
  m_view = std::move(view);
  m_accel = std::move(accel);
  m_scene = std::move(scene);
  m_slots = std::move(slots);
  m_marked.clear();
  m_markedAt.clear();
  m_uncommitted = false;
}

EditOutcome SessionWorld::apply(const Edit& edit) {
  return std::visit(
      Overloaded{
          [&](const edit::Add& e) { return add(e.object); },
          [&](const edit::Move& e) {
            requireFinite(e.translation, "move of " + objectLabel(e.id));
            return changeTransform(e.id, [&](Transform& t) { t.translation = e.translation; });
          },
          [&](const edit::Scale& e) {
            requireFinite(e.scale, "scale of " + objectLabel(e.id));
            return changeTransform(e.id, [&](Transform& t) { t.scale = e.scale; });
          },
          [&](const edit::Rotate& e) {
            requireFinite(glm::vec3(e.rotation.x, e.rotation.y, e.rotation.z), "rotation of " + objectLabel(e.id));
            requireFinite(e.rotation.w, "rotation of " + objectLabel(e.id));
            return changeTransform(e.id, [&](Transform& t) { t.rotation = e.rotation; });
          },
          [&](const edit::Delete& e) { return erase(e.id); },
          [&](const edit::AssignMaterial& e) {
            const auto slot = m_slots.find(e.id);
            if (slot == m_slots.end()) return EditOutcome::Dropped;
            if (e.material >= m_scene.materials.size())
              throw std::invalid_argument("material " + std::to_string(e.material) + " for " + objectLabel(e.id) +
                                          ": the scene has " + std::to_string(m_scene.materials.size()));
            m_scene.objects[slot->second.index].material = e.material;
            return EditOutcome::Applied;
          },
          [&](const edit::SetMaterial& e) {
            if (e.index > m_scene.materials.size())
              throw std::invalid_argument("set material " + std::to_string(e.index) + ": the scene has " +
                                          std::to_string(m_scene.materials.size()));
            if (e.index == m_scene.materials.size())
              m_scene.materials.push_back(e.material);
            else
              m_scene.materials[e.index] = e.material;
            return EditOutcome::Applied;
          },
          [&](const edit::SetCamera& e) {
            checkCamera(e.camera);
            m_scene.camera = e.camera;
            return EditOutcome::Applied;
          },
          [&](const edit::SwitchAccel& e) {
            switchAccel(SceneSettings{e.kind, e.settings});
            return EditOutcome::Applied;
          },
          [&](const edit::LoadScene& e) {
            if (!e.scene) throw std::invalid_argument("load scene: no scene");
            rebuildAll(*e.scene);
            return EditOutcome::Applied;
          },
          [](const auto&) { return EditOutcome::Ignored; },
      },
      edit);
}

template <class Change>
EditOutcome SessionWorld::changeTransform(SceneObjectId id, Change&& change) {
  const auto slot = m_slots.find(id);
  if (slot == m_slots.end()) return EditOutcome::Dropped;
  SceneObject& object = m_scene.objects[slot->second.index];
  const Transform before = object.transform;
  change(object.transform);
  try {
    return mark(id, shapeOf(m_scene, object));
  } catch (...) {
    object.transform = before;
    throw;
  }
}

EditOutcome SessionWorld::mark(SceneObjectId id, Shape shape) {
  const auto [at, first] = m_markedAt.try_emplace(id, m_marked.size());
  if (first) {
    m_marked.push_back(Marked{id, std::move(shape)});
    return EditOutcome::Applied;
  }
  m_marked[at->second].shape = std::move(shape);
  return EditOutcome::Coalesced;
}

EditOutcome SessionWorld::add(const SceneObject& object) {
  if (m_slots.contains(object.id)) throw std::invalid_argument("add: " + objectLabel(object.id) + " is already there");
  Shape shape = shapeOf(m_scene, object);  // throws, naming the object, before anything changes
  m_slots.emplace(object.id, Slot{std::uint32_t(m_scene.objects.size()), std::nullopt});
  m_scene.objects.push_back(object);
  m_scene.nextId = std::max(m_scene.nextId, object.id + 1);
  mark(object.id, std::move(shape));
  return EditOutcome::Applied;
}

EditOutcome SessionWorld::erase(SceneObjectId id) {
  const auto slot = m_slots.find(id);
  if (slot == m_slots.end()) return EditOutcome::Dropped;
  if (const auto geometryId = slot->second.geometry) {
    m_accel->remove(*geometryId);
    m_view->geometry.remove(*geometryId);
    record({GeometryChange::Kind::Remove, *geometryId, {}});
    m_uncommitted = true;
  }
  if (const auto marked = m_markedAt.find(id); marked != m_markedAt.end()) {
    m_marked[marked->second].live = false;
    m_markedAt.erase(marked);
  }
  // Swap-remove from the scene's objects; the last object takes the slot.
  const std::uint32_t index = slot->second.index;
  m_slots.erase(slot);
  if (index + 1 != m_scene.objects.size()) {
    m_scene.objects[index] = std::move(m_scene.objects.back());
    Slot& moved = m_slots.at(m_scene.objects[index].id);
    moved.index = index;
    if (moved.geometry) m_view->objectIndex[*moved.geometry] = index;
  }
  m_scene.objects.pop_back();
  return EditOutcome::Applied;
}

void SessionWorld::flush() {
  SceneGeometry& geometry = m_view->geometry;
  for (Marked& m : m_marked) {
    if (!m.live) continue;
    Slot& slot = m_slots.at(m.id);
    if (slot.geometry) {
      record({GeometryChange::Kind::Set, *slot.geometry, m.shape});
      geometry.set(*slot.geometry, std::move(m.shape));
      m_accel->update(*slot.geometry);
    } else {
      record({GeometryChange::Kind::Add, ObjectId(geometry.idCapacity()), m.shape});
      const ObjectId id = geometry.add(std::move(m.shape));
      m_view->objectIndex.resize(geometry.idCapacity());
      m_view->objectIndex[id] = slot.index;
      slot.geometry = id;
      m_accel->insert(id);
    }
  }
  if (!m_marked.empty() || m_uncommitted) m_accel->commit();
  m_marked.clear();
  m_markedAt.clear();
  m_uncommitted = false;
}

void SessionWorld::switchAccel(const SceneSettings& settings) {
  flush();
  auto accel = makeLiveAccelerator(settings);
  accel->build(m_view->geometry);
  accel->commit();
  m_accel = std::move(accel);
  m_scene.settings = settings;
}

std::optional<ObjectId> SessionWorld::geometryIdOf(SceneObjectId id) const {
  const auto slot = m_slots.find(id);
  return slot == m_slots.end() ? std::nullopt : slot->second.geometry;
}

std::optional<SceneObjectId> SessionWorld::objectIdOf(ObjectId geometryId) const {
  if (!m_view->geometry.alive(geometryId)) return std::nullopt;
  return m_scene.objects[m_view->objectIndex[geometryId]].id;
}

bool SessionWorld::rebuildDue() const {
  return isWrappedGrid(m_scene.settings.accel) &&
         m_accel->logicalOverPhysicalDiagonal() > m_scene.settings.accelSettings.rebuildThreshold;
}

void SessionWorld::swapIn(std::unique_ptr<SceneGeometryView> view, std::unique_ptr<Accelerator> accel) {
  view->objectIndex = std::move(m_view->objectIndex);
  m_accel.reset();  // before the geometry it holds
  m_accel = std::move(accel);
  m_view = std::move(view);
}

void SessionWorld::record(GeometryChange change) {
  if (m_log) m_log->push_back(std::move(change));
}

}  // namespace hgrid
