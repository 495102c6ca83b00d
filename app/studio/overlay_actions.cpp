#include "overlay_actions.h"

#include <QAction>
#include <QActionGroup>
#include <QMenu>
#include <QSettings>

namespace hgrid::studio {

namespace {
const QString kLevelKey = "overlays/voxelLevel";
}  // namespace

OverlayActions::OverlayActions(QObject* parent) : QObject(parent) {
  toggle("overlayPhysical", tr("&Physical Box"), true);
  toggle("overlayLogical", tr("&Logical Box"), true);
  toggle("overlayVoxels", tr("&Voxels"), false);
  toggle("overlaySelectedCells", tr("&Cells of the Selection"), true);
  toggle("overlayCost", tr("Traversal &Cost Heat Map"), false);
  m_levelGroup = new QActionGroup(this);
}

QAction* OverlayActions::toggle(const QString& name, const QString& text, bool on) {
  auto* a = new QAction(text, this);
  a->setObjectName(name);
  a->setCheckable(true);
  a->setChecked(QSettings().value("overlays/" + name, on).toBool());
  connect(a, &QAction::toggled, this, [this, name](bool checked) {
    QSettings().setValue("overlays/" + name, checked);
    Q_EMIT changed(options());
  });
  m_toggles.push_back(a);
  return a;
}

QAction* OverlayActions::named(const char* name) const {
  for (QAction* a : m_toggles)
    if (a->objectName() == QLatin1String(name)) return a;
  return nullptr;
}

void OverlayActions::setLevelMenu(QMenu* menu) {
  m_levelMenu = menu;
  m_levelCount = -1;
  rebuildLevelMenu(0);
}

void OverlayActions::setLevelCount(int levels) {
  if (m_levelMenu) rebuildLevelMenu(levels);
}

void OverlayActions::rebuildLevelMenu(int levels) {
  if (levels == m_levelCount) return;
  m_levelCount = levels;
  const int chosen = QSettings().value(kLevelKey, -1).toInt();
  m_levelMenu->clear();
  for (QAction* a : m_levelGroup->actions()) m_levelGroup->removeAction(a);
  const auto addLevel = [&](int level, const QString& text) {
    QAction* a = m_levelMenu->addAction(text);
    a->setCheckable(true);
    a->setData(level);
    a->setChecked(level == chosen || (level == -1 && chosen >= levels));
    m_levelGroup->addAction(a);
    connect(a, &QAction::triggered, this, [this, level] {
      QSettings().setValue(kLevelKey, level);
      Q_EMIT changed(options());
    });
  };
  addLevel(-1, tr("All Levels"));
  for (int level = 0; level < levels; ++level)
    addLevel(level, level == 0 ? tr("Level 0 (leaves)") : tr("Level %1").arg(level));
}

OverlayOptions OverlayActions::options() const {
  OverlayOptions o;
  o.physicalBox = named("overlayPhysical")->isChecked();
  o.logicalBox = named("overlayLogical")->isChecked();
  o.voxels = named("overlayVoxels")->isChecked();
  o.selectedCells = named("overlaySelectedCells")->isChecked();
  o.costHeatMap = named("overlayCost")->isChecked();
  const int level = QSettings().value(kLevelKey, -1).toInt();
  o.voxelLevel = level < m_levelCount ? level : -1;
  return o;
}

}  // namespace hgrid::studio
