#include "overlay_painter.h"

#include <QElapsedTimer>
#include <QPainter>

#include <array>
#include <cmath>
#include <optional>
#include <unordered_set>

#include "render/pinhole_camera.h"

namespace hgrid::studio {

namespace {

// Maps world points through the frame's camera into the target rectangle.
class Projector {
 public:
  Projector(const Camera& camera, int width, int height, const QRectF& target)
      : m_camera(camera, width, height),
        m_target(target),
        m_sx(target.width() / width),
        m_sy(target.height() / height) {}

  // The segment a-b in front of the eye, projected; false when it is all behind.
  bool segment(glm::vec3 a, glm::vec3 b, QLineF& out) const {
    const float near = 1e-4f;
    const float da = glm::dot(a - m_camera.eye(), m_camera.forward());
    const float db = glm::dot(b - m_camera.eye(), m_camera.forward());
    if (da < near && db < near) return false;
    if (da < near) a += (b - a) * ((near - da) / (db - da));
    if (db < near) b += (a - b) * ((near - db) / (da - db));
    const auto pa = m_camera.project(a), pb = m_camera.project(b);
    if (!pa || !pb) return false;
    out = QLineF(map(*pa), map(*pb));
    return true;
  }

 private:
  QPointF map(const PinholeCamera::Projected& p) const {
    return {m_target.left() + double(p.x) * m_sx, m_target.top() + double(p.y) * m_sy};
  }
  PinholeCamera m_camera;
  QRectF m_target;
  double m_sx, m_sy;
};

constexpr std::array<std::array<int, 2>, 12> kBoxEdges{{{0, 1},
                                                        {2, 3},
                                                        {4, 5},
                                                        {6, 7},  // along x
                                                        {0, 2},
                                                        {1, 3},
                                                        {4, 6},
                                                        {5, 7},  // along y
                                                        {0, 4},
                                                        {1, 5},
                                                        {2, 6},
                                                        {3, 7}}};  // along z

glm::vec3 corner(const Aabb& box, int i) {
  return {(i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y, (i & 4) ? box.hi.z : box.lo.z};
}

void appendBox(QVector<QLineF>& out, const Aabb& box, const Projector& projector) {
  QLineF line;
  for (const auto& e : kBoxEdges)
    if (projector.segment(corner(box, e[0]), corner(box, e[1]), line)) out.push_back(line);
}

// The unique edges of a level's cells. Cells are grid-aligned boxes of one
// size, so a corner is an integer lattice point from the level's origin and an
// edge is (its lower corner, its axis): adjacent cells name their shared
// edges alike.
void appendMergedCells(QVector<QLineF>& out, const std::vector<Aabb>& cells, const Projector& projector) {
  if (cells.empty()) return;
  const glm::vec3 origin = cells.front().lo;
  const glm::vec3 size = glm::max(cells.front().extent(), glm::vec3(1e-30f));
  struct EdgeHash {
    std::size_t operator()(const std::array<std::int64_t, 4>& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (std::int64_t v : k) h = (h ^ std::uint64_t(v)) * 1099511628211ull;
      return std::size_t(h);
    }
  };
  std::unordered_set<std::array<std::int64_t, 4>, EdgeHash> seen;
  seen.reserve(cells.size() * 6);
  QLineF line;
  for (const Aabb& cell : cells) {
    const glm::vec3 lattice = glm::round((cell.lo - origin) / size);
    const std::int64_t i = std::int64_t(lattice.x), j = std::int64_t(lattice.y), k = std::int64_t(lattice.z);
    for (const auto& e : kBoxEdges) {
      const int a = e[0];
      const int axis = (e[1] - e[0]) == 1 ? 0 : (e[1] - e[0]) == 2 ? 1 : 2;
      const std::array<std::int64_t, 4> key{i + (a & 1), j + ((a >> 1) & 1), k + ((a >> 2) & 1), axis};
      if (!seen.insert(key).second) continue;
      if (projector.segment(corner(cell, e[0]), corner(cell, e[1]), line)) out.push_back(line);
    }
  }
}

QPen cosmetic(QColor colour, qreal width, Qt::PenStyle style = Qt::SolidLine) {
  QPen pen(colour, width, style);
  pen.setCosmetic(true);
  return pen;
}

}  // namespace

QColor levelColour(int level) {
  static const std::array<QColor, 8> kColours{QColor(80, 220, 255), QColor(255, 170, 40), QColor(120, 255, 120),
                                              QColor(255, 90, 200), QColor(255, 255, 90), QColor(160, 120, 255),
                                              QColor(255, 110, 90), QColor(200, 200, 200)};
  return kColours[std::size_t(level) % kColours.size()];
}

void appendBoxEdges(QVector<QLineF>& out, const Aabb& box, const Camera& camera, int imageWidth, int imageHeight,
                    const QRectF& target) {
  appendBox(out, box, Projector(camera, imageWidth, imageHeight, target));
}

std::size_t OverlayPainter::voxelSegmentCount() const {
  std::size_t n = 0;
  for (const auto& level : m_cache.levels) n += std::size_t(level.size());
  return n;
}

void OverlayPainter::rebuild(const Frame& frame, const QRectF& target, const OverlayOptions& options) {
  m_cache = Cache{frame.number, target, options, {}, {}, {}, {}, {}};
  const GridOverlay& overlay = *frame.overlay;
  const Projector projector(frame.camera, frame.image.width, frame.image.height, target);
  if (options.physicalBox) appendBox(m_cache.physical, overlay.physical, projector);
  if (options.logicalBox) appendBox(m_cache.logical, overlay.logical, projector);
  for (const GridOverlayLevel& level : overlay.levels) {
    if (options.selectedCells)
      for (const Aabb& cell : level.selectedCells) appendBox(m_cache.selected, cell, projector);
    if (!options.voxels || (options.voxelLevel >= 0 && options.voxelLevel != level.level)) continue;
    m_cache.levels.emplace_back();
    m_cache.levelNumbers.push_back(level.level);
    appendMergedCells(m_cache.levels.back(), level.occupiedCells, projector);
  }
  m_valid = true;
}

void OverlayPainter::paint(QPainter& painter, const Frame& frame, const QRectF& target, const OverlayOptions& options) {
  if (!frame.overlay || frame.image.width <= 0) return;
  QElapsedTimer timer;
  timer.start();
  if (!m_valid || m_cache.frame != frame.number || m_cache.target != target || !(m_cache.options == options))
    rebuild(frame, target, options);
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing, false);
  painter.setClipRect(target);
  for (std::size_t i = 0; i < m_cache.levels.size(); ++i) {
    QColor colour = levelColour(m_cache.levelNumbers[i]);
    colour.setAlpha(150);
    painter.setPen(cosmetic(colour, 1.0));
    painter.drawLines(m_cache.levels[i]);
  }
  painter.setPen(cosmetic(QColor(255, 60, 60), 2.0));
  painter.drawLines(m_cache.selected);
  painter.setPen(cosmetic(QColor(255, 255, 255), 2.0));
  painter.drawLines(m_cache.physical);
  painter.setPen(cosmetic(QColor(255, 230, 0), 2.0, Qt::DashLine));
  painter.drawLines(m_cache.logical);
  painter.restore();
  m_lastPaintMs = double(timer.nsecsElapsed()) / 1e6;
}

}  // namespace hgrid::studio
