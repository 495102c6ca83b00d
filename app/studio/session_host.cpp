#include "session_host.h"

#include <QMetaObject>

namespace hgrid::studio {

SessionHost::SessionHost(const Scene& scene, const RenderOptions& options, int threads, QObject* parent)
    : QObject(parent) {
  SessionOptions sessionOptions;
  sessionOptions.threads = threads;
  sessionOptions.onFrame = [this] {
    if (!m_frameQueued.exchange(true, std::memory_order_acq_rel))
      QMetaObject::invokeMethod(this, &SessionHost::deliver, Qt::QueuedConnection);
  };
  m_session = std::make_unique<RenderSession>(scene, options, std::move(sessionOptions));
}

SessionHost::~SessionHost() {
  m_session.reset();  // joins the worker before the members it calls back into go
}

void SessionHost::deliver() {
  m_frameQueued.store(false, std::memory_order_release);
  if (auto frame = m_session->latestFrame()) Q_EMIT frameReady(std::move(frame));
}

void SessionHost::post(Edit edit) { m_session->post(std::move(edit)); }

void SessionHost::pick(edit::Pick pick) {
  // Answered on the worker, which the destructor joins before this object
  // goes; the queued call is dropped if the host is deleted first.
  pick.done = [this, done = std::move(pick.done)](std::optional<SceneObjectId> id) {
    QMetaObject::invokeMethod(this, [done, id] { done(id); }, Qt::QueuedConnection);
  };
  m_session->post(std::move(pick));
}

std::shared_ptr<const Frame> SessionHost::latestFrame() const { return m_session->latestFrame(); }

}  // namespace hgrid::studio
