// The double-buffered rebuild of a RenderSession (render_session.h; the
// paper's conclusion suggests it): a copy of the live geometry is built into
// a second structure on a thread of its own while the worker goes on
// rendering and editing the first. The worker appends each geometry change
// it makes meanwhile to log(); finish() replays the log on the copy and its
// structure, after which both hold the live objects and can be swapped in.
//
// The copy is compacted: it holds the live objects only, under new ids
// 0..n-1 in id order, as geometry ids are never reused and every deleted
// object would otherwise keep its row in each per-id table for good (the
// soak's memory grew with every add). finish() returns the new id of each
// old one, so the replay and the caller translate.
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "accel/accelerator.h"
#include "render/session_world.h"

namespace hgrid {

class BackgroundRebuild {
 public:
  BackgroundRebuild() = default;
  ~BackgroundRebuild() { abandon(); }
  BackgroundRebuild(const BackgroundRebuild&) = delete;
  BackgroundRebuild& operator=(const BackgroundRebuild&) = delete;

  // Copies the live objects (on the caller's thread) and builds the structure of
  // `settings` over the copy on a new thread. On that thread, when the build
  // is done: `built` (the session's test hook), then ready() turns true, then
  // `wake` (the worker's wake-up).
  void start(const SceneGeometry& geometry, const SceneSettings& settings, std::function<void()> built,
             std::function<void()> wake);

  bool running() const { return m_thread.joinable(); }
  bool ready() const { return m_ready.load(std::memory_order_acquire); }
  std::vector<GeometryChange>& log() { return m_log; }

  struct Result {
    std::unique_ptr<SceneGeometryView> view;  // geometry only; the caller makes objectIndex
    std::unique_ptr<Accelerator> accel;
    // The id in `view` of each id of the live geometry (by index), after the
    // log; kInvalidGeometry for one not alive.
    std::vector<GeometryId> newIds;
  };
  // Waits for the build, replays the log (old ids translated), commits; the rebuild is over.
  // A failed build rethrows its exception.
  Result finish();
  // Waits for the build and drops it.
  void abandon();

 private:
  std::thread m_thread;
  std::atomic<bool> m_ready{false};
  std::exception_ptr m_error;
  std::unique_ptr<SceneGeometryView> m_view;
  std::unique_ptr<Accelerator> m_accel;
  std::vector<GeometryChange> m_log;
  std::vector<GeometryId> m_newIds;  // old id -> id in the copy
};

}  // namespace hgrid
