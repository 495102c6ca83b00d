#include "outliner_dock.h"

#include <QHeaderView>
#include <QKeyEvent>
#include <QLineEdit>
#include <QSortFilterProxyModel>
#include <QTreeView>
#include <QVBoxLayout>

namespace hgrid::studio {

OutlinerDock::OutlinerDock(QWidget* parent) : QDockWidget(tr("Outliner"), parent) {
  setObjectName("outlinerDock");
  m_model = new OutlinerModel(this);
  m_proxy = new QSortFilterProxyModel(this);
  m_proxy->setSourceModel(m_model);
  m_proxy->setRecursiveFilteringEnabled(true);  // a group stays while one of its objects matches
  m_proxy->setFilterCaseSensitivity(Qt::CaseInsensitive);
  m_proxy->setFilterKeyColumn(OutlinerModel::NameColumn);

  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(2, 2, 2, 2);
  m_filter = new QLineEdit(body);
  m_filter->setObjectName("outlinerFilter");
  m_filter->setPlaceholderText(tr("Filter by name"));
  m_filter->setClearButtonEnabled(true);
  m_view = new QTreeView(body);
  m_view->setObjectName("outlinerView");
  m_view->setModel(m_proxy);
  m_view->setUniformRowHeights(true);  // no per-row measuring: a 7,381-row list scrolls freely
  m_view->setSelectionMode(QAbstractItemView::ExtendedSelection);
  m_view->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_view->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  m_view->header()->setStretchLastSection(false);
  m_view->header()->setMinimumSectionSize(40);
  m_view->installEventFilter(this);
  layout->addWidget(m_filter);
  layout->addWidget(m_view);
  setWidget(body);

  // Filtering hides rows, which drops them from the view's selection: not a
  // choice of the user's, so the document's selection stays and is shown again.
  connect(m_filter, &QLineEdit::textChanged, this, [this](const QString& text) {
    m_settingSelection = true;
    m_proxy->setFilterFixedString(text);
    m_settingSelection = false;
    setSelection(m_selection);
  });
  connect(m_view->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          &OutlinerDock::onViewSelectionChanged);
  // The name takes the room the kind and id leave (set again after a reset,
  // which makes the header's sections anew).
  const auto layoutColumns = [this] {
    QHeaderView* header = m_view->header();
    header->setSectionResizeMode(OutlinerModel::NameColumn, QHeaderView::Stretch);
    header->setSectionResizeMode(OutlinerModel::KindColumn, QHeaderView::Interactive);
    header->setSectionResizeMode(OutlinerModel::IdColumn, QHeaderView::Interactive);
    header->resizeSection(OutlinerModel::KindColumn, 70);
    header->resizeSection(OutlinerModel::IdColumn, 50);
    m_view->expandAll();
  };
  layoutColumns();
  connect(m_model, &QAbstractItemModel::modelReset, this, layoutColumns);
}

void OutlinerDock::setSelection(const ObjectIds& ids) {
  m_selection = ids;
  m_settingSelection = true;
  QItemSelection selection;
  for (SceneObjectId id : ids) {
    const QModelIndex index = m_proxy->mapFromSource(m_model->indexOf(id));
    if (index.isValid()) selection.select(index, index);
  }
  m_view->selectionModel()->select(selection, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  if (!ids.empty()) {
    const QModelIndex current = m_proxy->mapFromSource(m_model->indexOf(ids.back()));
    if (current.isValid()) {
      m_view->selectionModel()->setCurrentIndex(current, QItemSelectionModel::NoUpdate);
      m_view->scrollTo(current);
    }
  }
  m_settingSelection = false;
}

void OutlinerDock::onViewSelectionChanged() {
  if (m_settingSelection) return;
  ObjectIds ids;
  for (const QModelIndex& row : m_view->selectionModel()->selectedRows(OutlinerModel::NameColumn))
    if (const auto id = m_model->idAt(m_proxy->mapToSource(row))) ids.push_back(*id);
  Q_EMIT selectionRequested(ids);
}

bool OutlinerDock::eventFilter(QObject* watched, QEvent* event) {
  if (watched == m_view && event->type() == QEvent::KeyPress) {
    const auto* key = static_cast<QKeyEvent*>(event);
    if (key->key() == Qt::Key_Delete || key->key() == Qt::Key_Backspace) {  // an open editor takes its own keys
      Q_EMIT deleteRequested();
      return true;
    }
  }
  return QDockWidget::eventFilter(watched, event);
}

}  // namespace hgrid::studio
