// The translate gizmo drawn on the selection (three axis handles and a
// centre square, QPainter only): where its handles land on the screen, which
// one the mouse is on, and how far along its axis a mouse move takes the
// selection. Built from the camera the frame was traced with, so the handles
// sit on the image.
#pragma once

#include <QPointF>
#include <QRectF>

#include <array>
#include <optional>

#include "render/pinhole_camera.h"

class QPainter;

namespace hgrid::studio {

enum class GizmoPart { AxisX, AxisY, AxisZ, Centre };

class TranslateGizmo {
 public:
  // `centre` in world space; the camera's image (width x height) drawn into `target`.
  TranslateGizmo(const Camera& camera, int width, int height, const QRectF& target, const glm::vec3& centre);

  bool visible() const { return m_visible; }
  std::optional<GizmoPart> partAt(const QPointF& widgetPos) const;
  // The world translation along the part's axis for a mouse move of `delta`
  // widget pixels (the projection of the move onto the projected axis).
  glm::vec3 axisMove(GizmoPart axis, const QPointF& delta) const;
  void paint(QPainter& painter, std::optional<GizmoPart> highlighted) const;

  static glm::vec3 axisOf(GizmoPart part);

 private:
  bool m_visible = false;
  QPointF m_centre;
  std::array<QPointF, 3> m_tips{};
  float m_length = 0.0f;  // world length of a handle
};

}  // namespace hgrid::studio
