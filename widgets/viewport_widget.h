// The studio's central widget: paints the latest Frame of the render session
// scaled to the widget, with the grid overlays, the selection's bounds and
// the translate gizmo on top, and turns the mouse and keys into intents
// (design.md, "Data flow"): a camera move, a selection, transforms of the
// selection, a delete. It never touches the session or the document: it
// reads the document's scene and emits signals the main window routes.
//
// Mouse (Help > Controls): left click picks (through the session's pick
// request) and selects, Ctrl/Shift-click adds or removes; a left drag on an
// object moves the selection in the plane through the picked point parallel
// to the image (the paper's Fig. 6), on a gizmo handle along its axis, on
// the gizmo's centre with Shift it scales; middle drag (or Alt + left)
// orbits about the target, Shift + middle (or Alt + middle) pans, the wheel
// (or Alt + right drag) dollies. Keys: F frames the selection, Home the
// scene, S scales the selection with the mouse (click to keep, Esc or right
// click to cancel), Delete deletes it.
#pragma once

#include <QImage>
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

namespace hgrid::studio {

class ViewportWidget : public QWidget {
  Q_OBJECT

 public:
  // Asks the session which object a pixel of the frame shows; the request's
  // `done` must be called on the GUI thread.
  using PickFunction = std::function<void(edit::Pick request)>;

  explicit ViewportWidget(QWidget* parent = nullptr);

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
  QRectF imageRect() const;
  std::optional<QPoint> renderPixelAt(const QPointF& widgetPos) const;
  // Where the view ray through a widget position meets the plane through the
  // camera's target parallel to the image (where a dropped mesh goes);
  // nullopt off the image or before the first frame.
  std::optional<glm::vec3> pointAtTargetDepth(const QPointF& widgetPos) const;
  // The render size the widget asks for: its size in device pixels.
  QSize wantedRenderSize() const;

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
  enum class Mode { Idle, Pressed, MovePlane, MoveAxis, Scale, Orbit, Pan, Dolly };

  void onPicked(std::uint64_t press, std::optional<SceneObjectId> id);
  void beginObjectDrag(Mode mode, std::optional<GizmoPart> axis);
  void dragTo(const QPointF& pos);
  void cancelDrag();
  bool isObjectDrag() const;
  void finishDrag();
  void selectFromClick(std::optional<SceneObjectId> id, Qt::KeyboardModifiers modifiers);
  std::optional<glm::vec3> selectionCentre() const;
  std::optional<TranslateGizmo> gizmo() const;
  const Camera& viewCamera() const;  // the frame's, else the scene's
  void paintSelection(QPainter& painter, const QRectF& target) const;
  void paintCostLegend(QPainter& painter, const QRectF& target) const;
  bool isSelected(SceneObjectId id) const;

  const Scene* m_scene = nullptr;
  ObjectIds m_selection;
  PickFunction m_pick;
  std::shared_ptr<const Frame> m_frame;
  QImage m_image;
  OverlayOptions m_overlayOptions;
  OverlayPainter m_overlayPainter;
  QTimer m_resizeTimer;

  Mode m_mode = Mode::Idle;
  QPointF m_pressPos, m_lastPos, m_releasePos;
  Qt::KeyboardModifiers m_pressModifiers;
  std::uint64_t m_press = 0;                                // counts presses, so a late pick answer is recognised
  std::optional<std::optional<SceneObjectId>> m_pressPick;  // outer: answered
  bool m_clickWaiting = false;                              // released before the pick came back
  ObjectTransforms m_dragStart;
  std::optional<GizmoPart> m_dragAxis;
  std::optional<GizmoPart> m_hoverPart;
  float m_dragDepth = 1.0f;  // depth of the picked point along the view axis
  std::uint64_t m_interaction = 0;
};

}  // namespace hgrid::studio
