// The left button away from the gizmo (viewport_tool.h): a click selects
// the object the session's pick names (Ctrl or Shift adds or removes it), a
// drag on an object moves the selection in the plane through the picked
// point parallel to the image (the paper's Fig. 6), first selecting the
// object when it is not. The pick is answered between two tiles of a pass:
// a release before the answer is a click (or a quick flick, moved in one
// step) when it comes, and a move before it starts the drag when it comes.
#pragma once

#include <QPointF>

#include <cstdint>
#include <memory>
#include <optional>

#include "viewport_tool.h"

namespace hgrid::studio {

class SelectTool : public ObjectDragTool {
 public:
  using ObjectDragTool::ObjectDragTool;

  // A left press at `pos`: asks for the pick and becomes active.
  void begin(const QPointF& pos, Qt::KeyboardModifiers modifiers);

  void mousePressed(QMouseEvent& event) override;
  void mouseMoved(QMouseEvent& event) override;
  void mouseReleased(QMouseEvent& event) override;
  void focusLost() override;  // a press waiting for its pick stays
  void reset() override;      // and a late pick answer is ignored

 private:
  void onPicked(std::uint64_t press, std::optional<SceneObjectId> id);
  void dragTo(const QPointF& pos);
  void selectFromClick(std::optional<SceneObjectId> id);

  QPointF m_pressPos, m_lastPos, m_releasePos;
  Qt::KeyboardModifiers m_modifiers;
  std::uint64_t m_press = 0;                           // counts presses, so a late pick answer is recognised
  std::optional<std::optional<SceneObjectId>> m_pick;  // outer: answered
  bool m_clickWaiting = false;                         // released before the pick came back
  float m_depth = 1.0f;                                // of the picked point along the view axis
  // Expires with the tool: a pick answered after the viewport is gone is ignored.
  std::shared_ptr<const int> m_alive = std::make_shared<const int>(0);
};

}  // namespace hgrid::studio
