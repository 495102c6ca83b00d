// The double-buffered rebuild of a RenderSession (render_session.h; the
// paper's conclusion suggests it): a copy of the live geometry is built into
// a second structure on a thread of its own while the worker goes on
// rendering and editing the first. The worker appends each geometry change
// it makes meanwhile to log(); finish() replays the log on the copy and its
// structure, after which both equal the live ones and can be swapped in.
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

  // Copies the geometry (on the caller's thread) and builds the structure of
  // `settings` over the copy on a new thread. On that thread, when the build
  // is done: `built` (the session's test hook), then ready() turns true, then
  // `wake` (the worker's wake-up).
  void start(const SceneGeometry& geometry, const SceneSettings& settings, std::function<void()> built,
             std::function<void()> wake);

  bool running() const { return m_thread.joinable(); }
  bool ready() const { return m_ready.load(std::memory_order_acquire); }
  std::vector<GeometryChange>& log() { return m_log; }

  struct Result {
    std::unique_ptr<SceneGeometryView> view;  // geometry only; the caller moves objectIndex in
    std::unique_ptr<Accelerator> accel;
  };
  // Waits for the build, replays the log, commits; the rebuild is over.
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
};

}  // namespace hgrid
