#include "render/session_world.h"

#include <stdexcept>
#include <utility>

#include "base/check.h"
#include "scene/scene_checks.h"

namespace hgrid {

std::unique_ptr<Accelerator> makeLiveAccelerator(const SceneSettings& settings) {
  AccelSettings live = settings.accelSettings;
  if (isWrappedGrid(settings.accel)) live.rebuildThreshold = kLiveStretchLimit;
  return makeAccelerator(settings.accel, live);
}

SessionWorld::SessionWorld(Scene scene) { rebuildAll(std::move(scene)); }

void SessionWorld::rebuildAll(Scene scene) {
  checkCamera(scene.camera);
  checkSceneSettings(scene.settings);
  ObjectPositions positions(scene);  // throws for an id twice
  auto view = std::make_unique<SceneGeometryView>(buildGeometry(scene));  // ids in object order
  auto accel = makeLiveAccelerator(scene.settings);
  accel->build(view->geometry);
  accel->commit();
  std::unordered_map<SceneObjectId, GeometryId> geometryIds;
  geometryIds.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) geometryIds.emplace(scene.objects[i].id, GeometryId(i));
  // Nothing below throws: the world changes all at once.
  m_accel.reset();
  m_view = std::move(view);
  m_accel = std::move(accel);
  m_scene = std::move(scene);
  m_positions = std::move(positions);
  m_geometryIds = std::move(geometryIds);
  m_marked.clear();
  m_markedAt.clear();
  m_uncommitted = false;
}

EditOutcome SessionWorld::apply(const Edit& edit) {
  if (const auto* load = std::get_if<edit::LoadScene>(&edit)) {
    if (!load->scene) throw std::invalid_argument("load scene: no scene");
    rebuildAll(*load->scene);
    return EditOutcome::Applied;
  }
  const auto scene = sceneEditOf(edit);
  return scene ? applyScene(*scene) : EditOutcome::Ignored;
}

EditOutcome SessionWorld::applyScene(const SceneEdit& edit) {
  const bool switches = std::holds_alternative<edit::SwitchAccel>(edit);
  if (switches) flush();  // the new structure is built over the flushed geometry
  const SceneSettings settingsBefore = m_scene.settings;
  const EditResult result = applyEdit(m_scene, m_positions, edit);
  switch (result.status) {
    case EditResult::Status::Applied: break;
    case EditResult::Status::Missing: return EditOutcome::Dropped;
    case EditResult::Status::Refused: throw std::invalid_argument(result.reason);
  }
  return std::visit(Overloaded{
                        [&](const edit::Add& e) {
                          if (result.firstMoved) reindexFrom(*result.firstMoved);
                          return mark(e.object.id);
                        },
                        [&](const edit::Delete& e) {
                          erase(e.id);
                          reindexFrom(*result.firstMoved);
                          return EditOutcome::Applied;
                        },
                        [&](const edit::Move& e) { return mark(e.id); },
                        [&](const edit::Scale& e) { return mark(e.id); },
                        [&](const edit::Rotate& e) { return mark(e.id); },
                        [&](const edit::SwitchAccel&) {
                          switchAccel(settingsBefore);
                          return EditOutcome::Applied;
                        },
                        [](const auto&) { return EditOutcome::Applied; },  // the scene alone: names, materials, camera
                    },
                    edit);
}

EditOutcome SessionWorld::mark(SceneObjectId id) {
  if (!m_markedAt.try_emplace(id, m_marked.size()).second) return EditOutcome::Coalesced;
  m_marked.push_back(Marked{id});
  return EditOutcome::Applied;
}

void SessionWorld::erase(SceneObjectId id) {
  if (const auto geometryId = m_geometryIds.find(id); geometryId != m_geometryIds.end()) {
    m_accel->remove(geometryId->second);
    m_view->geometry.remove(geometryId->second);
    record({GeometryChange::Kind::Remove, geometryId->second, {}});
    m_geometryIds.erase(geometryId);
    m_uncommitted = true;
  }
  if (const auto marked = m_markedAt.find(id); marked != m_markedAt.end()) {
    m_marked[marked->second].live = false;
    m_markedAt.erase(marked);
  }
}

void SessionWorld::reindexFrom(std::size_t first) {
  for (std::size_t i = first; i < m_scene.objects.size(); ++i)
    if (const auto geometryId = m_geometryIds.find(m_scene.objects[i].id); geometryId != m_geometryIds.end())
      m_view->objectIndex[geometryId->second] = std::uint32_t(i);
}

void SessionWorld::flush() {
  SceneGeometry& geometry = m_view->geometry;
  for (const Marked& m : m_marked) {
    if (!m.live) continue;
    const std::size_t index = *m_positions.find(m.id);
    Shape shape = shapeOf(m_scene, m_scene.objects[index]);
    if (const auto geometryId = m_geometryIds.find(m.id); geometryId != m_geometryIds.end()) {
      record({GeometryChange::Kind::Set, geometryId->second, shape});
      geometry.set(geometryId->second, std::move(shape));
      m_accel->update(geometryId->second);
    } else {
      record({GeometryChange::Kind::Add, GeometryId(geometry.idCapacity()), shape});
      const GeometryId id = geometry.add(std::move(shape));
      m_view->objectIndex.resize(geometry.idCapacity());
      m_view->objectIndex[id] = std::uint32_t(index);
      m_geometryIds.emplace(m.id, id);
      m_accel->insert(id);
    }
  }
  if (!m_marked.empty() || m_uncommitted) m_accel->commit();
  m_marked.clear();
  m_markedAt.clear();
  m_uncommitted = false;
}

void SessionWorld::switchAccel(const SceneSettings& before) {
  try {
    auto accel = makeLiveAccelerator(m_scene.settings);
    accel->build(m_view->geometry);
    accel->commit();
    m_accel = std::move(accel);
  } catch (...) {  // no structure for the new settings (out of memory): the old ones stay
    applyEdit(m_scene, m_positions, edit::SwitchAccel{before.accel, before.accelSettings});
    throw;
  }
}

std::optional<GeometryId> SessionWorld::geometryIdOf(SceneObjectId id) const {
  const auto geometryId = m_geometryIds.find(id);
  return geometryId == m_geometryIds.end() ? std::nullopt : std::optional<GeometryId>(geometryId->second);
}

std::optional<SceneObjectId> SessionWorld::sceneObjectOf(GeometryId geometryId) const {
  if (!m_view->geometry.alive(geometryId)) return std::nullopt;
  return m_scene.objects[m_view->objectIndex[geometryId]].id;
}

bool SessionWorld::rebuildDue() const {
  return isWrappedGrid(m_scene.settings.accel) &&
         m_accel->logicalOverPhysicalDiagonal() > m_scene.settings.accelSettings.rebuildThreshold;
}

bool SessionWorld::compactionDue() const {
  const SceneGeometry& geometry = m_view->geometry;
  return geometry.idCapacity() - geometry.liveCount() > geometry.liveCount() + kCompactionSlack;
}

void SessionWorld::swapIn(std::unique_ptr<SceneGeometryView> view, std::unique_ptr<Accelerator> accel,
                          const std::vector<GeometryId>& newIds) {
  // The scene index of each object under its new id; allocated before
  // anything changes, so the world stays as it was if it throws.
  std::vector<std::uint32_t> objectIndex(view->geometry.idCapacity());
  std::unordered_map<SceneObjectId, GeometryId> geometryIds;
  geometryIds.reserve(m_geometryIds.size());
  for (const auto& [object, old] : m_geometryIds) {
    HGRID_CHECK(old < newIds.size() && newIds[old] != kInvalidGeometry && view->geometry.alive(newIds[old]),
                "background rebuild: object " << object << " (geometry id " << old << ") is not in the rebuilt geometry");
    objectIndex[newIds[old]] = m_view->objectIndex[old];
    geometryIds.emplace(object, newIds[old]);
  }
  HGRID_CHECK(geometryIds.size() == view->geometry.liveCount(),
              "background rebuild: " << view->geometry.liveCount() << " objects rebuilt for " << geometryIds.size());
  view->objectIndex = std::move(objectIndex);
  m_geometryIds = std::move(geometryIds);
  m_accel.reset();  // before the geometry it holds
  m_accel = std::move(accel);
  m_view = std::move(view);
}

void SessionWorld::record(GeometryChange change) {
  if (m_log) m_log->push_back(std::move(change));
}

}  // namespace hgrid
