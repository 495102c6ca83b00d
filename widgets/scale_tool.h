// Scaling the selection with the mouse (viewport_tool.h): the factor is e
// per 150 pixels the mouse goes right of where the scale began. Begun by S
// it follows the mouse with no button held, a left click keeps it and
// another button (or Esc) cancels it; begun by Shift + left drag on the
// gizmo's centre it ends with the button and another button cancels it.
#pragma once

#include <QPointF>

#include "viewport_tool.h"

namespace hgrid::studio {

class ScaleTool : public ObjectDragTool {
 public:
  using ObjectDragTool::ObjectDragTool;

  // S with the mouse at `pos`; or a press there on the gizmo's centre.
  // Active unless nothing is selected.
  void beginFromKey(const QPointF& pos) { begin(pos, false); }
  void beginWithButton(const QPointF& pos) { begin(pos, true); }

  void mousePressed(QMouseEvent& event) override;
  void mouseMoved(QMouseEvent& event) override;
  void mouseReleased(QMouseEvent& event) override;

 private:
  void begin(const QPointF& pos, bool withButton);

  QPointF m_pressPos;
  bool m_withButton = false;
};

}  // namespace hgrid::studio
