#include "status_line.h"

#include <QLabel>
#include <QStatusBar>

#include "render/frame.h"

namespace hgrid::studio {

StatusLine::StatusLine(QStatusBar* bar) : QObject(bar) {
  m_text = new QLabel(bar);
  m_text->setObjectName("statusText");
  m_error = new QLabel(bar);
  m_error->setObjectName("statusError");
  m_error->setStyleSheet("color: #d04040;");
  bar->addWidget(m_text, 1);
  bar->addPermanentWidget(m_error);
}

void StatusLine::showFrame(const Frame& frame, AccelKind structure) {
  const SessionStats& s = frame.stats;
  if (s.rays > 0) m_lastMrays = s.mraysPerSecond;
  if (s.editLatencyMs > 0.0) m_lastLatencyMs = s.editLatencyMs;
  QString text = tr("%1 spp%2 · %3 Mrays/s · edit latency %4 ms · %5 · %6 objects · rebuilds %7")
                     .arg(frame.samplesPerPixel)
                     .arg(frame.blockSize > 1 ? tr(" (preview 1/%1)").arg(frame.blockSize) : QString())
                     .arg(m_lastMrays, 0, 'f', 1)
                     .arg(m_lastLatencyMs, 0, 'f', 1)
                     .arg(QString::fromUtf8(accelName(structure).data()))
                     .arg(s.objects)
                     .arg(s.rebuilds);
  if (s.rebuildRunning) text += tr(" (rebuilding)");
  m_text->setText(text);
  if (!frame.error.empty()) m_error->setText(QString::fromStdString(frame.error));
}

void StatusLine::showError(const QString& why) { m_error->setText(why); }

void StatusLine::clearError() { m_error->clear(); }

QString StatusLine::text() const { return m_text->text(); }

QString StatusLine::error() const { return m_error->text(); }

}  // namespace hgrid::studio
