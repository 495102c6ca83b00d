// Work that takes time off the GUI thread: a job runs on a thread of its own
// behind a window-modal
// QProgressDialog with Cancel, while the caller waits in a nested event
// loop, so the window keeps painting and frames keep coming, and the caller
// still reads as one synchronous step. The job reports a fraction in [0, 1]
// (or nothing: the bar is then a busy indicator) through a callback that
// returns false once Cancel was pressed, which is the shape of core's
// ImportProgress; a job that cannot stop early is simply let finish and its
// result thrown away. The dialog shows only when the job takes longer than
// a moment (300 ms).
#pragma once

#include <QString>

#include <exception>
#include <functional>

class QWidget;

namespace hgrid::studio {

using JobProgress = std::function<bool(float fraction)>;  // false: cancelled
using Job = std::function<void(const JobProgress& progress)>;

struct JobOutcome {
  bool cancelled = false;
  std::exception_ptr error;  // what the job threw (an ImportCancelled after a cancel counts as cancelled)
  bool succeeded() const { return !cancelled && !error; }
};

// Runs `job` on another thread and returns when it has ended. `label` is the
// dialog's text ("Importing bunny.obj…").
JobOutcome runInBackground(QWidget* parent, const QString& label, const Job& job);

// The message of what a job threw.
QString errorMessage(const std::exception_ptr& error);

}  // namespace hgrid::studio
