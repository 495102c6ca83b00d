#include "render/background_rebuild.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "base/float_environment.h"

namespace hgrid {

void BackgroundRebuild::start(const SceneGeometry& geometry, const SceneSettings& settings,
                              std::function<void()> built, std::function<void()> wake) {
  abandon();
  m_view = std::make_unique<SceneGeometryView>();
  m_newIds.assign(geometry.idCapacity(), kInvalidGeometry);
  for (GeometryId id = 0; id < GeometryId(geometry.idCapacity()); ++id)
    if (geometry.alive(id)) m_newIds[id] = m_view->geometry.add(geometry.shape(id));
  m_accel = makeLiveAccelerator(settings);
  m_ready.store(false, std::memory_order_relaxed);
  m_error = nullptr;
  // The thread touches only the copy and the new structure until ready.
  m_thread = std::thread([this, built = std::move(built), wake = std::move(wake)] {
    const IeeeFloatScope ieee;  // base/float_environment.h
    try {
      m_accel->build(m_view->geometry);
      m_accel->commit();
    } catch (...) {
      m_error = std::current_exception();
    }
    if (built) built();
    m_ready.store(true, std::memory_order_release);
    if (wake) wake();
  });
}

BackgroundRebuild::Result BackgroundRebuild::finish() {
  m_thread.join();
  m_ready.store(false, std::memory_order_relaxed);
  std::vector<GeometryChange> log = std::move(m_log);
  m_log.clear();
  if (m_error) std::rethrow_exception(std::exchange(m_error, nullptr));
  SceneGeometry& geometry = m_view->geometry;
  // The id in the copy of a live object's id.
  const auto copied = [&](GeometryId id) {
    if (id >= m_newIds.size() || m_newIds[id] == kInvalidGeometry)
      throw std::logic_error("background rebuild: the log names object " + std::to_string(id) +
                             ", which the copy does not hold");
    return m_newIds[id];
  };
  for (GeometryChange& change : log) {
    switch (change.kind) {
      case GeometryChange::Kind::Add: {
        // The live geometry hands out its ids in order, one past the last.
        if (change.id != m_newIds.size())
          throw std::logic_error("background rebuild: a replayed add of id " + std::to_string(change.id) +
                                 " where the next id is " + std::to_string(m_newIds.size()));
        const GeometryId id = geometry.add(std::move(change.shape));
        m_newIds.push_back(id);
        m_accel->insert(id);
        break;
      }
      case GeometryChange::Kind::Set: {
        const GeometryId id = copied(change.id);
        geometry.set(id, std::move(change.shape));
        m_accel->update(id);
        break;
      }
      case GeometryChange::Kind::Remove: {
        const GeometryId id = copied(change.id);
        m_accel->remove(id);
        geometry.remove(id);
        m_newIds[change.id] = kInvalidGeometry;
        break;
      }
    }
  }
  m_accel->commit();
  return {std::move(m_view), std::move(m_accel), std::exchange(m_newIds, {})};
}

void BackgroundRebuild::abandon() {
  if (m_thread.joinable()) m_thread.join();
  m_ready.store(false, std::memory_order_relaxed);
  m_log.clear();
  m_newIds.clear();
  m_accel.reset();
  m_view.reset();
  m_error = nullptr;
}

}  // namespace hgrid
