// The status bar's text: the figures of the last frame (samples per pixel,
// a preview's block size, the last pass's Mrays/s, the last edit's latency,
// the structure, the object count, the rebuilds) on the left, and on the
// right, in red, the last refusal or error (an edit refused, a file that
// could not be read, a removed project), until the document changes.
#pragma once

#include <QObject>
#include <QString>

#include "accel/accel_settings.h"

class QLabel;
class QStatusBar;

namespace hgrid {
struct Frame;
}

namespace hgrid::studio {

class StatusLine : public QObject {
  Q_OBJECT

 public:
  // Adds its labels to `bar` ("statusText", stretched; "statusError", permanent).
  explicit StatusLine(QStatusBar* bar);

  // The frame's figures; a frame without a pass or without a new edit keeps
  // the last Mrays/s or latency. The frame's error, if any, is shown too.
  void showFrame(const Frame& frame, AccelKind structure);
  void showError(const QString& why);
  void clearError();

  QString text() const;
  QString error() const;

 private:
  QLabel* m_text = nullptr;
  QLabel* m_error = nullptr;
  double m_lastMrays = 0.0, m_lastLatencyMs = 0.0;
};

}  // namespace hgrid::studio
