// Camera navigation in the viewport (viewport_tool.h), as Blender and Maya
// do it by default: a middle drag (or Alt + left) orbits about the target,
// Shift + middle (or Alt + middle) pans, Ctrl + middle (or Alt + right)
// dollies, until a button is released; the wheel dollies, F frames the
// selection and Home the scene. Each move asks for the camera
// (cameraChanged), from the scene's camera: moving the camera is not an undo
// step (camera_navigation.h).
#pragma once

#include <QPointF>

#include "viewport_tool.h"

class QWheelEvent;

namespace hgrid::studio {

class CameraTool : public ViewportTool {
 public:
  using ViewportTool::ViewportTool;

  // An idle press: true (and active) when it starts an orbit, a pan or a dolly.
  bool begin(QMouseEvent& event);
  void wheel(QWheelEvent& event);
  void frameSelection();
  void frameScene();

  void mousePressed(QMouseEvent&) override {}  // other buttons do nothing while the camera moves
  void mouseMoved(QMouseEvent& event) override;
  void mouseReleased(QMouseEvent&) override { deactivate(); }
  void cancel() override { deactivate(); }

 private:
  enum class Move { Orbit, Pan, Dolly };

  Move m_move = Move::Orbit;
  QPointF m_lastPos;
};

}  // namespace hgrid::studio
