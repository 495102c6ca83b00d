#include "property_panel.h"

#include <QColorDialog>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStackedWidget>
#include <QStringList>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "accel/accelerator.h"
#include "missing_mesh_marks.h"
#include "number_field.h"
#include "scene/scene_checks.h"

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

QString colourStyle(const glm::vec3& c) {
  const QColor q =
      QColor::fromRgbF(std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f), std::clamp(c.z, 0.0f, 1.0f));
  return QString("QPushButton { background-color: %1; min-height: 20px; }").arg(q.name());
}

}  // namespace

glm::vec3 eulerDegrees(const glm::quat& rotation) { return glm::degrees(glm::eulerAngles(rotation)); }

glm::quat fromEulerDegrees(const glm::vec3& degrees) { return glm::quat(glm::radians(degrees)); }

PropertyPanel::PropertyPanel(QWidget* parent) : QDockWidget(tr("Properties"), parent) {
  setObjectName("propertyPanel");
  m_pages = new QStackedWidget(this);
  m_pages->addWidget(makeScenePage());
  m_pages->addWidget(makeObjectPage());
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setWidget(m_pages);
  setWidget(scroll);
}

NumberField* PropertyPanel::addField(const QString& name, double lo, double hi, double step) {
  auto* f = new NumberField(lo, hi, step);
  f->setObjectName(name);
  m_fields[name] = f;
  connect(f, &NumberField::refused, this, &PropertyPanel::refused);
  return f;
}

QSpinBox* PropertyPanel::addSpin(const QString& name, int lo, int hi, const QString& special) {
  auto* s = new QSpinBox;
  s->setObjectName(name);
  s->setRange(lo, hi);
  s->setSpecialValueText(special);
  s->setKeyboardTracking(false);  // one edit when the typing is done, not one per digit
  m_fields[name] = s;
  return s;
}

QComboBox* PropertyPanel::addChoice(const QString& name, const std::vector<std::pair<QString, int>>& items,
                                    std::function<void(int)> set) {
  auto* c = new QComboBox;
  c->setObjectName(name);
  for (const auto& [label, value] : items) c->addItem(label, value);
  connect(c, &QComboBox::activated, this, [c, set = std::move(set)](int row) { set(c->itemData(row).toInt()); });
  m_fields[name] = c;
  return c;
}

QSlider* PropertyPanel::addSlider(const QString& name) {
  auto* s = new QSlider(Qt::Horizontal);
  s->setObjectName(name);
  s->setRange(0, kSliderSteps);
  m_fields[name] = s;
  connect(s, &QSlider::sliderPressed, this, [this] { m_sliderInteraction = newInteraction(); });
  connect(s, &QSlider::sliderReleased, this, [this] { m_sliderInteraction = 0; });
  return s;
}

QWidget* PropertyPanel::field(const QString& name) const {
  const auto it = m_fields.find(name);
  return it == m_fields.end() ? nullptr : it->second;
}

QWidget* PropertyPanel::makeObjectPage() {
  auto* page = new QWidget;
  auto* layout = new QVBoxLayout(page);
  m_objectHeader = new QLabel(page);
  layout->addWidget(m_objectHeader);
  m_missingMesh = new QLabel(page);
  m_missingMesh->setObjectName("missingMesh");
  m_missingMesh->setWordWrap(true);
  m_missingMesh->setTextInteractionFlags(Qt::TextSelectableByMouse);  // the path can be copied
  m_missingMesh->setStyleSheet("color: #c07000;");
  m_fields["missingMesh"] = m_missingMesh;
  layout->addWidget(m_missingMesh);

  auto* form = new QFormLayout;
  m_name = new QLineEdit(page);
  m_name->setObjectName("name");
  m_fields["name"] = m_name;
  connect(m_name, &QLineEdit::editingFinished, this, [this] {
    if (m_refreshing || m_selection.size() != 1 || !m_name->isModified()) return;
    m_name->setModified(false);
    Q_EMIT renameRequested(m_selection.front(), m_name->text());
  });
  form->addRow(tr("Name"), m_name);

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
  layout->addLayout(form);

  auto* material = new QGroupBox(tr("Material"), page);
  auto* materialForm = new QFormLayout(material);
  m_materialLabel = new QLabel(material);
  m_materialLabel->setWordWrap(true);
  materialForm->addRow(m_materialLabel);
  m_colour = new QPushButton(material);
  m_colour->setObjectName("colour");
  m_fields["colour"] = m_colour;
  connect(m_colour, &QPushButton::clicked, this, [this] {
    const auto index = sharedMaterial();
    if (!index || !m_scene) return;
    const glm::vec3 c = m_scene->materials[*index].baseColor;
    const QColor picked = QColorDialog::getColor(
        QColor::fromRgbF(std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f), std::clamp(c.z, 0.0f, 1.0f)), this,
        tr("Base colour"));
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
      if (m_refreshing) return;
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
  layout->addWidget(material);
  layout->addStretch();
  return page;
}

QWidget* PropertyPanel::makeScenePage() {
  auto* page = new QWidget;
  auto* layout = new QVBoxLayout(page);

  auto* structure = new QGroupBox(tr("Acceleration structure"), page);
  auto* sform = new QFormLayout(structure);
  m_accel = new QComboBox(structure);
  m_accel->setObjectName("accel");
  m_fields["accel"] = m_accel;
  for (AccelKind kind : allAccelKinds()) m_accel->addItem(QString::fromUtf8(accelName(kind).data()), int(kind));
  connect(m_accel, &QComboBox::activated, this, [this](int row) {
    editSettings([&](SceneSettings& s) { s.accel = AccelKind(m_accel->itemData(row).toInt()); });
  });
  sform->addRow(tr("Structure"), m_accel);
  m_resolution = addSpin("resolution", 0, kMaxAccelResolution, tr("automatic"));
  connect(m_resolution, &QSpinBox::valueChanged, this,
          [this](int v) { editSettings([&](SceneSettings& s) { s.accelSettings.resolution = v; }); });
  sform->addRow(tr("Resolution"), m_resolution);
  m_levels = addSpin("levels", 0, kMaxAccelLevels, tr("automatic"));
  connect(m_levels, &QSpinBox::valueChanged, this,
          [this](int v) { editSettings([&](SceneSettings& s) { s.accelSettings.levels = v; }); });
  sform->addRow(tr("Levels"), m_levels);
  m_branching = addChoice("branching", {{"2", 2}, {"4", 4}}, [this](int v) {
    editSettings([&](SceneSettings& s) { s.accelSettings.branching = v; });
  });
  sform->addRow(tr("Branching"), m_branching);
  // How many cells per axis an object may span at its level (hgrid).
  m_cellsPerAxis = addChoice("cellsPerAxis", {{tr("2 (the paper)"), 2}, {"3", 3}, {"4", 4}}, [this](int v) {
    editSettings([&](SceneSettings& s) { s.accelSettings.cellsPerAxis = v; });
  });
  m_cellsPerAxis->setToolTip(tr("An object lives at the finest level where it spans at most this many cells per axis"));
  sform->addRow(tr("Cells per object axis"), m_cellsPerAxis);
  m_rebuildThreshold = addField("rebuildThreshold", kMinRebuildThreshold, kMaxRebuildThreshold, 0.25);
  connect(m_rebuildThreshold, &NumberField::valueEdited, this, [this](double v, quint64) {
    editSettings([&](SceneSettings& s) { s.accelSettings.rebuildThreshold = float(v); });
  });
  sform->addRow(tr("Rebuild threshold"), m_rebuildThreshold);
  layout->addWidget(structure);

  auto* render = new QGroupBox(tr("Render"), page);
  auto* rform = new QFormLayout(render);
  m_spp = addSpin("spp", 1, 65536);
  connect(m_spp, &QSpinBox::valueChanged, this,
          [this](int v) { editRender([&](RenderOptions& o) { o.spp = v; }, newInteraction()); });
  rform->addRow(tr("Samples per pixel"), m_spp);
  m_depth = addSpin("depth", 0, 64);
  connect(m_depth, &QSpinBox::valueChanged, this,
          [this](int v) { editRender([&](RenderOptions& o) { o.trace.maxDepth = v; }, newInteraction()); });
  rform->addRow(tr("Trace depth"), m_depth);
  m_mode = new QComboBox(render);
  m_mode->setObjectName("mode");
  m_fields["mode"] = m_mode;
  for (RenderMode mode : {RenderMode::Shaded, RenderMode::Cost, RenderMode::Normals})
    m_mode->addItem(QString::fromUtf8(renderModeName(mode).data()), int(mode));
  connect(m_mode, &QComboBox::activated, this, [this](int row) {
    editRender([&](RenderOptions& o) { o.mode = RenderMode(m_mode->itemData(row).toInt()); }, newInteraction());
  });
  rform->addRow(tr("Mode"), m_mode);
  layout->addWidget(render);

  auto* camera = new QGroupBox(tr("Camera"), page);
  auto* cform = new QFormLayout(camera);
  m_fov = addField("fov", 0.01, 179.0, 1.0);  // inside checkCamera's open (0, 180)
  connect(m_fov, &NumberField::valueEdited, this,
          [this](double v, quint64 interaction) { Q_EMIT fieldOfViewRequested(float(v), interaction); });
  cform->addRow(tr("Field of view (°)"), m_fov);
  layout->addWidget(camera);
  layout->addStretch();
  return page;
}

void PropertyPanel::setScene(const Scene* scene, const RenderOptions* options) {
  m_scene = scene;
  m_options = options;
  refresh();
}

void PropertyPanel::setSelection(const ObjectIds& ids) {
  m_selection = ids;
  refresh();
}

glm::vec3 PropertyPanel::shownAngles(const SceneObject& object) const {
  // The angles typed, while the rotation is still theirs: Euler angles are
  // not unique (y = 95 reads back as y = 85 with x and z turned by 180), so
  // recomputing them would make a field jump under the user's hand.
  const auto typed = m_typedAngles.find(object.id);
  if (typed != m_typedAngles.end() && typed->second.first == object.transform.rotation) return typed->second.second;
  return eulerDegrees(object.transform.rotation);
}

std::vector<const SceneObject*> PropertyPanel::selectedObjects() const {
  return m_scene ? objectsOf(*m_scene, m_selection) : std::vector<const SceneObject*>{};
}

std::optional<std::uint32_t> PropertyPanel::sharedMaterial() const {
  const auto objects = selectedObjects();
  if (objects.empty()) return std::nullopt;
  for (const SceneObject* o : objects)
    if (o->material != objects.front()->material) return std::nullopt;
  if (objects.front()->material >= m_scene->materials.size()) return std::nullopt;
  return objects.front()->material;
}

void PropertyPanel::refresh() {
  m_refreshing = true;
  const auto objects = selectedObjects();
  m_pages->setCurrentIndex(objects.empty() ? 0 : 1);
  if (objects.empty())
    refreshScene();
  else
    refreshObjects();
  m_refreshing = false;
}

void PropertyPanel::refreshObjects() {
  const auto objects = selectedObjects();
  m_objectHeader->setText(
      objects.size() == 1 ? tr("<b>%1</b> (id %2)").arg(QString::fromStdString(objects[0]->name)).arg(objects[0]->id)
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

void PropertyPanel::refreshScene() {
  if (!m_scene || !m_options) return;
  const SceneSettings& s = m_scene->settings;
  m_accel->setCurrentIndex(m_accel->findData(int(s.accel)));
  m_resolution->setValue(s.accelSettings.resolution);
  m_levels->setValue(s.accelSettings.levels);
  m_branching->setCurrentIndex(m_branching->findData(s.accelSettings.branching));
  m_cellsPerAxis->setCurrentIndex(m_cellsPerAxis->findData(s.accelSettings.cellsPerAxis));
  m_rebuildThreshold->setValue(s.accelSettings.rebuildThreshold);
  const bool grid = s.accel == AccelKind::Grid || isWrappedGrid(s.accel);
  m_resolution->setEnabled(grid);
  m_levels->setEnabled(s.accel == AccelKind::HierarchicalGrid);
  m_branching->setEnabled(s.accel == AccelKind::HierarchicalGrid);
  m_cellsPerAxis->setEnabled(s.accel == AccelKind::HierarchicalGrid);
  m_rebuildThreshold->setEnabled(isWrappedGrid(s.accel));
  m_spp->setValue(m_options->spp);
  m_depth->setValue(m_options->trace.maxDepth);
  m_mode->setCurrentIndex(m_mode->findData(int(m_options->mode)));
  m_fov->setValue(m_scene->camera.fovDegrees);
}

void PropertyPanel::editVector(Vector vector, int axis, double value, quint64 interaction) {
  if (m_refreshing) return;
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

void PropertyPanel::editMaterial(const std::function<void(Material&)>& change, quint64 interaction) {
  const auto index = sharedMaterial();
  if (!index || m_refreshing) return;
  Material m = m_scene->materials[*index];
  change(m);
  Q_EMIT materialRequested(*index, m, interaction);
}

void PropertyPanel::editSettings(const std::function<void(SceneSettings&)>& change) {
  if (!m_scene || m_refreshing) return;
  SceneSettings s = m_scene->settings;
  change(s);
  if (!(s == m_scene->settings)) Q_EMIT settingsRequested(s);
}

void PropertyPanel::editRender(const std::function<void(RenderOptions&)>& change, quint64 interaction) {
  if (!m_options || m_refreshing) return;
  RenderOptions o = *m_options;
  change(o);
  if (!(o == *m_options)) Q_EMIT renderOptionsRequested(o, interaction);
}

}  // namespace hgrid::studio
