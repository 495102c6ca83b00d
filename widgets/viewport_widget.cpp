#include "viewport_widget.h"

#include <QAbstractTextDocumentLayout>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "camera_tool.h"
#include "frame_image.h"
#include "gizmo_tool.h"
#include "render/heat_ramp.h"
#include "render/pinhole_camera.h"
#include "scale_tool.h"
#include "scene/scene_shapes.h"
#include "select_tool.h"
#include "viewport_controls.h"

namespace hgrid::studio {

namespace {
constexpr int kResizeDebounceMs = 150;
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
  ViewportToolHost& host = *this;
  m_selectTool = std::make_unique<SelectTool>(host);
  m_gizmoTool = std::make_unique<GizmoTool>(host);
  m_scaleTool = std::make_unique<ScaleTool>(host);
  m_cameraTool = std::make_unique<CameraTool>(host);
}

ViewportWidget::~ViewportWidget() = default;

void ViewportWidget::setScene(const Scene* scene) {
  m_scene = scene;
  // Whatever was going on belonged to the old scene: dropped, not undone
  // (its ids may name other objects now), and late pick answers ignored.
  m_tool = nullptr;
  for (ViewportTool* tool : std::initializer_list<ViewportTool*>{m_selectTool.get(), m_gizmoTool.get(),
                                                                 m_scaleTool.get(), m_cameraTool.get()})
    tool->reset();
  update();
}

void ViewportWidget::focusOutEvent(QFocusEvent* event) {
  if (m_tool) m_tool->focusLost();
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

bool ViewportWidget::pick(edit::Pick request) const {
  if (!m_pick) return false;
  m_pick(std::move(request));
  return true;
}

void ViewportWidget::requestSelection(const ObjectIds& ids) {
  m_selection = ids;
  Q_EMIT selectionRequested(m_selection);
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
    if (m_controlsShown) paintControls(painter);
    return;
  }
  const QRectF target = imageRect();
  painter.drawImage(target, m_image);
  m_overlayPainter.paint(painter, *m_frame, target, m_overlayOptions);
  paintSelection(painter, target);
  if (const auto g = gizmo()) g->paint(painter, m_gizmoTool->highlighted());
  if (m_overlayOptions.costHeatMap) paintCostLegend(painter, target);
  if (!m_frame->error.empty()) {
    painter.setPen(QColor(255, 120, 120));
    painter.drawText(target.adjusted(8, 8, -8, -8), Qt::AlignBottom | Qt::AlignLeft | Qt::TextWordWrap,
                     QString::fromStdString(m_frame->error));
  }
  if (m_controlsShown) paintControls(painter);
}

void ViewportWidget::setControlsShown(bool shown) {
  m_controlsShown = shown;
  update();
}

void ViewportWidget::paintControls(QPainter& painter) {
  if (m_controls.isEmpty()) {
    m_controls.setDefaultStyleSheet("body, p, td, h3 { color: #f0f0f0; } td { padding-right: 12px; }");
    QFont font = painter.font();
    if (font.pointSizeF() > 0.0) font.setPointSizeF(font.pointSizeF() * 0.9);
    m_controls.setDefaultFont(font);
    m_controls.setHtml(controlsHtml(false));
  }
  constexpr double kMargin = 10.0;
  m_controls.setTextWidth(std::max(120.0, std::min(560.0, width() - 4.0 * kMargin)));
  const QRectF box(kMargin, kMargin, m_controls.idealWidth() + 2.0 * kMargin, m_controls.size().height() + kMargin);
  painter.save();
  painter.fillRect(box, QColor(0, 0, 0, 190));
  painter.translate(box.topLeft() + QPointF(kMargin, kMargin / 2.0));
  painter.setClipRect(QRectF(QPointF(0, 0), box.size()));
  m_controls.drawContents(&painter);
  painter.restore();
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

// ---- mouse and keys: to the tools ----------------------------------------------

void ViewportWidget::mousePressEvent(QMouseEvent* event) {
  setFocus(Qt::MouseFocusReason);
  if (m_tool) {  // another button during an interaction
    m_tool->mousePressed(*event);
    return;
  }
  if (m_cameraTool->begin(*event) || event->button() != Qt::LeftButton) return;
  const QPointF pos = event->position();
  if (const auto g = gizmo())
    if (const auto part = g->partAt(pos)) {
      if (*part == GizmoPart::Centre && (event->modifiers() & Qt::ShiftModifier))
        m_scaleTool->beginWithButton(pos);
      else
        m_gizmoTool->begin(pos, *part);
      return;
    }
  m_selectTool->begin(pos, event->modifiers());
}

void ViewportWidget::mouseMoveEvent(QMouseEvent* event) {
  if (m_tool)
    m_tool->mouseMoved(*event);
  else
    m_gizmoTool->hover(event->position());
}

void ViewportWidget::mouseReleaseEvent(QMouseEvent* event) {
  if (m_tool) m_tool->mouseReleased(*event);
}

void ViewportWidget::wheelEvent(QWheelEvent* event) { m_cameraTool->wheel(*event); }

void ViewportWidget::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Question) {
    setControlsShown(!m_controlsShown);
    return;
  }
  if (!m_scene) return QWidget::keyPressEvent(event);
  switch (event->key()) {
    case Qt::Key_F:
      m_cameraTool->frameSelection();
      return;
    case Qt::Key_Home:
      m_cameraTool->frameScene();
      return;
    case Qt::Key_S:
      if (!m_tool && !m_selection.empty()) m_scaleTool->beginFromKey(mapFromGlobal(QCursor::pos()));
      return;
    case Qt::Key_Escape:
      if (m_tool)
        m_tool->cancel();
      else
        m_controlsShown = false;
      update();
      return;
    case Qt::Key_Delete:
    case Qt::Key_Backspace:
      if (!m_tool && !m_selection.empty()) Q_EMIT deleteRequested();
      return;
    default:
      QWidget::keyPressEvent(event);
  }
}

}  // namespace hgrid::studio
