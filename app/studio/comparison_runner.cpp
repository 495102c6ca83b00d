#include "comparison_runner.h"

#include <QMetaObject>

#include <exception>

#include "base/float_environment.h"

namespace hgrid::studio {

ComparisonRunner::ComparisonRunner(QObject* parent) : QObject(parent) {}

ComparisonRunner::~ComparisonRunner() {
  // Queued calls still on their way to this object are dropped with it.
  m_waiting.reset();
  if (m_cancel) m_cancel->store(true);
  if (m_thread.joinable()) m_thread.join();
}

void ComparisonRunner::start(ComparisonRequest request) {
  if (!busy()) {
    launch(std::move(request));
    return;
  }
  m_cancel->store(true);
  m_waiting = std::move(request);
}

void ComparisonRunner::cancel() {
  m_waiting.reset();
  if (m_cancel) m_cancel->store(true);
}

void ComparisonRunner::launch(ComparisonRequest request) {
  m_cancel = std::make_shared<std::atomic<bool>>(false);
  Q_EMIT runStarted();
  m_thread = std::thread([this, cancel = m_cancel, request = std::move(request)] {
    const IeeeFloatScope ieee;  // base/float_environment.h
    // Everything the run reports goes to the GUI thread; a cancelled run's
    // progress is not shown, only its end.
    const auto toGui = [this, cancel](auto call) {
      if (!cancel->load()) QMetaObject::invokeMethod(this, std::move(call), Qt::QueuedConnection);
    };
    ComparisonCallbacks callbacks;
    callbacks.onSetup = [&](const ComparisonSetup& setup) { toGui([this, setup] { Q_EMIT setupReady(setup); }); };
    callbacks.onProgress = [&](const ComparisonProgress& p) { toGui([this, p] { Q_EMIT progressed(p); }); };
    callbacks.cancelled = [cancel] { return cancel->load(); };
    std::optional<ComparisonResult> result;
    QString failure;
    try {
      result = compareStructures(request, callbacks);
    } catch (const std::exception& e) {
      failure = QString::fromUtf8(e.what());
    } catch (...) {
      failure = tr("unknown error");
    }
    QMetaObject::invokeMethod(
        this,
        [this, result = std::move(result), failure] {
          m_thread.join();  // it has returned, or is about to
          if (result)
            Q_EMIT runFinished(*result);
          else
            Q_EMIT runFailed(failure);
          if (m_waiting && !busy()) {
            ComparisonRequest next = std::move(*m_waiting);
            m_waiting.reset();
            launch(std::move(next));
          }
        },
        Qt::QueuedConnection);
  });
}

}  // namespace hgrid::studio
