// Play, pause and rewind of the scene's motion paths, and the readout of the
// animation time the image shows ("t = 1.25 s"), for the main window's
// toolbar and View menu. Playing is the session's (edit::SetPlaying): its
// worker moves the animated objects in its own copy of the scene, so
// playing is a view of the document, not an edit of it. The document, the
// outliner, the property panel and a save keep the authored positions;
// Rewind puts the session's objects back on them (a load of the document's
// scene: paused, time 0). Opening another scene stops playing (the
// session's load does, and the play button follows).
//
// The actions are enabled while one motion path has its object in the
// document; the readout follows the frames.
#pragma once

#include <QObject>

#include <functional>
#include <memory>

#include "render/frame.h"
#include "render/session_edit.h"
#include "scene_document.h"

class QAction;
class QLabel;
class QWidget;

namespace hgrid::studio {

class AnimationControls : public QObject {
  Q_OBJECT

 public:
  AnimationControls(SceneDocument& document, std::function<void(Edit)> post, QWidget* parent);

  QAction* playAction() const { return m_play; }      // "playAnimation", checkable, Space in the viewport
  QAction* rewindAction() const { return m_rewind; }  // "rewindAnimation"
  QLabel* timeLabel() const { return m_time; }        // "animationTime"
  void showFrame(const Frame& frame);

 private:
  void onDocumentChanged(const DocumentChange& change);
  void setPlaying(bool playing);
  void updateEnabled();

  SceneDocument& m_document;
  std::function<void(Edit)> m_post;
  QAction* m_play;
  QAction* m_rewind;
  QLabel* m_time;
};

}  // namespace hgrid::studio
