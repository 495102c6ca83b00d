#include "background_job.h"

#include <QEventLoop>
#include <QProgressDialog>
#include <QTimer>

#include <atomic>
#include <thread>

#include "base/float_environment.h"
#include "io/scene_import.h"

namespace hgrid::studio {

namespace {

constexpr int kShowAfterMs = 300;
constexpr int kPollMs = 15;  // how often the dialog follows the job
constexpr int kSteps = 1000;

}  // namespace

JobOutcome runInBackground(QWidget* parent, const QString& label, const Job& job) {
  std::atomic<bool> cancel{false}, done{false}, reported{false};
  std::atomic<float> fraction{0.0f};
  JobOutcome outcome;

  QProgressDialog dialog(label, QObject::tr("Cancel"), 0, 0, parent);  // busy until the job reports
  dialog.setObjectName("backgroundJobDialog");
  dialog.setWindowModality(Qt::WindowModal);
  dialog.setMinimumDuration(kShowAfterMs);
  dialog.setAutoReset(false);
  dialog.setAutoClose(false);
  dialog.setValue(0);  // starts the minimum-duration clock

  std::thread worker([&] {
    const IeeeFloatScope ieee;  // base/float_environment.h
    const JobProgress progress = [&](float f) {
      fraction.store(f, std::memory_order_relaxed);
      reported.store(true, std::memory_order_relaxed);
      return !cancel.load(std::memory_order_relaxed);
    };
    try {
      job(progress);
    } catch (const ImportCancelled&) {
      outcome.cancelled = true;
    } catch (...) {
      outcome.error = std::current_exception();
    }
    done.store(true, std::memory_order_release);
  });

  QEventLoop loop;
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
    if (dialog.wasCanceled()) cancel.store(true, std::memory_order_relaxed);  // the button, Esc or cancel()
    if (done.load(std::memory_order_acquire)) {
      loop.quit();
      return;
    }
    if (reported.load(std::memory_order_relaxed)) {
      if (dialog.maximum() == 0) dialog.setMaximum(kSteps);
      dialog.setValue(int(fraction.load(std::memory_order_relaxed) * (kSteps - 1)));
    }
  });
  QObject::connect(&dialog, &QProgressDialog::canceled, &loop, [&] {
    cancel.store(true, std::memory_order_relaxed);
    dialog.setLabelText(QObject::tr("Cancelling…"));
  });
  poll.start(kPollMs);
  loop.exec();
  worker.join();
  if (cancel.load()) outcome = {true, nullptr};  // cancelled: whatever it made is dropped
  dialog.disconnect(&loop);  // closing a progress dialog says "canceled"
  dialog.close();
  return outcome;
}

QString errorMessage(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return QString::fromUtf8(e.what());
  } catch (...) {
    return QObject::tr("an unknown error");
  }
}

}  // namespace hgrid::studio
