#include "object_page.h"

#include <QColorDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QStringList>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "missing_mesh_marks.h"
#include "number_field.h"

namespace hgrid::studio {

namespace {

constexpr double kMaxCoordinate = 1e6;  // a translation beyond this is an absurd value for a scene
constexpr double kMinScale = 1e-6, kMaxScale = 1e6;
constexpr int kSliderSteps = 1000;

// The value all of `values` share, or none.
std::optional<double> common(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  for (double v : values)
    if (std::abs(v - values.front()) > 1e-6 * std::max(1.0, std::abs(v))) return std::nullopt;
  return values.front();
}

QColor toQColor(const glm::vec3& c) {
  return QColor::fromRgbF(std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f), std::clamp(c.z, 0.0f, 1.0f));
}

QString colourStyle(const glm::vec3& c) {
  return QString("QPushButton { background-color: %1; min-height: 20px; }").arg(toQColor(c).name());
}

}  // namespace

glm::vec3 eulerDegrees(const glm::quat& rotation) { return glm::degrees(glm::eulerAngles(rotation)); }

glm::quat fromEulerDegrees(const glm::vec3& degrees) { return glm::quat(glm::radians(degrees)); }

ObjectPage::ObjectPage(QWidget* parent) : PropertyPage(parent) {
  auto* layout = new QVBoxLayout(this);
  m_header = new QLabel(this);
  layout->addWidget(m_header);
  m_missingMesh = new QLabel(this);
  addNamed("missingMesh", m_missingMesh);
  m_missingMesh->setWordWrap(true);
  m_missingMesh->setTextInteractionFlags(Qt::TextSelectableByMouse);  // the path can be copied
  m_missingMesh->setStyleSheet("color: #c07000;");
  layout->addWidget(m_missingMesh);

  auto* form = new QFormLayout;
  m_name = new QLineEdit(this);
  addNamed("name", m_name);
  connect(m_name, &QLineEdit::editingFinished, this, [this] {
    if (refreshing() || m_selection.size() != 1 || !m_name->isModified()) return;
    m_name->setModified(false);
    Q_EMIT renameRequested(m_selection.front(), m_name->text());
  });
  form->addRow(tr("Name"), m_name);
  addTransformFields(form);
  layout->addLayout(form);
  layout->addWidget(makeMaterialBox());
  layout->addStretch();
}

void ObjectPage::addTransformFields(QFormLayout* form) {
  const std::array<QString, 3> vectorNames{"translation", "rotation", "scale"};
  const std::array<QString, 3> vectorLabels{tr("Translation"), tr("Rotation (°)"), tr("Scale")};
  const std::array<std::array<double, 3>, 3> ranges{
      {{-kMaxCoordinate, kMaxCoordinate, 0.1}, {-360.0, 360.0, 5.0}, {kMinScale, kMaxScale, 0.1}}};
  const std::array<QString, 3> axes{"x", "y", "z"};
  for (int v = 0; v < 3; ++v) {
    auto* row = new QHBoxLayout;
    for (int a = 0; a < 3; ++a) {
      NumberField* f = addField(vectorNames[std::size_t(v)] + "." + axes[std::size_t(a)], ranges[std::size_t(v)][0],
                                ranges[std::size_t(v)][1], ranges[std::size_t(v)][2]);
      m_vectors[std::size_t(v)][std::size_t(a)] = f;
      connect(f, &NumberField::valueEdited, this,
              [this, v, a](double value, quint64 interaction) { editVector(Vector(v), a, value, interaction); });
      row->addWidget(f);
    }
    form->addRow(vectorLabels[std::size_t(v)], row);
  }
}

QWidget* ObjectPage::makeMaterialBox() {
  auto* material = new QGroupBox(tr("Material"), this);
  auto* materialForm = new QFormLayout(material);
  m_materialLabel = new QLabel(material);
  m_materialLabel->setWordWrap(true);
  materialForm->addRow(m_materialLabel);
  m_colour = new QPushButton(material);
  addNamed("colour", m_colour);
  connect(m_colour, &QPushButton::clicked, this, [this] {
    const auto index = sharedMaterial();
    if (!index || !m_scene) return;
    const QColor picked = QColorDialog::getColor(toQColor(m_scene->materials[*index].baseColor), this, tr("Base colour"));
    if (picked.isValid())
      editMaterial(
          [&](Material& m) {
            m.baseColor = {float(picked.redF()), float(picked.greenF()), float(picked.blueF())};
          },
          newInteraction());
  });
  materialForm->addRow(tr("Colour"), m_colour);
  m_diffuse = addSlider("diffuse");
  m_specular = addSlider("specular");
  m_mirror = addSlider("mirror");
  const auto connectSlider = [this](QSlider* slider, float Material::*member) {
    connect(slider, &QSlider::valueChanged, this, [this, member](int value) {
      if (refreshing()) return;
      const quint64 interaction = m_sliderInteraction ? m_sliderInteraction : newInteraction();
      editMaterial([&](Material& m) { m.*member = float(value) / kSliderSteps; }, interaction);
    });
  };
  connectSlider(m_diffuse, &Material::diffuse);
  connectSlider(m_specular, &Material::specular);
  connectSlider(m_mirror, &Material::mirror);
  materialForm->addRow(tr("Diffuse"), m_diffuse);
  materialForm->addRow(tr("Specular"), m_specular);
  materialForm->addRow(tr("Mirror"), m_mirror);
  return material;
}

QSlider* ObjectPage::addSlider(const QString& name) {
  auto* s = new QSlider(Qt::Horizontal);
  addNamed(name, s);
  s->setRange(0, kSliderSteps);
  connect(s, &QSlider::sliderPressed, this, [this] { m_sliderInteraction = newInteraction(); });
  connect(s, &QSlider::sliderReleased, this, [this] { m_sliderInteraction = 0; });
  return s;
}

glm::vec3 ObjectPage::shownAngles(const SceneObject& object) const {
  // The angles typed, while the rotation is still theirs: Euler angles are
  // not unique (y = 95 reads back as y = 85 with x and z turned by 180), so
  // recomputing them would make a field jump under the user's hand.
  const auto typed = m_typedAngles.find(object.id);
  if (typed != m_typedAngles.end() && typed->second.first == object.transform.rotation) return typed->second.second;
  return eulerDegrees(object.transform.rotation);
}

std::vector<const SceneObject*> ObjectPage::selectedObjects() const {
  return m_scene ? objectsOf(*m_scene, m_selection) : std::vector<const SceneObject*>{};
}

std::optional<std::uint32_t> ObjectPage::sharedMaterial() const {
  const auto objects = selectedObjects();
  if (objects.empty()) return std::nullopt;
  for (const SceneObject* o : objects)
    if (o->material != objects.front()->material) return std::nullopt;
  if (objects.front()->material >= m_scene->materials.size()) return std::nullopt;
  return objects.front()->material;
}

void ObjectPage::refreshFields() {
  const auto objects = selectedObjects();
  m_header->setText(objects.size() == 1
                        ? tr("<b>%1</b> (id %2)").arg(QString::fromStdString(objects[0]->name)).arg(objects[0]->id)
                        : tr("<b>%1 objects</b>").arg(objects.size()));
  if (!m_name->hasFocus() || !m_name->isModified())
    m_name->setText(objects.size() == 1 ? QString::fromStdString(objects[0]->name) : QString());
  m_name->setEnabled(objects.size() == 1);
  // The missing meshes among the selection's, each said once.
  QStringList missing;
  for (const SceneObject* o : objects)
    if (const MeshResource* mesh = missingMeshOf(*m_scene, *o))
      if (const QString text = describeMissingMesh(*mesh); !missing.contains(text)) missing.push_back(text);
  m_missingMesh->setText(missing.join("\n\n"));
  m_missingMesh->setVisible(!missing.isEmpty());
  for (int v = 0; v < 3; ++v)
    for (int a = 0; a < 3; ++a) {
      std::vector<double> values;
      for (const SceneObject* o : objects) {
        const Transform& t = o->transform;
        const glm::vec3 vec = v == 0 ? t.translation : v == 1 ? shownAngles(*o) : t.scale;
        values.push_back(double(vec[a]));
      }
      m_vectors[std::size_t(v)][std::size_t(a)]->setValue(common(values));
    }
  const auto material = sharedMaterial();
  for (QWidget* w : {static_cast<QWidget*>(m_colour), static_cast<QWidget*>(m_diffuse),
                     static_cast<QWidget*>(m_specular), static_cast<QWidget*>(m_mirror)})
    w->setEnabled(material.has_value());
  if (!material) {
    m_materialLabel->setText(tr("The selected objects use different materials."));
    return;
  }
  const Material& m = m_scene->materials[*material];
  const auto users = std::count_if(m_scene->objects.begin(), m_scene->objects.end(),
                                   [&](const SceneObject& o) { return o.material == *material; });
  m_materialLabel->setText(tr("'%1', used by %2 objects").arg(QString::fromStdString(m.name)).arg(users));
  m_colour->setStyleSheet(colourStyle(m.baseColor));
  m_diffuse->setValue(int(std::lround(std::clamp(m.diffuse, 0.0f, 1.0f) * kSliderSteps)));
  m_specular->setValue(int(std::lround(std::clamp(m.specular, 0.0f, 1.0f) * kSliderSteps)));
  m_mirror->setValue(int(std::lround(std::clamp(m.mirror, 0.0f, 1.0f) * kSliderSteps)));
}

void ObjectPage::editVector(Vector vector, int axis, double value, quint64 interaction) {
  if (refreshing()) return;
  ObjectTransforms transforms;
  for (const SceneObject* o : selectedObjects()) {
    Transform t = o->transform;
    switch (vector) {
      case Vector::Translation:
        t.translation[axis] = float(value);
        break;
      case Vector::Rotation: {
        glm::vec3 degrees = shownAngles(*o);
        degrees[axis] = float(value);
        t.rotation = fromEulerDegrees(degrees);
        m_typedAngles[o->id] = {t.rotation, degrees};
        break;
      }
      case Vector::Scale:
        t.scale[axis] = float(value);
        if (o->kind == ShapeKind::Sphere) t.scale = glm::vec3(float(value));  // a sphere scales uniformly
        break;
    }
    transforms.push_back({o->id, t});
  }
  if (!transforms.empty()) Q_EMIT transformsRequested(transforms, interaction);
}

void ObjectPage::editMaterial(const std::function<void(Material&)>& change, quint64 interaction) {
  const auto index = sharedMaterial();
  if (!index || refreshing()) return;
  Material m = m_scene->materials[*index];
  change(m);
  Q_EMIT materialRequested(*index, m, interaction);
}

}  // namespace hgrid::studio
