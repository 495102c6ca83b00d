// The viewport's overlays of the grid (design.md, "What the user does"):
// the physical bounding box solid and the logical one dashed, the occupied
// voxels of each hierarchical-grid level in its own colour (all levels or
// one), and the cells that hold the selected object. They come from the
// frame's GridOverlay and are projected with the camera the frame was traced
// with, so they stay glued to the image while the camera moves.
//
// A level can hold tens of thousands of occupied cells: neighbouring cells
// share their edges, so each level's edges are merged into a set of unique
// grid-aligned segments once per frame and image size (a dense block of n
// cells has about 3n edges, not 12n), and projected once; painting is then
// one drawLines per level.
#pragma once

#include <QColor>
#include <QLineF>
#include <QRectF>
#include <QVector>

#include <memory>

#include "render/frame.h"

class QPainter;

namespace hgrid::studio {

struct OverlayOptions {
  bool physicalBox = true;
  bool logicalBox = true;
  bool voxels = false;
  int voxelLevel = -1;  // -1: every level
  bool selectedCells = true;
  bool costHeatMap = false;  // the renderer's cost mode, with its legend

  bool operator==(const OverlayOptions&) const = default;
};

// The colour of hierarchical-grid level `level` (0 = leaves).
QColor levelColour(int level);

class OverlayPainter {
 public:
  // Paints the overlays of `frame` into `target`, the rectangle the frame's
  // image is drawn in. Caches the projected segments between calls.
  void paint(QPainter& painter, const Frame& frame, const QRectF& target, const OverlayOptions& options);

  // Milliseconds the last paint() took, projection included.
  double lastPaintMs() const { return m_lastPaintMs; }
  // Unique segments of the cached voxel levels (for the tests and the status).
  std::size_t voxelSegmentCount() const;

 private:
  struct Cache {
    std::uint64_t frame = 0;
    QRectF target;
    OverlayOptions options;
    QVector<QLineF> physical, logical, selected;
    std::vector<QVector<QLineF>> levels;  // per overlay level
    std::vector<int> levelNumbers;
  };
  void rebuild(const Frame& frame, const QRectF& target, const OverlayOptions& options);

  Cache m_cache;
  bool m_valid = false;
  double m_lastPaintMs = 0.0;
};

// The 12 edges of a box projected with `camera` into `target` (an image of
// imageWidth x imageHeight pixels drawn there); edges crossing the eye's
// plane are clipped to the part in front.
void appendBoxEdges(QVector<QLineF>& out, const Aabb& box, const Camera& camera, int imageWidth, int imageHeight,
                    const QRectF& target);

}  // namespace hgrid::studio
