#include "viewport_tool.h"

#include <algorithm>

#include "render/pinhole_camera.h"
#include "viewport_widget.h"

namespace hgrid::studio {

bool ViewportTool::isActive() const { return m_viewport.m_tool == this; }

void ViewportTool::activate() { m_viewport.m_tool = this; }

void ViewportTool::deactivate() {
  if (isActive()) m_viewport.m_tool = nullptr;
}

bool ViewportTool::viewportIdle() const { return m_viewport.m_tool == nullptr; }

const Scene* ViewportTool::scene() const { return m_viewport.m_scene; }

const ObjectIds& ViewportTool::selection() const { return m_viewport.m_selection; }

bool ViewportTool::isSelected(SceneObjectId id) const {
  const ObjectIds& ids = selection();
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

const Camera& ViewportTool::viewCamera() const { return m_viewport.viewCamera(); }

int ViewportTool::imageWidth() const { return m_viewport.m_image.width(); }

int ViewportTool::imageHeight() const { return m_viewport.m_image.height(); }

QRectF ViewportTool::imageRect() const { return m_viewport.imageRect(); }

std::optional<glm::vec3> ViewportTool::selectionCentre() const { return m_viewport.selectionCentre(); }

std::optional<TranslateGizmo> ViewportTool::gizmo() const { return m_viewport.gizmo(); }

bool ViewportTool::pick(edit::Pick request) const {
  if (!m_viewport.m_pick) return false;
  m_viewport.m_pick(std::move(request));
  return true;
}

void ViewportTool::requestSelection(const ObjectIds& ids) {
  m_viewport.m_selection = ids;
  Q_EMIT m_viewport.selectionRequested(m_viewport.m_selection);
}

// ---- ObjectDragTool ----------------------------------------------------------

bool ObjectDragTool::beginDrag() {
  m_start.clear();
  if (const Scene* s = scene())
    for (const SceneObject* o : objectsOf(*s, selection())) m_start.push_back({o->id, o->transform});
  if (m_start.empty()) return false;
  m_interaction = newInteraction();
  return true;
}

void ObjectDragTool::reset() {
  m_start.clear();
  m_interaction = 0;
}

glm::vec3 ObjectDragTool::startCentre() const {
  glm::vec3 c(0.0f);
  for (const ObjectTransform& t : m_start) c += t.transform.translation;
  return c / float(m_start.size());
}

void ObjectDragTool::dragInPlane(const QPointF& total, float depth) {
  const PinholeCamera camera(viewCamera(), imageWidth(), imageHeight());
  const double toRender = imageWidth() / imageRect().width();
  const float perPixel = camera.worldPerPixel(depth) * float(toRender);
  const glm::vec3 shift = (float(total.x()) * camera.right() - float(total.y()) * camera.up()) * perPixel;
  ObjectTransforms moved = m_start;
  for (ObjectTransform& t : moved) t.transform.translation += shift;
  request(moved);
}

void ObjectDragTool::request(const ObjectTransforms& transforms) {
  Q_EMIT viewport().transformsRequested(transforms, m_interaction);
}

void ObjectDragTool::finishDrag() {
  m_start.clear();
  m_interaction = 0;
  deactivate();
  viewport().update();
}

void ObjectDragTool::cancelDrag() {
  if (dragging()) request(m_start);
  finishDrag();
}

}  // namespace hgrid::studio
