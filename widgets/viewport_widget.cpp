#include "viewport_widget.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPointer>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

#include "accel/scene_geometry.h"
#include "camera_navigation.h"
#include "frame_image.h"
#include "render/heat_ramp.h"
#include "render/pinhole_camera.h"
#include "scene/scene_shapes.h"

namespace hgrid::studio {

namespace {

constexpr int kResizeDebounceMs = 150;
constexpr double kClickSlopPixels = 4.0;  // a press that moves less is a click
constexpr float kOrbitPerPixel = 0.008f;  // radians
constexpr float kDollyPerPixel = 0.02f;   // wheel steps per pixel of an Alt + right drag
constexpr double kScalePixels = 150.0;    // mouse pixels per factor e of a scale drag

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

ViewportWidget::ViewportWidget(QWidget* parent) : QWidget(parent) {
  setObjectName("viewport");
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(160, 120);
  m_resizeTimer.setSingleShot(true);
  m_resizeTimer.setInterval(kResizeDebounceMs);
  connect(&m_resizeTimer, &QTimer::timeout, this, [this] { Q_EMIT renderSizeWanted(wantedRenderSize()); });
}

void ViewportWidget::setScene(const Scene* scene) {
  m_scene = scene;
  // Whatever was going on belonged to the old scene: dropped, not undone
  // (its ids may name other objects now), and late pick answers ignored.
  m_mode = Mode::Idle;
  m_dragStart.clear();
  m_dragAxis.reset();
  m_clickWaiting = false;
  ++m_press;
  update();
}

void ViewportWidget::focusOutEvent(QFocusEvent* event) {
  if (isObjectDrag())
    cancelDrag();
  else if (m_mode != Mode::Pressed)
    m_mode = Mode::Idle;
  QWidget::focusOutEvent(event);
}

void ViewportWidget::setSelection(const ObjectIds& ids) {
  m_selection = ids;
  update();
}

void ViewportWidget::showFrame(std::shared_ptr<const Frame> frame) {
  m_frame = std::move(frame);
  m_image = m_frame ? toQImage(m_frame->image) : QImage();
  update();
}

void ViewportWidget::setOverlayOptions(const OverlayOptions& options) {
  m_overlayOptions = options;
  update();
}

QSize ViewportWidget::wantedRenderSize() const {
  const qreal dpr = devicePixelRatioF();
  return {std::max(1, int(std::lround(width() * dpr))), std::max(1, int(std::lround(height() * dpr)))};
}

QRectF ViewportWidget::imageRect() const {
  if (m_image.isNull()) return QRectF(rect());
  const double scale = std::min(double(width()) / m_image.width(), double(height()) / m_image.height());
  const QSizeF size(m_image.width() * scale, m_image.height() * scale);
  return QRectF(QPointF((width() - size.width()) / 2.0, (height() - size.height()) / 2.0), size);
}

std::optional<QPoint> ViewportWidget::renderPixelAt(const QPointF& widgetPos) const {
  if (m_image.isNull()) return std::nullopt;
  const QRectF target = imageRect();
  if (!target.contains(widgetPos)) return std::nullopt;
  const double scale = m_image.width() / target.width();
  const QPoint p(int((widgetPos.x() - target.left()) * scale), int((widgetPos.y() - target.top()) * scale));
  return QPoint(std::clamp(p.x(), 0, m_image.width() - 1), std::clamp(p.y(), 0, m_image.height() - 1));
}

std::optional<glm::vec3> ViewportWidget::pointAtTargetDepth(const QPointF& widgetPos) const {
  if (m_image.isNull()) return std::nullopt;
  const QRectF target = imageRect();
  if (!target.contains(widgetPos)) return std::nullopt;
  const double scale = m_image.width() / target.width();
  const Camera& camera = viewCamera();
  const PinholeCamera view(camera, m_image.width(), m_image.height());
  const Ray ray = view.ray(float((widgetPos.x() - target.left()) * scale), float((widgetPos.y() - target.top()) * scale));
  const float along = glm::dot(ray.direction, view.forward());
  if (!(along > 0.0f)) return std::nullopt;
  return ray.origin + ray.direction * (glm::dot(camera.at - ray.origin, view.forward()) / along);
}

const Camera& ViewportWidget::viewCamera() const {
  static const Camera kDefault;
  if (m_frame) return m_frame->camera;
  return m_scene ? m_scene->camera : kDefault;
}

bool ViewportWidget::isSelected(SceneObjectId id) const {
  return std::find(m_selection.begin(), m_selection.end(), id) != m_selection.end();
}

std::optional<glm::vec3> ViewportWidget::selectionCentre() const {
  if (!m_scene || m_selection.empty()) return std::nullopt;
  glm::vec3 sum(0.0f);
  int n = 0;
  for (const SceneObject* o : objectsOf(*m_scene, m_selection)) {
    sum += o->transform.translation;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / float(n);
}

std::optional<TranslateGizmo> ViewportWidget::gizmo() const {
  const auto centre = selectionCentre();
  if (!centre || m_image.isNull()) return std::nullopt;
  TranslateGizmo g(viewCamera(), m_image.width(), m_image.height(), imageRect(), *centre);
  if (!g.visible()) return std::nullopt;
  return g;
}

// ---- painting --------------------------------------------------------------

void ViewportWidget::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(38, 38, 42));
  if (m_image.isNull()) {
    painter.setPen(QColor(200, 200, 200));
    painter.drawText(rect(), Qt::AlignCenter, tr("Rendering…"));
    return;
  }
  const QRectF target = imageRect();
  painter.drawImage(target, m_image);
  m_overlayPainter.paint(painter, *m_frame, target, m_overlayOptions);
  paintSelection(painter, target);
  if (const auto g = gizmo()) g->paint(painter, m_mode == Mode::MoveAxis ? m_dragAxis : m_hoverPart);
  if (m_overlayOptions.costHeatMap) paintCostLegend(painter, target);
  if (!m_frame->error.empty()) {
    painter.setPen(QColor(255, 120, 120));
    painter.drawText(target.adjusted(8, 8, -8, -8), Qt::AlignBottom | Qt::AlignLeft | Qt::TextWordWrap,
                     QString::fromStdString(m_frame->error));
  }
}

void ViewportWidget::paintSelection(QPainter& painter, const QRectF& target) const {
  if (!m_scene || m_selection.empty()) return;
  QVector<QLineF> lines;
  for (const SceneObject* o : objectsOf(*m_scene, m_selection)) {
    try {
      appendBoxEdges(lines, shapeBounds(shapeOf(*m_scene, *o)), viewCamera(), m_image.width(), m_image.height(),
                     target);
    } catch (const std::exception&) {
    }
  }
  QPen pen(QColor(255, 150, 30), 1.5);
  pen.setCosmetic(true);
  painter.save();
  painter.setClipRect(target);
  painter.setPen(pen);
  painter.drawLines(lines);
  painter.restore();
}

void ViewportWidget::paintCostLegend(QPainter& painter, const QRectF& target) const {
  const QRectF bar(target.right() - 40, target.top() + 20, 16, std::min(220.0, target.height() - 40));
  QLinearGradient gradient(bar.bottomLeft(), bar.topLeft());
  for (int i = 0; i <= 20; ++i) {
    const float t = float(i) / 20.0f;
    const glm::vec3 c = heatRamp(t);
    gradient.setColorAt(t, QColor::fromRgbF(c.x, c.y, c.z));
  }
  painter.save();
  painter.fillRect(bar.adjusted(-70, -14, 28, 14), QColor(0, 0, 0, 150));
  painter.fillRect(bar, gradient);
  painter.setPen(Qt::white);
  painter.drawRect(bar);
  const QRectF labels(bar.left() - 68, bar.top() - 8, 64, bar.height() + 16);
  painter.drawText(labels, Qt::AlignRight | Qt::AlignTop, tr("most"));
  painter.drawText(labels, Qt::AlignRight | Qt::AlignVCenter, tr("cost"));
  painter.drawText(labels, Qt::AlignRight | Qt::AlignBottom, tr("none"));
  painter.restore();
}

void ViewportWidget::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  m_resizeTimer.start();
}

// ---- mouse and keys --------------------------------------------------------

void ViewportWidget::mousePressEvent(QMouseEvent* event) {
  setFocus(Qt::MouseFocusReason);
  if (m_mode == Mode::Scale) {  // a scale: left keeps it, another button cancels
    if (event->button() == Qt::LeftButton && !m_dragAxis)
      finishDrag();
    else
      cancelDrag();
    return;
  }
  if (m_mode != Mode::Idle) {  // another button during a drag or a camera move
    if (isObjectDrag()) cancelDrag();
    return;
  }
  const QPointF pos = event->position();
  m_pressPos = m_lastPos = pos;
  m_pressModifiers = event->modifiers();
  const bool alt = event->modifiers() & Qt::AltModifier;
  if (event->button() == Qt::MiddleButton || (alt && event->button() == Qt::LeftButton)) {
    const bool panning = (event->button() == Qt::MiddleButton && (event->modifiers() & Qt::ShiftModifier)) ||
                         (alt && event->button() == Qt::MiddleButton);
    const bool dollying = event->button() == Qt::MiddleButton && (event->modifiers() & Qt::ControlModifier);
    m_mode = dollying ? Mode::Dolly : panning ? Mode::Pan : Mode::Orbit;
    return;
  }
  if (alt && event->button() == Qt::RightButton) {
    m_mode = Mode::Dolly;
    return;
  }
  if (event->button() != Qt::LeftButton) return;
  if (const auto g = gizmo())
    if (const auto part = g->partAt(pos)) {
      const bool scale = *part == GizmoPart::Centre;
      if (scale && !(event->modifiers() & Qt::ShiftModifier)) {
        // The centre moves the selection in the plane through it.
        beginObjectDrag(Mode::MovePlane, std::nullopt);
        const auto c = PinholeCamera(viewCamera(), m_image.width(), m_image.height()).project(*selectionCentre());
        m_dragDepth = c ? c->depth : 1.0f;
      } else {
        beginObjectDrag(scale ? Mode::Scale : Mode::MoveAxis, part);
      }
      return;
    }
  // A pick decides between a click, a drag of the object and nothing.
  m_mode = Mode::Pressed;
  m_pressPick.reset();
  m_clickWaiting = false;
  const std::uint64_t press = ++m_press;
  const auto pixel = renderPixelAt(pos);
  if (!pixel || !m_pick) {
    m_pressPick = std::optional<SceneObjectId>();
    return;
  }
  // Of the frame clicked on: its camera and size, whatever renders meanwhile.
  edit::Pick request{pixel->x(), pixel->y(), {}, viewCamera(), m_image.width(), m_image.height()};
  QPointer<ViewportWidget> self(this);
  request.done = [self, press](std::optional<SceneObjectId> id) {
    if (self) self->onPicked(press, id);
  };
  m_pick(std::move(request));
}

bool ViewportWidget::isObjectDrag() const {
  return m_mode == Mode::MovePlane || m_mode == Mode::MoveAxis || m_mode == Mode::Scale;
}

void ViewportWidget::onPicked(std::uint64_t press, std::optional<SceneObjectId> id) {
  if (press != m_press) return;  // an older press
  m_pressPick = id;
  if (m_clickWaiting) {  // released before the answer came
    m_clickWaiting = false;
    if (m_mode != Mode::Idle) return;  // something else began since
    if (QLineF(m_pressPos, m_releasePos).length() <= kClickSlopPixels) {
      selectFromClick(id, m_pressModifiers);
    } else {  // a quick flick: the whole move at once, one step
      m_mode = Mode::Pressed;
      dragTo(m_releasePos);
      finishDrag();
    }
    return;
  }
  // Moved far enough while the answer was on its way: the drag starts now.
  if (m_mode == Mode::Pressed && QLineF(m_pressPos, m_lastPos).length() > kClickSlopPixels) dragTo(m_lastPos);
}

void ViewportWidget::beginObjectDrag(Mode mode, std::optional<GizmoPart> axis) {
  m_dragStart.clear();
  if (m_scene)
    for (const SceneObject* o : objectsOf(*m_scene, m_selection)) m_dragStart.push_back({o->id, o->transform});
  if (m_dragStart.empty()) {
    m_mode = Mode::Idle;
    return;
  }
  m_mode = mode;
  m_dragAxis = axis;
  m_interaction = newInteraction();
}

void ViewportWidget::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  const QPointF delta = pos - m_lastPos;
  m_lastPos = pos;
  // A release that never came (a dialog took it): the drag ends here.
  const bool held = event->buttons() != Qt::NoButton;
  if (!held && m_mode != Mode::Idle && !(m_mode == Mode::Scale && !m_dragAxis)) {
    if (isObjectDrag())
      finishDrag();
    else
      m_mode = Mode::Idle;
    return;
  }
  switch (m_mode) {
    case Mode::Idle: {
      const auto g = gizmo();
      const auto part = g ? g->partAt(pos) : std::nullopt;
      if (part != m_hoverPart) {
        m_hoverPart = part;
        update();
      }
      return;
    }
    case Mode::Orbit:
      if (m_scene)
        Q_EMIT cameraChanged(
            orbit(m_scene->camera, float(delta.x()) * kOrbitPerPixel, float(delta.y()) * kOrbitPerPixel));
      return;
    case Mode::Pan:
      if (m_scene)
        Q_EMIT cameraChanged(pan(m_scene->camera, float(delta.x()), float(delta.y()), std::max(1, height())));
      return;
    case Mode::Dolly:
      if (m_scene) Q_EMIT cameraChanged(dolly(m_scene->camera, float(-delta.y()) * kDollyPerPixel));
      return;
    default:
      dragTo(pos);
  }
}

void ViewportWidget::dragTo(const QPointF& pos) {
  if (m_mode == Mode::Pressed) {
    if (QLineF(m_pressPos, pos).length() <= kClickSlopPixels || !m_pressPick) return;  // a click, or waiting
    const auto id = *m_pressPick;
    if (!id || !m_scene) {
      m_mode = Mode::Idle;  // dragging empty space does nothing
      return;
    }
    if (!isSelected(*id)) {  // dragging an unselected object selects it first
      m_selection = {*id};
      Q_EMIT selectionRequested(m_selection);
    }
    const SceneObject* object = m_scene->find(*id);
    if (!object) {
      m_mode = Mode::Idle;
      return;
    }
    // The plane through the picked point parallel to the image.
    const PinholeCamera camera(viewCamera(), m_image.width(), m_image.height());
    const double toRender = m_image.width() / imageRect().width();
    const QPointF rp = (m_pressPos - imageRect().topLeft()) * toRender;
    const Ray ray = camera.ray(float(rp.x()), float(rp.y()));
    const auto t = hitDistance(*m_scene, *object, ray);
    const glm::vec3 point = t ? ray.origin + *t * ray.direction : object->transform.translation;
    m_dragDepth = glm::dot(point - camera.eye(), camera.forward());
    beginObjectDrag(Mode::MovePlane, std::nullopt);
    if (m_mode == Mode::Idle) return;
  }
  if (m_dragStart.empty() || m_image.isNull()) return;
  const QPointF total = pos - m_pressPos;
  const PinholeCamera camera(viewCamera(), m_image.width(), m_image.height());
  const double toRender = m_image.width() / imageRect().width();
  ObjectTransforms moved = m_dragStart;
  if (m_mode == Mode::MovePlane) {
    const float perPixel = camera.worldPerPixel(m_dragDepth) * float(toRender);
    const glm::vec3 shift = (float(total.x()) * camera.right() - float(total.y()) * camera.up()) * perPixel;
    for (ObjectTransform& t : moved) t.transform.translation += shift;
  } else if (m_mode == Mode::MoveAxis) {
    const auto g = TranslateGizmo(viewCamera(), m_image.width(), m_image.height(), imageRect(), [&] {
      glm::vec3 c(0.0f);
      for (const ObjectTransform& t : m_dragStart) c += t.transform.translation;
      return c / float(m_dragStart.size());
    }());
    const glm::vec3 shift = g.axisMove(*m_dragAxis, total);
    for (ObjectTransform& t : moved) t.transform.translation += shift;
  } else if (m_mode == Mode::Scale) {
    const float factor = float(std::exp((pos.x() - m_pressPos.x()) / kScalePixels));
    for (ObjectTransform& t : moved) t.transform.scale *= factor;
  } else {
    return;
  }
  Q_EMIT transformsRequested(moved, m_interaction);
}

void ViewportWidget::mouseReleaseEvent(QMouseEvent* event) {
  switch (m_mode) {
    case Mode::Pressed:
      if (event->button() != Qt::LeftButton) return;
      m_releasePos = event->position();
      if (m_pressPick)
        selectFromClick(*m_pressPick, m_pressModifiers);
      else
        m_clickWaiting = true;  // the answer selects when it comes
      m_mode = Mode::Idle;
      return;
    case Mode::Scale:
      if (m_dragAxis) finishDrag();  // a gizmo scale ends with the button; an S scale with a click
      return;
    case Mode::MovePlane:
    case Mode::MoveAxis:
      finishDrag();
      return;
    default:
      m_mode = Mode::Idle;
  }
}

void ViewportWidget::finishDrag() {
  m_mode = Mode::Idle;
  m_dragStart.clear();
  m_dragAxis.reset();
  m_interaction = 0;
  update();
}

void ViewportWidget::cancelDrag() {
  // Back to where the drag began: the merged step is then obsolete and goes.
  if (isObjectDrag() && !m_dragStart.empty()) Q_EMIT transformsRequested(m_dragStart, m_interaction);
  finishDrag();
}

void ViewportWidget::selectFromClick(std::optional<SceneObjectId> id, Qt::KeyboardModifiers modifiers) {
  const bool adding = modifiers & (Qt::ControlModifier | Qt::ShiftModifier);
  ObjectIds selection = adding ? m_selection : ObjectIds{};
  if (id) {
    const auto at = std::find(selection.begin(), selection.end(), *id);
    if (adding && at != selection.end())
      selection.erase(at);
    else if (at == selection.end())
      selection.push_back(*id);
  }
  if (selection == m_selection) return;
  m_selection = selection;
  update();
  Q_EMIT selectionRequested(m_selection);
}

void ViewportWidget::wheelEvent(QWheelEvent* event) {
  if (!m_scene) return;
  const float steps = float(event->angleDelta().y()) / 120.0f;
  if (steps != 0.0f) Q_EMIT cameraChanged(dolly(m_scene->camera, steps));
  event->accept();
}

void ViewportWidget::keyPressEvent(QKeyEvent* event) {
  if (!m_scene) return QWidget::keyPressEvent(event);
  switch (event->key()) {
    case Qt::Key_F: {
      Aabb box;
      for (const SceneObject* o : objectsOf(*m_scene, m_selection)) try {
          box.extend(shapeBounds(shapeOf(*m_scene, *o)));
        } catch (const std::exception&) {
        }
      if (!box.isEmpty()) Q_EMIT cameraChanged(frameBox(m_scene->camera, box));
      return;
    }
    case Qt::Key_Home: {
      Aabb box;
      for (const SceneObject& o : m_scene->objects) try {
          box.extend(shapeBounds(shapeOf(*m_scene, o)));
        } catch (const std::exception&) {
        }
      if (!box.isEmpty()) Q_EMIT cameraChanged(frameBox(m_scene->camera, box));
      return;
    }
    case Qt::Key_S:
      if (m_mode == Mode::Idle && !m_selection.empty()) {
        m_pressPos = m_lastPos = mapFromGlobal(QCursor::pos());
        beginObjectDrag(Mode::Scale, std::nullopt);
      }
      return;
    case Qt::Key_Escape:
      cancelDrag();
      return;
    case Qt::Key_Delete:
    case Qt::Key_Backspace:
      if (m_mode == Mode::Idle && !m_selection.empty()) Q_EMIT deleteRequested();
      return;
    default:
      QWidget::keyPressEvent(event);
  }
}

}  // namespace hgrid::studio
