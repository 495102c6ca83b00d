#include "scale_tool.h"

#include <QMouseEvent>

#include <cmath>

namespace hgrid::studio {

namespace {
constexpr double kScalePixels = 150.0;  // mouse pixels per factor e
}  // namespace

void ScaleTool::begin(const QPointF& pos, bool withButton) {
  m_pressPos = pos;
  m_withButton = withButton;
  if (beginDrag()) activate();
}

void ScaleTool::mousePressed(QMouseEvent& event) {
  if (event.button() == Qt::LeftButton && !m_withButton)
    finishDrag();  // the click that keeps an S scale
  else
    cancelDrag();
}

void ScaleTool::mouseMoved(QMouseEvent& event) {
  if (m_withButton && event.buttons() == Qt::NoButton) {  // the release went elsewhere: the scale ends here
    finishDrag();
    return;
  }
  if (imageWidth() == 0) return;
  const float factor = float(std::exp((event.position().x() - m_pressPos.x()) / kScalePixels));
  ObjectTransforms scaled = start();
  for (ObjectTransform& t : scaled) t.transform.scale *= factor;
  request(scaled);
}

void ScaleTool::mouseReleased(QMouseEvent&) {
  if (m_withButton) finishDrag();  // an S scale ends with a click instead
}

}  // namespace hgrid::studio
