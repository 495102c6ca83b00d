// Runs the structure comparison (check/structure_comparison.h) off the GUI
// thread for the studio's comparison dock. One run at a time on a thread of
// its own, with its own copy of the request (the scene's meshes are shared,
// immutable assets); its progress comes back to the GUI thread as queued
// calls, re-emitted as signals. A run started while one is going cancels it
// and starts once it has stopped (the latest request wins; the cancelled
// run's late progress is dropped). The destructor cancels and joins, so
// closing the window during a run waits at most for the step in progress.
#pragma once

#include <QObject>
#include <QString>

#include <atomic>
#include <memory>
#include <optional>
#include <thread>

#include "check/structure_comparison.h"

namespace hgrid::studio {

class ComparisonRunner : public QObject {
  Q_OBJECT

 public:
  explicit ComparisonRunner(QObject* parent = nullptr);
  ~ComparisonRunner() override;

  void start(ComparisonRequest request);
  void cancel();  // the run going and the one waiting
  bool busy() const { return m_thread.joinable(); }

 Q_SIGNALS:
  void runStarted();
  void setupReady(const hgrid::ComparisonSetup& setup);
  void progressed(const hgrid::ComparisonProgress& progress);
  void runFinished(const hgrid::ComparisonResult& result);  // also when cancelled
  void runFailed(const QString& why);

 private:
  void launch(ComparisonRequest request);

  std::thread m_thread;
  std::shared_ptr<std::atomic<bool>> m_cancel;
  std::optional<ComparisonRequest> m_waiting;
};

}  // namespace hgrid::studio
