// The property panel dock (Blender's properties, appleseed.studio's entity
// editor): with objects selected the object page (object_page.h: name,
// transform, material, a missing mesh's file), with nothing selected the
// scene page (scene_page.h: the structure and its settings, the render
// options, the camera's field of view). Nothing here changes the scene:
// every edit is an intent signal that the main window turns into an undo
// command. NumberField refuses NaN, infinite and out-of-range values in the
// field, so they are never posted.
#pragma once

#include <QDockWidget>

#include "object_page.h"
#include "render/progressive_renderer.h"
#include "scene/scene.h"
#include "studio_types.h"

class QStackedWidget;

namespace hgrid::studio {

class ScenePage;

class PropertyPanel : public QDockWidget {
  Q_OBJECT

 public:
  explicit PropertyPanel(QWidget* parent = nullptr);

  // What to show; call refresh() after the scene or the options change.
  void setScene(const Scene* scene, const RenderOptions* options);
  void setSelection(const ObjectIds& ids);
  void refresh();

  ObjectPage* objectPage() const { return m_objectPage; }
  ScenePage* scenePage() const { return m_scenePage; }
  // For tests: the fields of either page by name ("translation.x",
  // "rotation.y", "scale.z", "name", "fov", "rebuildThreshold", ...).
  QWidget* field(const QString& name) const;

 Q_SIGNALS:
  void transformsRequested(const hgrid::studio::ObjectTransforms& transforms, quint64 interaction);
  void renameRequested(hgrid::SceneObjectId id, const QString& name);
  void materialRequested(std::uint32_t index, const hgrid::Material& material, quint64 interaction);
  void settingsRequested(const hgrid::SceneSettings& settings);
  void renderOptionsRequested(const hgrid::RenderOptions& options, quint64 interaction);
  void fieldOfViewRequested(float degrees, quint64 interaction);
  void refused(const QString& message);

 private:
  QStackedWidget* m_pages = nullptr;
  ObjectPage* m_objectPage = nullptr;
  ScenePage* m_scenePage = nullptr;
};

}  // namespace hgrid::studio
