// The viewport's mouse interactions as tools, after Tiled's AbstractTool: a
// small interface of mouse and key handling, one subclass per interaction
// (select_tool.h: click to select, drag to move; gizmo_tool.h: a drag on
// the gizmo; scale_tool.h: S or Shift + drag on the gizmo's centre;
// camera_tool.h: orbit, pan, dolly). The viewport paints and dispatches: an
// idle press goes to the tool whose interaction it starts, which makes
// itself the active tool; while one is active every mouse event goes to it,
// until it ends its interaction. A tool reads the viewport's scene,
// selection and frame and emits the viewport's intent signals; it never
// changes the scene.
#pragma once

#include <QPointF>
#include <QRectF>

#include <optional>

#include "scene/scene.h"
#include "studio_types.h"
#include "translate_gizmo.h"

class QMouseEvent;

namespace hgrid::edit {
struct Pick;
}

namespace hgrid::studio {

class ViewportWidget;

class ViewportTool {
 public:
  explicit ViewportTool(ViewportWidget& viewport) : m_viewport(viewport) {}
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
  ViewportWidget& viewport() const { return m_viewport; }
  void activate();
  void deactivate();
  bool viewportIdle() const;  // no tool is active

  // The viewport's state, read only.
  const Scene* scene() const;
  const ObjectIds& selection() const;
  bool isSelected(SceneObjectId id) const;
  const Camera& viewCamera() const;  // the frame's, else the scene's
  int imageWidth() const;            // the frame's image, 0 before the first
  int imageHeight() const;
  QRectF imageRect() const;
  std::optional<glm::vec3> selectionCentre() const;
  std::optional<TranslateGizmo> gizmo() const;  // on the selection, when it is in view
  // Asks the session which object a pixel shows; false when the viewport
  // has no pick function (nothing is asked then).
  bool pick(edit::Pick request) const;
  // Sets the viewport's selection and asks for it (selectionRequested).
  void requestSelection(const ObjectIds& ids);

 private:
  ViewportWidget& m_viewport;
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
