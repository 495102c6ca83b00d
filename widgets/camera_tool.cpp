#include "camera_tool.h"

#include <QMouseEvent>
#include <QWheelEvent>

#include <algorithm>

#include "camera_navigation.h"
#include "scene/scene_shapes.h"

namespace hgrid::studio {

namespace {

constexpr float kOrbitPerPixel = 0.008f;  // radians
constexpr float kDollyPerPixel = 0.02f;   // wheel steps per pixel of a dolly drag

}  // namespace

bool CameraTool::begin(QMouseEvent& event) {
  const Qt::MouseButton button = event.button();
  const Qt::KeyboardModifiers modifiers = event.modifiers();
  const bool alt = modifiers & Qt::AltModifier;
  if (button == Qt::MiddleButton || (alt && button == Qt::LeftButton)) {
    const bool panning =
        (button == Qt::MiddleButton && (modifiers & Qt::ShiftModifier)) || (alt && button == Qt::MiddleButton);
    const bool dollying = button == Qt::MiddleButton && (modifiers & Qt::ControlModifier);
    m_move = dollying ? Move::Dolly : panning ? Move::Pan : Move::Orbit;
  } else if (alt && button == Qt::RightButton) {
    m_move = Move::Dolly;
  } else {
    return false;
  }
  m_lastPos = event.position();
  activate();
  return true;
}

void CameraTool::mouseMoved(QMouseEvent& event) {
  const QPointF delta = event.position() - m_lastPos;
  m_lastPos = event.position();
  if (event.buttons() == Qt::NoButton) {  // the release went elsewhere
    deactivate();
    return;
  }
  const Scene* s = scene();
  if (!s) return;
  switch (m_move) {
    case Move::Orbit:
      host().requestCamera(orbit(s->camera, float(delta.x()) * kOrbitPerPixel, float(delta.y()) * kOrbitPerPixel));
      return;
    case Move::Pan:
      host().requestCamera(pan(s->camera, float(delta.x()), float(delta.y()), std::max(1, host().viewHeight())));
      return;
    case Move::Dolly:
      host().requestCamera(dolly(s->camera, float(-delta.y()) * kDollyPerPixel));
      return;
  }
}

void CameraTool::wheel(QWheelEvent& event) {
  const Scene* s = scene();
  if (!s) return;
  const float steps = float(event.angleDelta().y()) / 120.0f;
  if (steps != 0.0f) host().requestCamera(dolly(s->camera, steps));
  event.accept();
}

void CameraTool::frameSelection() {
  const Scene* s = scene();
  if (!s) return;
  Aabb box;
  for (const SceneObject* o : objectsOf(*s, selection())) try {
      box.extend(shapeBounds(shapeOf(*s, *o)));
    } catch (const std::exception&) {
    }
  if (!box.isEmpty()) host().requestCamera(frameBox(s->camera, box));
}

void CameraTool::frameScene() {
  const Scene* s = scene();
  if (!s) return;
  Aabb box;
  for (const SceneObject& o : s->objects) try {
      box.extend(shapeBounds(shapeOf(*s, o)));
    } catch (const std::exception&) {
    }
  if (!box.isEmpty()) host().requestCamera(frameBox(s->camera, box));
}

}  // namespace hgrid::studio
