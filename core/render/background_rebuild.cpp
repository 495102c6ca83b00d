#include "render/background_rebuild.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace hgrid {

void BackgroundRebuild::start(const SceneGeometry& geometry, const SceneSettings& settings,
                              std::function<void()> built, std::function<void()> wake) {
  abandon();
  m_view = std::make_unique<SceneGeometryView>();
  m_view->geometry = geometry;
  m_accel = makeLiveAccelerator(settings);
  m_ready.store(false, std::memory_order_relaxed);
  m_error = nullptr;
  // The thread touches only the copy and the new structure until ready.
  m_thread = std::thread([this, built = std::move(built), wake = std::move(wake)] {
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
  for (GeometryChange& change : log) {
    switch (change.kind) {
      case GeometryChange::Kind::Add: {
        const ObjectId id = geometry.add(std::move(change.shape));
        if (id != change.id)
          throw std::logic_error("background rebuild: replayed add got id " + std::to_string(id) + ", not " +
                                 std::to_string(change.id));
        m_accel->insert(id);
        break;
      }
      case GeometryChange::Kind::Set:
        geometry.set(change.id, std::move(change.shape));
        m_accel->update(change.id);
        break;
      case GeometryChange::Kind::Remove:
        m_accel->remove(change.id);
        geometry.remove(change.id);
        break;
    }
  }
  m_accel->commit();
  return {std::move(m_view), std::move(m_accel)};
}

void BackgroundRebuild::abandon() {
  if (m_thread.joinable()) m_thread.join();
  m_ready.store(false, std::memory_order_relaxed);
  m_log.clear();
  m_accel.reset();
  m_view.reset();
  m_error = nullptr;
}

}  // namespace hgrid
