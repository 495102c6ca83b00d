#include "animation_controls.h"

#include <QAction>
#include <QLabel>
#include <QWidget>

#include <algorithm>

namespace hgrid::studio {

namespace {

QString timeText(float seconds) { return QObject::tr("t = %1 s").arg(double(seconds), 0, 'f', 2); }

}  // namespace

AnimationControls::AnimationControls(SceneDocument& document, std::function<void(Edit)> post, QWidget* parent)
    : QObject(parent), m_document(document), m_post(std::move(post)) {
  const QString view =
      tr("Playing moves the objects in the view only: the document, the outliner, the property panel and a "
         "saved project keep the authored positions.");
  m_play = new QAction(tr("&Play Animation"), this);
  m_play->setObjectName("playAnimation");
  m_play->setCheckable(true);
  m_play->setShortcut(QKeySequence(Qt::Key_Space));
  m_play->setShortcutContext(Qt::WidgetShortcut);  // Space in the viewport (where the main window adds it)
  m_play->setToolTip(tr("Play or pause the scene's motion paths (Space in the viewport). %1").arg(view));
  connect(m_play, &QAction::toggled, this, &AnimationControls::setPlaying);

  m_rewind = new QAction(tr("&Rewind Animation"), this);
  m_rewind->setObjectName("rewindAnimation");
  m_rewind->setToolTip(tr("Stop and put the animated objects back where they were authored (t = 0)."));
  connect(m_rewind, &QAction::triggered, this, [this] {
    const QSignalBlocker quiet(m_play);  // the load pauses the session itself
    m_play->setChecked(false);
    m_post(edit::LoadScene{std::make_shared<const Scene>(m_document.scene())});
  });

  m_time = new QLabel(parent);
  m_time->setObjectName("animationTime");
  m_time->setToolTip(tr("The animation time the image shows. %1").arg(view));
  m_time->setMinimumWidth(m_time->fontMetrics().horizontalAdvance(timeText(888.88f)) + 8);
  m_time->setText(timeText(0.0f));

  connect(&m_document, &SceneDocument::changed, this, &AnimationControls::onDocumentChanged);
  updateEnabled();
}

void AnimationControls::showFrame(const Frame& frame) {
  m_time->setText(timeText(frame.animationTime));
}

void AnimationControls::setPlaying(bool playing) { m_post(edit::SetPlaying{playing}); }

void AnimationControls::onDocumentChanged(const DocumentChange& change) {
  if (change.kind == DocumentChange::Kind::Reset) {
    const QSignalBlocker quiet(m_play);  // the session's load stopped playing
    m_play->setChecked(false);
    m_time->setText(timeText(0.0f));
  }
  if (change.kind == DocumentChange::Kind::Reset || change.kind == DocumentChange::Kind::Objects) updateEnabled();
}

void AnimationControls::updateEnabled() {
  const auto& motions = m_document.scene().motions;
  const bool animated =
      std::any_of(motions.begin(), motions.end(), [&](const MotionPath& m) { return m_document.object(m.object); });
  if (!animated && m_play->isChecked()) m_play->setChecked(false);  // pauses the session
  m_play->setEnabled(animated);
  m_rewind->setEnabled(animated);
  m_time->setEnabled(animated);
}

}  // namespace hgrid::studio
