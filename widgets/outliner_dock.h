// The outliner dock: a filter box over a QTreeView of the OutlinerModel.
// Selecting rows emits selectionRequested; the main window answers with
// setSelection, which updates the view without echoing a request. Delete
// in the view emits deleteRequested; F2 or a double click renames inline.
#pragma once

#include <QDockWidget>

#include "outliner_model.h"
#include "studio_types.h"

class QLineEdit;
class QSortFilterProxyModel;
class QTreeView;

namespace hgrid::studio {

class OutlinerDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit OutlinerDock(QWidget* parent = nullptr);

  OutlinerModel* model() const { return m_model; }
  QTreeView* view() const { return m_view; }
  QLineEdit* filter() const { return m_filter; }
  void setSelection(const ObjectIds& ids);

 Q_SIGNALS:
  void selectionRequested(const hgrid::studio::ObjectIds& ids);
  void deleteRequested();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void onViewSelectionChanged();

  OutlinerModel* m_model;
  QSortFilterProxyModel* m_proxy;
  QTreeView* m_view;
  QLineEdit* m_filter;
  ObjectIds m_selection;  // the document's, as last set
  bool m_settingSelection = false;
};

}  // namespace hgrid::studio
