// The overlay toggles of the View menu and the toolbar (the physical box,
// the logical box, the voxels, the cells of the selection, the traversal
// cost heat map) and the View > Voxel Level menu, made into the viewport's
// OverlayOptions. Each choice is kept in QSettings ("overlays/<action>",
// "overlays/voxelLevel"); a level beyond the structure's levels shows all.
#pragma once

#include <QList>
#include <QObject>

#include "overlay_painter.h"

class QAction;
class QActionGroup;
class QMenu;

namespace hgrid::studio {

class OverlayActions : public QObject {
  Q_OBJECT

 public:
  explicit OverlayActions(QObject* parent = nullptr);

  // The toggles in menu order, named overlayPhysical, overlayLogical,
  // overlayVoxels, overlaySelectedCells, overlayCost.
  const QList<QAction*>& toggles() const { return m_toggles; }
  // The menu the voxel levels are listed in (filled now and on setLevelCount()).
  void setLevelMenu(QMenu* menu);
  // The levels the structure has now (the frame's overlay).
  void setLevelCount(int levels);

  OverlayOptions options() const;

 Q_SIGNALS:
  void changed(const hgrid::studio::OverlayOptions& options);  // a toggle or a level chosen

 private:
  QAction* toggle(const QString& name, const QString& text, bool on);
  QAction* named(const char* name) const;
  void rebuildLevelMenu(int levels);

  QList<QAction*> m_toggles;
  QMenu* m_levelMenu = nullptr;
  QActionGroup* m_levelGroup = nullptr;
  int m_levelCount = -1;
};

}  // namespace hgrid::studio
