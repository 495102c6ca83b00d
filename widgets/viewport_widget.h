// The studio's central widget: paints the latest Frame of the render session
// scaled to the widget, with the grid overlays, the selection's bounds and
// the translate gizmo on top, and dispatches the mouse and keys to the tools
// that turn them into intents (design.md, "Data flow"): a camera move, a
// selection, transforms of the selection, a delete. It never touches the
// session or the document: it reads the document's scene and emits signals
// the main window routes.
//
// The interactions are tools (viewport_tool.h), which see the widget only as
// their ViewportToolHost: a left press on the gizmo goes to the gizmo tool
// (gizmo_tool.h), or with Shift on its centre to the scale tool
// (scale_tool.h, which S starts too); elsewhere to the select tool
// (select_tool.h); a middle press, or Alt with any button, to the camera
// tool (camera_tool.h). Keys: F frames the selection, Home the scene, S
// scales, Delete deletes the selection, Esc cancels a drag, ? shows or hides
// the controls (viewport_controls.h) over the image. Help > Controls lists
// them all.
#pragma once

#include <QImage>
#include <QTextDocument>
#include <QTimer>
#include <QWidget>

#include <functional>
#include <memory>
#include <optional>

#include "overlay_painter.h"
#include "render/frame.h"
#include "render/session_edit.h"
#include "studio_types.h"
#include "translate_gizmo.h"
#include "viewport_tool.h"

namespace hgrid::studio {

class CameraTool;
class GizmoTool;
class ScaleTool;
class SelectTool;

class ViewportWidget : public QWidget, private ViewportToolHost {
  Q_OBJECT

 public:
  // Asks the session which object a pixel of the frame shows; the request's
  // `done` must be called on the GUI thread.
  using PickFunction = std::function<void(edit::Pick request)>;

  explicit ViewportWidget(QWidget* parent = nullptr);
  ~ViewportWidget() override;

  void setScene(const Scene* scene);  // the document's; read only, must outlive the widget's use
  void setSelection(const ObjectIds& ids);
  void setPickFunction(PickFunction pick) { m_pick = std::move(pick); }
  void showFrame(std::shared_ptr<const Frame> frame);
  const std::shared_ptr<const Frame>& frame() const { return m_frame; }

  void setOverlayOptions(const OverlayOptions& options);
  const OverlayOptions& overlayOptions() const { return m_overlayOptions; }
  const OverlayPainter& overlayPainter() const { return m_overlayPainter; }

  // Where the frame's image is painted (letterboxed into the widget), and the
  // render pixel under a widget position.
  QRectF imageRect() const override;
  std::optional<QPoint> renderPixelAt(const QPointF& widgetPos) const override;
  // Where the view ray through a widget position meets the plane through the
  // camera's target parallel to the image (where a dropped mesh goes);
  // nullopt off the image or before the first frame.
  std::optional<glm::vec3> pointAtTargetDepth(const QPointF& widgetPos) const;
  // The render size the widget asks for: its size in device pixels.
  QSize wantedRenderSize() const;

  // The controls drawn over the image (? shows and hides them).
  bool controlsShown() const { return m_controlsShown; }
  void setControlsShown(bool shown);

  QSize sizeHint() const override { return {800, 600}; }

 Q_SIGNALS:
  void renderSizeWanted(QSize size);  // debounced after a resize
  void cameraChanged(const hgrid::Camera& camera);
  void selectionRequested(const hgrid::studio::ObjectIds& ids);
  // One drag's transforms; every call of one drag carries the same interaction.
  void transformsRequested(const hgrid::studio::ObjectTransforms& transforms, quint64 interaction);
  void deleteRequested();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void focusOutEvent(QFocusEvent* event) override;

 private:
  // ViewportToolHost: what the tools read and ask.
  const Scene* scene() const override { return m_scene; }
  const ObjectIds& selection() const override { return m_selection; }
  const Camera& viewCamera() const override;
  QSize imageSize() const override { return m_image.size(); }
  std::optional<glm::vec3> selectionCentre() const override;
  std::optional<TranslateGizmo> gizmo() const override;
  int viewHeight() const override { return height(); }
  bool pick(edit::Pick request) const override;
  void requestSelection(const ObjectIds& ids) override;
  void requestCamera(const Camera& camera) override { Q_EMIT cameraChanged(camera); }
  void requestTransforms(const ObjectTransforms& transforms, std::uint64_t interaction) override {
    Q_EMIT transformsRequested(transforms, interaction);
  }
  ViewportTool* activeTool() const override { return m_tool; }
  void setActiveTool(ViewportTool* tool) override { m_tool = tool; }
  void repaintView() override { update(); }

  void paintSelection(QPainter& painter, const QRectF& target) const;
  void paintCostLegend(QPainter& painter, const QRectF& target) const;
  void paintControls(QPainter& painter);

  const Scene* m_scene = nullptr;
  ObjectIds m_selection;
  PickFunction m_pick;
  std::shared_ptr<const Frame> m_frame;
  QImage m_image;
  OverlayOptions m_overlayOptions;
  OverlayPainter m_overlayPainter;
  QTimer m_resizeTimer;
  bool m_controlsShown = false;
  QTextDocument m_controls;  // controlsHtml(false), laid out when first shown

  std::unique_ptr<SelectTool> m_selectTool;
  std::unique_ptr<GizmoTool> m_gizmoTool;
  std::unique_ptr<ScaleTool> m_scaleTool;
  std::unique_ptr<CameraTool> m_cameraTool;
  ViewportTool* m_tool = nullptr;  // the one whose interaction is under way; none when idle
};

}  // namespace hgrid::studio
