// The property panel dock (Blender's properties, appleseed.studio's entity
// editor). With objects selected: name, translation, rotation (degrees,
// XYZ Euler), scale and the material the objects use (colour button and
// sliders for diffuse, specular, mirror), and a note naming the file of a
// mesh instance whose mesh is missing; several selected objects edit
// together (a field shows a value when they agree, "mixed" when they do not,
// and an edit sets that one component on each). With nothing selected: the
// structure (switched live) and its resolution, levels, branching and rebuild
// threshold; render samples, depth and mode; the camera's field of view.
// Nothing here changes the scene: every edit is an intent signal that the
// main window turns into an undo command. NumberField refuses NaN, infinite
// and out-of-range values in the field, so they are never posted.
#pragma once

#include <QDockWidget>

#include <array>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "render/progressive_renderer.h"
#include "scene/scene.h"
#include "studio_types.h"

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;
class QSpinBox;
class QStackedWidget;

namespace hgrid::studio {

class NumberField;

class PropertyPanel : public QDockWidget {
  Q_OBJECT

 public:
  explicit PropertyPanel(QWidget* parent = nullptr);

  // What to show; call refresh() after the scene or the options change.
  void setScene(const Scene* scene, const RenderOptions* options);
  void setSelection(const ObjectIds& ids);
  void refresh();

  // For tests: the fields by name ("translation.x", "rotation.y", "scale.z",
  // "name", "fov", "rebuildThreshold", ...).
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
  enum class Vector { Translation, Rotation, Scale };
  QWidget* makeObjectPage();
  QWidget* makeScenePage();
  NumberField* addField(const QString& name, double lo, double hi, double step);
  QSpinBox* addSpin(const QString& name, int lo, int hi, const QString& special = {});
  // A list of (label, integer value) choices; set(value) when one is chosen.
  QComboBox* addChoice(const QString& name, const std::vector<std::pair<QString, int>>& items,
                       std::function<void(int)> set);
  QSlider* addSlider(const QString& name);
  void refreshObjects();
  void refreshScene();
  void editVector(Vector vector, int axis, double value, quint64 interaction);
  void editMaterial(const std::function<void(Material&)>& change, quint64 interaction);
  void editSettings(const std::function<void(SceneSettings&)>& change);
  void editRender(const std::function<void(RenderOptions&)>& change, quint64 interaction);
  std::vector<const SceneObject*> selectedObjects() const;
  glm::vec3 shownAngles(const SceneObject& object) const;  // the rotation's fields
  std::optional<std::uint32_t> sharedMaterial() const;

  const Scene* m_scene = nullptr;
  const RenderOptions* m_options = nullptr;
  ObjectIds m_selection;
  bool m_refreshing = false;
  std::map<QString, QWidget*> m_fields;
  std::map<SceneObjectId, std::pair<glm::quat, glm::vec3>> m_typedAngles;  // rotation -> the degrees typed for it

  QStackedWidget* m_pages = nullptr;
  QLabel* m_objectHeader = nullptr;
  QLabel* m_missingMesh = nullptr;  // the selection's missing mesh files, hidden when none
  QLineEdit* m_name = nullptr;
  std::array<std::array<NumberField*, 3>, 3> m_vectors{};  // [Vector][axis]
  QLabel* m_materialLabel = nullptr;
  QPushButton* m_colour = nullptr;
  QSlider* m_diffuse = nullptr;
  QSlider* m_specular = nullptr;
  QSlider* m_mirror = nullptr;
  quint64 m_sliderInteraction = 0;

  QComboBox* m_accel = nullptr;
  QSpinBox* m_resolution = nullptr;
  QSpinBox* m_levels = nullptr;
  QComboBox* m_branching = nullptr;
  QComboBox* m_cellsPerAxis = nullptr;
  NumberField* m_rebuildThreshold = nullptr;
  QSpinBox* m_spp = nullptr;
  QSpinBox* m_depth = nullptr;
  QComboBox* m_mode = nullptr;
  NumberField* m_fov = nullptr;
};

// Rotation as XYZ Euler angles in degrees, and back (the panel's convention).
glm::vec3 eulerDegrees(const glm::quat& rotation);
glm::quat fromEulerDegrees(const glm::vec3& degrees);

}  // namespace hgrid::studio
