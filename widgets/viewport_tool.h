// The viewport's mouse interactions as tools, after Tiled's AbstractTool: a
// small interface of mouse and key handling, one subclass per interaction
// (select_tool.h: click to select, drag to move; gizmo_tool.h: a drag on
// the gizmo; scale_tool.h: S or Shift + drag on the gizmo's centre;
// camera_tool.h: orbit, pan, dolly). The viewport paints and dispatches: an
// idle press goes to the tool whose interaction it starts, which makes
// itself the active tool; while one is active every mouse event goes to it,
// until it ends its interaction. A tool reads the viewport's scene,
// selection and frame and asks for the viewport's intents through
// ViewportToolHost, the little of the viewport a tool needs (the widget
// implements it, so the tools do not know the widget); it never changes the
// scene.
#pragma once

#include <QPoint>
#include <QPointF>
#include <QRectF>
#include <QSize>

#include <cstdint>
#include <optional>

#include "scene/scene.h"
#include "studio_types.h"
#include "translate_gizmo.h"

class QMouseEvent;

namespace hgrid::edit {
struct Pick;
}

namespace hgrid::studio {

class ViewportTool;

// What a tool reads of the viewport and asks of it.
class ViewportToolHost {
 public:
  virtual const Scene* scene() const = 0;
  virtual const ObjectIds& selection() const = 0;
  virtual const Camera& viewCamera() const = 0;  // the frame's, else the scene's
  virtual QSize imageSize() const = 0;           // the frame's image, empty before the first
  virtual QRectF imageRect() const = 0;          // where the image is painted
  virtual std::optional<QPoint> renderPixelAt(const QPointF& widgetPos) const = 0;
  virtual std::optional<glm::vec3> selectionCentre() const = 0;
  virtual std::optional<TranslateGizmo> gizmo() const = 0;  // on the selection, when it is in view
  virtual int viewHeight() const = 0;                       // the widget's, in widget pixels
  // Asks the session which object a pixel shows; false when there is no
  // pick function (nothing is asked then).
  virtual bool pick(edit::Pick request) const = 0;
  // Sets the viewport's selection and asks for it (selectionRequested).
  virtual void requestSelection(const ObjectIds& ids) = 0;
  virtual void requestCamera(const Camera& camera) = 0;  // cameraChanged
  virtual void requestTransforms(const ObjectTransforms& transforms, std::uint64_t interaction) = 0;
  // The tool whose interaction is under way; none when idle.
  virtual ViewportTool* activeTool() const = 0;
  virtual void setActiveTool(ViewportTool* tool) = 0;
  virtual void repaintView() = 0;  // schedules a repaint

 protected:
  ~ViewportToolHost() = default;
};

class ViewportTool {
 public:
  explicit ViewportTool(ViewportToolHost& host) : m_host(host) {}
  virtual ~ViewportTool() = default;
  ViewportTool(const ViewportTool&) = delete;
  ViewportTool& operator=(const ViewportTool&) = delete;

  // While the tool is active: another button pressed, the mouse moved (with
  // no button held when a release went elsewhere, a dialog's say), a button
  // released.
  virtual void mousePressed(QMouseEvent& event) = 0;
  virtual void mouseMoved(QMouseEvent& event) = 0;
  virtual void mouseReleased(QMouseEvent& event) = 0;
  // Esc: what the interaction changed goes back, and it ends.
  virtual void cancel() = 0;
  // The viewport lost the keyboard focus (by default as Esc).
  virtual void focusLost() { cancel(); }
  // The scene was replaced: whatever was going on is dropped, not undone.
  virtual void reset() {}

  bool isActive() const;

 protected:
  ViewportToolHost& host() const { return m_host; }
  void activate() { m_host.setActiveTool(this); }
  void deactivate();
  bool viewportIdle() const { return m_host.activeTool() == nullptr; }  // no tool is active

  // The viewport's state, read only.
  const Scene* scene() const { return m_host.scene(); }
  const ObjectIds& selection() const { return m_host.selection(); }
  bool isSelected(SceneObjectId id) const;
  const Camera& viewCamera() const { return m_host.viewCamera(); }
  int imageWidth() const { return m_host.imageSize().width(); }  // 0 before the first frame
  int imageHeight() const { return m_host.imageSize().height(); }
  QRectF imageRect() const { return m_host.imageRect(); }
  std::optional<glm::vec3> selectionCentre() const { return m_host.selectionCentre(); }
  std::optional<TranslateGizmo> gizmo() const { return m_host.gizmo(); }
  bool pick(edit::Pick request) const;
  void requestSelection(const ObjectIds& ids) { m_host.requestSelection(ids); }

 private:
  ViewportToolHost& m_host;
};

// A drag of the selection's transforms: what they were when it began, and
// the interaction every transformsRequested of the drag carries (one undo
// step).
class ObjectDragTool : public ViewportTool {
 public:
  using ViewportTool::ViewportTool;

  void cancel() override { cancelDrag(); }
  void reset() override;

 protected:
  // Takes the selection's transforms and a fresh interaction; false when
  // nothing is selected (nothing begins then).
  bool beginDrag();
  bool dragging() const { return !m_start.empty(); }
  const ObjectTransforms& start() const { return m_start; }
  glm::vec3 startCentre() const;
  // Asks for the start's transforms moved by the widget move `total` in the
  // plane parallel to the image at `depth` along the view axis.
  void dragInPlane(const QPointF& total, float depth);
  void request(const ObjectTransforms& transforms);
  // Ends the drag, keeping where it got to; the tool is no longer active.
  void finishDrag();
  // Asks for the start's transforms again (the merged step is then obsolete
  // and goes), then finishes.
  void cancelDrag();

 private:
  ObjectTransforms m_start;
  std::uint64_t m_interaction = 0;
};

}  // namespace hgrid::studio
