#include "translate_gizmo.h"

#include <QPainter>
#include <QPen>

#include <algorithm>
#include <cmath>

namespace hgrid::studio {

namespace {
constexpr double kHandlePixels = 80.0;  // on-screen length of a handle
constexpr double kGrabPixels = 7.0;     // how near the mouse must be
constexpr double kCentrePixels = 7.0;   // half the centre square

double distanceToSegment(const QPointF& p, const QPointF& a, const QPointF& b) {
  const QPointF ab = b - a;
  const double len2 = QPointF::dotProduct(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(QPointF::dotProduct(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  const QPointF d = p - (a + t * ab);
  return std::hypot(d.x(), d.y());
}

const std::array<QColor, 3> kAxisColours{QColor(235, 60, 60), QColor(80, 210, 80), QColor(70, 120, 255)};
}  // namespace

glm::vec3 TranslateGizmo::axisOf(GizmoPart part) {
  switch (part) {
    case GizmoPart::AxisX:
      return {1, 0, 0};
    case GizmoPart::AxisY:
      return {0, 1, 0};
    case GizmoPart::AxisZ:
      return {0, 0, 1};
    case GizmoPart::Centre:
      break;
  }
  return {0, 0, 0};
}

TranslateGizmo::TranslateGizmo(const Camera& camera, int width, int height, const QRectF& target,
                               const glm::vec3& centre) {
  const PinholeCamera pinhole(camera, width, height);
  const auto c = pinhole.project(centre);
  if (!c || width <= 0) return;
  const double scale = target.width() / width;
  const auto toWidget = [&](const PinholeCamera::Projected& p) {
    return QPointF(target.left() + p.x * scale, target.top() + p.y * scale);
  };
  m_centre = toWidget(*c);
  m_length = float(kHandlePixels / scale) * pinhole.worldPerPixel(c->depth);
  for (int axis = 0; axis < 3; ++axis) {
    const auto tip = pinhole.project(centre + axisOf(GizmoPart(axis)) * m_length);
    m_tips[std::size_t(axis)] = tip ? toWidget(*tip) : m_centre;
  }
  m_visible = true;
}

std::optional<GizmoPart> TranslateGizmo::partAt(const QPointF& p) const {
  if (!m_visible) return std::nullopt;
  if (std::abs(p.x() - m_centre.x()) <= kCentrePixels && std::abs(p.y() - m_centre.y()) <= kCentrePixels)
    return GizmoPart::Centre;
  std::optional<GizmoPart> best;
  double bestDistance = kGrabPixels;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = distanceToSegment(p, m_centre, m_tips[std::size_t(axis)]);
    if (d <= bestDistance) {
      bestDistance = d;
      best = GizmoPart(axis);
    }
  }
  return best;
}

glm::vec3 TranslateGizmo::axisMove(GizmoPart axis, const QPointF& delta) const {
  if (axis == GizmoPart::Centre) return glm::vec3(0.0f);
  const QPointF v = m_tips[std::size_t(axis)] - m_centre;
  const double len2 = QPointF::dotProduct(v, v);
  if (len2 < 1.0) return glm::vec3(0.0f);  // the axis points at the eye: no sensible move
  const double along = QPointF::dotProduct(delta, v) / len2;
  return axisOf(axis) * float(along) * m_length;
}

void TranslateGizmo::paint(QPainter& painter, std::optional<GizmoPart> highlighted) const {
  if (!m_visible) return;
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing, true);
  for (int axis = 0; axis < 3; ++axis) {
    const bool hot = highlighted == GizmoPart(axis);
    QColor colour = hot ? QColor(255, 255, 120) : kAxisColours[std::size_t(axis)];
    painter.setPen(QPen(colour, hot ? 4.0 : 3.0));
    painter.drawLine(m_centre, m_tips[std::size_t(axis)]);
    painter.setBrush(colour);
    painter.drawEllipse(m_tips[std::size_t(axis)], 4.5, 4.5);
  }
  const bool hot = highlighted == GizmoPart::Centre;
  painter.setPen(QPen(hot ? QColor(255, 255, 120) : QColor(240, 240, 240), 2.0));
  painter.setBrush(Qt::NoBrush);
  painter.drawRect(
      QRectF(m_centre - QPointF(kCentrePixels, kCentrePixels), m_centre + QPointF(kCentrePixels, kCentrePixels)));
  painter.restore();
}

}  // namespace hgrid::studio
