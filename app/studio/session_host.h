// The studio's side of the RenderSession: it owns the session, posts the
// document's edits to it, and brings frames and pick answers to the GUI
// thread. The worker's onFrame only flips an atomic flag and queues one call
// (Qt's Mandelbrot example, with std::atomic), so however fast frames come,
// the GUI takes the latest once per event-loop turn and never waits.
#pragma once

#include <QObject>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>

#include "render/render_session.h"

namespace hgrid::studio {

class SessionHost : public QObject {
  Q_OBJECT

 public:
  // Throws what RenderSession throws for a scene or options it cannot
  // render. `threads` traces (0: every core).
  SessionHost(const Scene& scene, const RenderOptions& options, int threads = 0, QObject* parent = nullptr);
  ~SessionHost() override;

  void post(Edit edit);
  // The pick's `done` runs on the GUI thread (not at all if the host is gone by then).
  void pick(edit::Pick pick);
  std::shared_ptr<const Frame> latestFrame() const;
  RenderSession& session() { return *m_session; }

 Q_SIGNALS:
  void frameReady(std::shared_ptr<const hgrid::Frame> frame);

 private:
  void deliver();

  std::atomic<bool> m_frameQueued{false};
  std::unique_ptr<RenderSession> m_session;  // last: its worker calls back into the above
};

}  // namespace hgrid::studio
