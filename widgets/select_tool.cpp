#include "select_tool.h"

#include <QLineF>
#include <QMouseEvent>

#include <algorithm>

#include "accel/scene_geometry.h"
#include "render/pinhole_camera.h"
#include "render/session_edit.h"
#include "scene/scene_shapes.h"

namespace hgrid::studio {

namespace {

constexpr double kClickSlopPixels = 4.0;  // a press that moves less is a click

bool isClick(const QPointF& press, const QPointF& pos) { return QLineF(press, pos).length() <= kClickSlopPixels; }

// The distance along `ray` to the object's surface, tested on the object's
// own shape (the document's scene, no structure): where a drag's plane lies.
std::optional<float> hitDistance(const Scene& scene, const SceneObject& object, const Ray& ray) {
  try {
    SceneGeometry geometry;
    const GeometryId id = geometry.add(shapeOf(scene, object));
    const TraceRay traceRay(ray);
    Hit hit;
    if (geometry.intersect(id, traceRay, ray.tMin, ray.tMax, hit, nullptr)) return hit.t;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

void SelectTool::begin(const QPointF& pos, Qt::KeyboardModifiers modifiers) {
  m_pressPos = m_lastPos = pos;
  m_modifiers = modifiers;
  activate();
  m_pick.reset();
  m_clickWaiting = false;
  const std::uint64_t press = ++m_press;
  const auto pixel = host().renderPixelAt(pos);
  if (!pixel) {
    m_pick = std::optional<SceneObjectId>();
    return;
  }
  // Of the frame clicked on: its camera and size, whatever renders meanwhile.
  edit::Pick request{pixel->x(), pixel->y(), {}, viewCamera(), imageWidth(), imageHeight()};
  request.done = [this, alive = std::weak_ptr<const int>(m_alive), press](std::optional<SceneObjectId> id) {
    if (!alive.expired()) onPicked(press, id);
  };
  if (!pick(std::move(request))) m_pick = std::optional<SceneObjectId>();
}

void SelectTool::onPicked(std::uint64_t press, std::optional<SceneObjectId> id) {
  if (press != m_press) return;  // an older press
  m_pick = id;
  if (m_clickWaiting) {  // released before the answer came
    m_clickWaiting = false;
    if (!viewportIdle()) return;  // something else began since
    if (isClick(m_pressPos, m_releasePos)) {
      selectFromClick(id);
    } else {  // a quick flick: the whole move at once, one step
      activate();
      dragTo(m_releasePos);
      finishDrag();
    }
    return;
  }
  // Moved far enough while the answer was on its way: the drag starts now.
  if (isActive() && !dragging() && !isClick(m_pressPos, m_lastPos)) dragTo(m_lastPos);
}

void SelectTool::mousePressed(QMouseEvent&) {
  if (dragging()) cancelDrag();  // another button cancels a drag; a press waiting for its pick ignores it
}

void SelectTool::mouseMoved(QMouseEvent& event) {
  m_lastPos = event.position();
  if (event.buttons() == Qt::NoButton) {  // the release went elsewhere: the drag ends here
    if (dragging())
      finishDrag();
    else
      deactivate();
    return;
  }
  dragTo(m_lastPos);
}

void SelectTool::mouseReleased(QMouseEvent& event) {
  if (dragging()) {
    finishDrag();
    return;
  }
  if (event.button() != Qt::LeftButton) return;
  m_releasePos = event.position();
  if (m_pick)
    selectFromClick(*m_pick);
  else
    m_clickWaiting = true;  // the answer selects when it comes
  deactivate();
}

void SelectTool::focusLost() {
  if (dragging()) cancelDrag();
}

void SelectTool::reset() {
  ObjectDragTool::reset();
  m_clickWaiting = false;
  ++m_press;
}

void SelectTool::dragTo(const QPointF& pos) {
  if (!dragging()) {  // pressed: a click yet, or a drag beginning
    if (isClick(m_pressPos, pos) || !m_pick) return;  // a click, or waiting for the pick
    const auto id = *m_pick;
    if (!id || !scene()) {
      deactivate();  // dragging empty space does nothing
      return;
    }
    if (!isSelected(*id)) requestSelection({*id});  // dragging an unselected object selects it first
    const SceneObject* object = scene()->find(*id);
    if (!object) {
      deactivate();
      return;
    }
    // The plane through the picked point parallel to the image.
    const PinholeCamera camera(viewCamera(), imageWidth(), imageHeight());
    const double toRender = imageWidth() / imageRect().width();
    const QPointF rp = (m_pressPos - imageRect().topLeft()) * toRender;
    const Ray ray = camera.ray(float(rp.x()), float(rp.y()));
    const auto t = hitDistance(*scene(), *object, ray);
    const glm::vec3 point = t ? ray.origin + *t * ray.direction : object->transform.translation;
    m_depth = glm::dot(point - camera.eye(), camera.forward());
    if (!beginDrag()) {
      deactivate();
      return;
    }
  }
  if (imageWidth() == 0) return;
  dragInPlane(pos - m_pressPos, m_depth);
}

void SelectTool::selectFromClick(std::optional<SceneObjectId> id) {
  const bool adding = m_modifiers & (Qt::ControlModifier | Qt::ShiftModifier);
  ObjectIds chosen = adding ? selection() : ObjectIds{};
  if (id) {
    const auto at = std::find(chosen.begin(), chosen.end(), *id);
    if (adding && at != chosen.end())
      chosen.erase(at);
    else if (at == chosen.end())
      chosen.push_back(*id);
  }
  if (chosen == selection()) return;
  host().repaintView();
  requestSelection(chosen);
}

}  // namespace hgrid::studio
