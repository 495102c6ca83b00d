#include "outliner_model.h"

#include <QApplication>
#include <QFont>
#include <QPalette>

#include "missing_mesh_marks.h"

namespace hgrid::studio {

namespace {

QString groupName(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Sphere:
      return QObject::tr("Spheres");
    case ShapeKind::Triangle:
      return QObject::tr("Triangles");
    case ShapeKind::Mesh:
      return QObject::tr("Meshes");
  }
  return {};
}

QString kindName(const Scene& scene, const SceneObject& o) {
  switch (o.kind) {
    case ShapeKind::Sphere:
      return QObject::tr("sphere");
    case ShapeKind::Triangle:
      return QObject::tr("triangle");
    case ShapeKind::Mesh:
      if (o.mesh >= scene.meshes.size()) return QObject::tr("mesh");
      return (scene.meshes[o.mesh].isMissing() ? QObject::tr("mesh: %1 (missing)") : QObject::tr("mesh: %1"))
          .arg(QString::fromStdString(scene.meshes[o.mesh].name));
  }
  return {};
}

}  // namespace

OutlinerModel::OutlinerModel(QObject* parent) : QAbstractItemModel(parent), m_missingIcon(missingMeshIcon()) {}

void OutlinerModel::setScene(const Scene* scene) {
  beginResetModel();
  m_scene = scene;
  rebuildGroups();
  endResetModel();
}

void OutlinerModel::rebuildGroups() {
  m_groups.clear();
  m_where.clear();
  if (!m_scene) return;
  std::array<std::vector<std::uint32_t>, 3> byKind;
  for (std::size_t i = 0; i < m_scene->objects.size(); ++i)
    byKind[std::size_t(m_scene->objects[i].kind)].push_back(std::uint32_t(i));
  m_where.reserve(m_scene->objects.size());
  for (std::size_t k = 0; k < byKind.size(); ++k) {
    if (byKind[k].empty()) continue;
    const int group = int(m_groups.size());
    for (std::size_t row = 0; row < byKind[k].size(); ++row)
      m_where[m_scene->objects[byKind[k][row]].id] = {group, int(row)};
    m_groups.push_back(Group{ShapeKind(k), std::move(byKind[k])});
  }
}

void OutlinerModel::objectsChanged(const std::vector<SceneObjectId>& ids) {
  for (SceneObjectId id : ids) {
    const QModelIndex first = indexOf(id, NameColumn);
    if (first.isValid()) Q_EMIT dataChanged(first, indexOf(id, ColumnCount - 1));
  }
}

QModelIndex OutlinerModel::indexOf(SceneObjectId id, int column) const {
  const auto at = m_where.find(id);
  if (at == m_where.end()) return {};
  return createIndex(at->second.second, column, quintptr(at->second.first + 1));
}

std::optional<SceneObjectId> OutlinerModel::idAt(const QModelIndex& index) const {
  if (const SceneObject* o = objectAt(index)) return o->id;
  return std::nullopt;
}

const SceneObject* OutlinerModel::objectAt(const QModelIndex& index) const {
  if (!m_scene || !index.isValid() || index.internalId() == kGroupItem) return nullptr;
  const std::size_t group = std::size_t(index.internalId() - 1);
  if (group >= m_groups.size() || std::size_t(index.row()) >= m_groups[group].objects.size()) return nullptr;
  return &m_scene->objects[m_groups[group].objects[std::size_t(index.row())]];
}

QModelIndex OutlinerModel::index(int row, int column, const QModelIndex& parent) const {
  if (row < 0 || column < 0 || column >= ColumnCount) return {};
  if (!parent.isValid()) return row < int(m_groups.size()) ? createIndex(row, column, kGroupItem) : QModelIndex();
  if (parent.internalId() != kGroupItem || parent.column() != 0) return {};
  const std::size_t group = std::size_t(parent.row());
  if (group >= m_groups.size() || std::size_t(row) >= m_groups[group].objects.size()) return {};
  return createIndex(row, column, quintptr(group + 1));
}

QModelIndex OutlinerModel::parent(const QModelIndex& child) const {
  if (!child.isValid() || child.internalId() == kGroupItem) return {};
  return createIndex(int(child.internalId() - 1), 0, kGroupItem);
}

int OutlinerModel::rowCount(const QModelIndex& parent) const {
  if (!parent.isValid()) return int(m_groups.size());
  if (parent.internalId() != kGroupItem || parent.column() != 0) return 0;
  return std::size_t(parent.row()) < m_groups.size() ? int(m_groups[std::size_t(parent.row())].objects.size()) : 0;
}

int OutlinerModel::columnCount(const QModelIndex&) const { return ColumnCount; }

QVariant OutlinerModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || !m_scene) return {};
  if (index.internalId() == kGroupItem) {
    if (std::size_t(index.row()) >= m_groups.size()) return {};
    const Group& g = m_groups[std::size_t(index.row())];
    if (role == Qt::DisplayRole && index.column() == NameColumn) return groupName(g.kind);
    if (role == Qt::DisplayRole && index.column() == KindColumn) return QString::number(g.objects.size());
    if (role == Qt::FontRole) {
      QFont bold;
      bold.setBold(true);
      return bold;
    }
    return {};
  }
  const SceneObject* o = objectAt(index);
  if (!o) return {};
  if (role == kIdRole) return QVariant::fromValue(quint32(o->id));
  if (role == Qt::DisplayRole || role == Qt::EditRole) {
    switch (index.column()) {
      case NameColumn:
        return QString::fromStdString(o->name);
      case KindColumn:
        return kindName(*m_scene, *o);
      case IdColumn:
        return QString::number(o->id);
    }
  }
  // An instance of a mesh whose file could not be read: warning icon, the
  // file and why in the tooltip, greyed italics.
  if (const MeshResource* missing = missingMeshOf(*m_scene, *o)) {
    switch (role) {
      case Qt::DecorationRole:
        return index.column() == NameColumn ? QVariant(m_missingIcon) : QVariant();
      case Qt::ToolTipRole:
        return describeMissingMesh(*missing);
      case Qt::ForegroundRole:
        return QApplication::palette().brush(QPalette::Disabled, QPalette::Text);
      case Qt::FontRole: {
        QFont italic;
        italic.setItalic(true);
        return italic;
      }
      default:
        break;
    }
  }
  return {};
}

bool OutlinerModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  const SceneObject* o = objectAt(index);
  if (!o || role != Qt::EditRole || index.column() != NameColumn) return false;
  const QString name = value.toString();
  if (name.toStdString() == o->name) return false;
  Q_EMIT renameRequested(o->id, name);
  return true;
}

Qt::ItemFlags OutlinerModel::flags(const QModelIndex& index) const {
  if (!index.isValid()) return Qt::NoItemFlags;
  if (index.internalId() == kGroupItem) return Qt::ItemIsEnabled;
  Qt::ItemFlags f = Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemNeverHasChildren;
  if (index.column() == NameColumn) f |= Qt::ItemIsEditable;
  return f;
}

QVariant OutlinerModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case NameColumn:
      return tr("Name");
    case KindColumn:
      return tr("Kind");
    case IdColumn:
      return tr("Id");
  }
  return {};
}

}  // namespace hgrid::studio
