#include "scene_page.h"

#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QSpinBox>
#include <QVBoxLayout>

#include "accel/accelerator.h"
#include "number_field.h"
#include "scene/scene_checks.h"
#include "studio_types.h"

namespace hgrid::studio {

ScenePage::ScenePage(QWidget* parent) : PropertyPage(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(makeStructureBox());
  layout->addWidget(makeRenderBox());
  layout->addWidget(makeCameraBox());
  layout->addStretch();
}

QSpinBox* ScenePage::addSpin(const QString& name, int lo, int hi, const QString& special) {
  auto* s = new QSpinBox;
  addNamed(name, s);
  s->setRange(lo, hi);
  s->setSpecialValueText(special);
  s->setKeyboardTracking(false);  // one edit when the typing is done, not one per digit
  return s;
}

QComboBox* ScenePage::addChoice(const QString& name, const std::vector<std::pair<QString, int>>& items,
                                std::function<void(int)> set) {
  auto* c = new QComboBox;
  addNamed(name, c);
  for (const auto& [label, value] : items) c->addItem(label, value);
  connect(c, &QComboBox::activated, this, [c, set = std::move(set)](int row) { set(c->itemData(row).toInt()); });
  return c;
}

QWidget* ScenePage::makeStructureBox() {
  auto* structure = new QGroupBox(tr("Acceleration structure"), this);
  auto* sform = new QFormLayout(structure);
  m_accel = new QComboBox(structure);
  addNamed("accel", m_accel);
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
  // Where the leaf level's objects live (hgrid).
  m_bricks = addChoice("bricks", {{tr("on"), 1}, {tr("off (the paper)"), 0}}, [this](int v) {
    editSettings([&](SceneSettings& s) { s.accelSettings.bricks = v != 0; });
  });
  m_bricks->setToolTip(tr("The smallest objects in small BVHs under the grid, one per leaf cell; off, every object "
                          "is in the grid's cells as the paper has it"));
  sform->addRow(tr("Bricks"), m_bricks);
  m_rebuildThreshold = addField("rebuildThreshold", kMinRebuildThreshold, kMaxRebuildThreshold, 0.25);
  connect(m_rebuildThreshold, &NumberField::valueEdited, this, [this](double v, quint64) {
    editSettings([&](SceneSettings& s) { s.accelSettings.rebuildThreshold = float(v); });
  });
  sform->addRow(tr("Rebuild threshold"), m_rebuildThreshold);
  return structure;
}

QWidget* ScenePage::makeRenderBox() {
  auto* render = new QGroupBox(tr("Render"), this);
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
  addNamed("mode", m_mode);
  for (RenderMode mode : {RenderMode::Shaded, RenderMode::Cost, RenderMode::Normals})
    m_mode->addItem(QString::fromUtf8(renderModeName(mode).data()), int(mode));
  connect(m_mode, &QComboBox::activated, this, [this](int row) {
    editRender([&](RenderOptions& o) { o.mode = RenderMode(m_mode->itemData(row).toInt()); }, newInteraction());
  });
  rform->addRow(tr("Mode"), m_mode);
  return render;
}

QWidget* ScenePage::makeCameraBox() {
  auto* camera = new QGroupBox(tr("Camera"), this);
  auto* cform = new QFormLayout(camera);
  m_fov = addField("fov", 0.01, 179.0, 1.0);  // inside checkCamera's open (0, 180)
  connect(m_fov, &NumberField::valueEdited, this,
          [this](double v, quint64 interaction) { Q_EMIT fieldOfViewRequested(float(v), interaction); });
  cform->addRow(tr("Field of view (°)"), m_fov);
  return camera;
}

void ScenePage::refreshFields() {
  if (!m_scene || !m_options) return;
  const SceneSettings& s = m_scene->settings;
  m_accel->setCurrentIndex(m_accel->findData(int(s.accel)));
  m_resolution->setValue(s.accelSettings.resolution);
  m_levels->setValue(s.accelSettings.levels);
  m_branching->setCurrentIndex(m_branching->findData(s.accelSettings.branching));
  m_cellsPerAxis->setCurrentIndex(m_cellsPerAxis->findData(s.accelSettings.cellsPerAxis));
  m_bricks->setCurrentIndex(m_bricks->findData(int(s.accelSettings.bricks)));
  m_rebuildThreshold->setValue(s.accelSettings.rebuildThreshold);
  const bool grid = s.accel == AccelKind::Grid || isWrappedGrid(s.accel);
  m_resolution->setEnabled(grid);
  m_levels->setEnabled(s.accel == AccelKind::HierarchicalGrid);
  m_branching->setEnabled(s.accel == AccelKind::HierarchicalGrid);
  m_cellsPerAxis->setEnabled(s.accel == AccelKind::HierarchicalGrid);
  m_bricks->setEnabled(s.accel == AccelKind::HierarchicalGrid);
  m_rebuildThreshold->setEnabled(isWrappedGrid(s.accel));
  m_spp->setValue(m_options->spp);
  m_depth->setValue(m_options->trace.maxDepth);
  m_mode->setCurrentIndex(m_mode->findData(int(m_options->mode)));
  m_fov->setValue(m_scene->camera.fovDegrees);
}

void ScenePage::editSettings(const std::function<void(SceneSettings&)>& change) {
  if (!m_scene || refreshing()) return;
  SceneSettings s = m_scene->settings;
  change(s);
  if (!(s == m_scene->settings)) Q_EMIT settingsRequested(s);
}

void ScenePage::editRender(const std::function<void(RenderOptions&)>& change, quint64 interaction) {
  if (!m_options || refreshing()) return;
  RenderOptions o = *m_options;
  change(o);
  if (!(o == *m_options)) Q_EMIT renderOptionsRequested(o, interaction);
}

}  // namespace hgrid::studio
