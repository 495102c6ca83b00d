#include "gizmo_tool.h"

#include <QMouseEvent>

#include "render/pinhole_camera.h"

namespace hgrid::studio {

void GizmoTool::begin(const QPointF& pos, GizmoPart part) {
  m_pressPos = pos;
  m_axis.reset();
  if (part != GizmoPart::Centre) m_axis = part;
  if (beginDrag()) activate();
  if (!m_axis) {  // the centre moves the selection in the plane through it
    const auto centre = selectionCentre();
    const auto c = centre ? PinholeCamera(viewCamera(), imageWidth(), imageHeight()).project(*centre) : std::nullopt;
    m_depth = c ? c->depth : 1.0f;
  }
}

void GizmoTool::hover(const QPointF& pos) {
  const auto g = gizmo();
  const auto part = g ? g->partAt(pos) : std::nullopt;
  if (part == m_hover) return;
  m_hover = part;
  host().repaintView();
}

std::optional<GizmoPart> GizmoTool::highlighted() const { return isActive() && m_axis ? m_axis : m_hover; }

void GizmoTool::mousePressed(QMouseEvent&) { cancelDrag(); }

void GizmoTool::mouseMoved(QMouseEvent& event) {
  if (event.buttons() == Qt::NoButton) {  // the release went elsewhere: the drag ends here
    finishDrag();
    return;
  }
  if (imageWidth() == 0) return;
  const QPointF total = event.position() - m_pressPos;
  if (!m_axis) {
    dragInPlane(total, m_depth);
    return;
  }
  const TranslateGizmo g(viewCamera(), imageWidth(), imageHeight(), imageRect(), startCentre());
  const glm::vec3 shift = g.axisMove(*m_axis, total);
  ObjectTransforms moved = start();
  for (ObjectTransform& t : moved) t.transform.translation += shift;
  request(moved);
}

void GizmoTool::mouseReleased(QMouseEvent&) { finishDrag(); }

void GizmoTool::reset() {
  ObjectDragTool::reset();
  m_axis.reset();
}

}  // namespace hgrid::studio
