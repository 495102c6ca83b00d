// A left drag on the translate gizmo (viewport_tool.h): on an axis handle
// it moves the selection along that axis, on the centre (without Shift,
// which scales: scale_tool.h) in the plane through the centre parallel to
// the image. The drag ends with the button; another button cancels it.
// Idle, the tool marks the handle under the mouse.
#pragma once

#include <QPointF>

#include <optional>

#include "translate_gizmo.h"
#include "viewport_tool.h"

namespace hgrid::studio {

class GizmoTool : public ObjectDragTool {
 public:
  using ObjectDragTool::ObjectDragTool;

  // A left press at `pos` on `part`; active unless nothing is selected.
  void begin(const QPointF& pos, GizmoPart part);
  // Idle: the part under the mouse is the one highlighted.
  void hover(const QPointF& pos);
  // The part to draw highlighted: the axis dragged, else the one hovered.
  std::optional<GizmoPart> highlighted() const;

  void mousePressed(QMouseEvent& event) override;
  void mouseMoved(QMouseEvent& event) override;
  void mouseReleased(QMouseEvent& event) override;
  void reset() override;

 private:
  QPointF m_pressPos;
  std::optional<GizmoPart> m_axis;  // none: the centre, in the plane
  std::optional<GizmoPart> m_hover;
  float m_depth = 1.0f;  // of the centre along the view axis
};

}  // namespace hgrid::studio
