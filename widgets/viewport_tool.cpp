#include "viewport_tool.h"

#include <algorithm>

#include "render/pinhole_camera.h"
#include "render/session_edit.h"

namespace hgrid::studio {

bool ViewportTool::isActive() const { return m_host.activeTool() == this; }

void ViewportTool::deactivate() {
  if (isActive()) m_host.setActiveTool(nullptr);
}

bool ViewportTool::isSelected(SceneObjectId id) const {
  const ObjectIds& ids = selection();
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

bool ViewportTool::pick(edit::Pick request) const { return m_host.pick(std::move(request)); }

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
  host().requestTransforms(transforms, m_interaction);
}

void ObjectDragTool::finishDrag() {
  m_start.clear();
  m_interaction = 0;
  deactivate();
  host().repaintView();
}

void ObjectDragTool::cancelDrag() {
  if (dragging()) request(m_start);
  finishDrag();
}

}  // namespace hgrid::studio
