// The property panel's page for the selected objects (property_panel.h):
// name, translation, rotation (degrees, XYZ Euler), scale and the material
// the objects use (colour button and sliders for diffuse, specular, mirror),
// and a note naming the file of a mesh instance whose mesh is missing.
// Several selected objects edit together: a field shows a value when they
// agree, "mixed" when they do not, and an edit sets that one component on
// each. Every edit is an intent signal.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "property_page.h"
#include "scene/scene.h"
#include "studio_types.h"

class QFormLayout;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;

namespace hgrid::studio {

class NumberField;

class ObjectPage : public PropertyPage {
  Q_OBJECT

 public:
  explicit ObjectPage(QWidget* parent = nullptr);

  // What to show; refresh() after the scene changes.
  void setScene(const Scene* scene) { m_scene = scene; }
  void setSelection(const ObjectIds& ids) { m_selection = ids; }
  // The selected objects that are in the scene: none, and the panel shows the scene page.
  std::vector<const SceneObject*> selectedObjects() const;

 Q_SIGNALS:
  void transformsRequested(const hgrid::studio::ObjectTransforms& transforms, quint64 interaction);
  void renameRequested(hgrid::SceneObjectId id, const QString& name);
  void materialRequested(std::uint32_t index, const hgrid::Material& material, quint64 interaction);

 protected:
  void refreshFields() override;

 private:
  enum class Vector { Translation, Rotation, Scale };
  void addTransformFields(QFormLayout* form);
  QWidget* makeMaterialBox();
  QSlider* addSlider(const QString& name);
  void editVector(Vector vector, int axis, double value, quint64 interaction);
  void editMaterial(const std::function<void(Material&)>& change, quint64 interaction);
  glm::vec3 shownAngles(const SceneObject& object) const;  // the rotation's fields
  std::optional<std::uint32_t> sharedMaterial() const;

  const Scene* m_scene = nullptr;
  ObjectIds m_selection;
  std::map<SceneObjectId, std::pair<glm::quat, glm::vec3>> m_typedAngles;  // rotation -> the degrees typed for it

  QLabel* m_header = nullptr;
  QLabel* m_missingMesh = nullptr;  // the selection's missing mesh files, hidden when none
  QLineEdit* m_name = nullptr;
  std::array<std::array<NumberField*, 3>, 3> m_vectors{};  // [Vector][axis]
  QLabel* m_materialLabel = nullptr;
  QPushButton* m_colour = nullptr;
  QSlider* m_diffuse = nullptr;
  QSlider* m_specular = nullptr;
  QSlider* m_mirror = nullptr;
  quint64 m_sliderInteraction = 0;
};

// Rotation as XYZ Euler angles in degrees, and back (the page's convention).
glm::vec3 eulerDegrees(const glm::quat& rotation);
glm::quat fromEulerDegrees(const glm::vec3& degrees);

}  // namespace hgrid::studio
