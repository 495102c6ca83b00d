// The outliner's model (Blender's outliner, Tiled's object list): the
// document's objects grouped by kind (spheres, triangles, meshes), each group
// in the document's order. Lazy: it holds one index list per kind and answers
// data() from the scene, so a 7,381-sphere scene costs a vector, not a widget
// per row. Renaming through setData() does not change the scene: it emits
// renameRequested, which the main window turns into an undo command. An
// instance of a mesh whose file could not be read is marked: the style's
// warning icon, a tooltip naming the file and why, greyed italics.
#pragma once

#include <QAbstractItemModel>
#include <QIcon>

#include <array>
#include <optional>
#include <unordered_map>
#include <vector>

#include "scene/scene.h"

namespace hgrid::studio {

class OutlinerModel : public QAbstractItemModel {
  Q_OBJECT

 public:
  enum Column { NameColumn, KindColumn, IdColumn, ColumnCount };
  static constexpr int kIdRole = Qt::UserRole + 1;  // the object's id (objects only)

  explicit OutlinerModel(QObject* parent = nullptr);

  // The scene must stay alive and be re-set (or objectsChanged called) after
  // every change of its objects.
  void setScene(const Scene* scene);                           // objects added, removed or reordered: a reset
  void objectsChanged(const std::vector<SceneObjectId>& ids);  // names, meshes: dataChanged

  QModelIndex indexOf(SceneObjectId id, int column = NameColumn) const;
  std::optional<SceneObjectId> idAt(const QModelIndex& index) const;

  QModelIndex index(int row, int column, const QModelIndex& parent = {}) const override;
  QModelIndex parent(const QModelIndex& child) const override;
  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

 Q_SIGNALS:
  void renameRequested(hgrid::SceneObjectId id, const QString& name);

 private:
  static constexpr quintptr kGroupItem = 0;  // internalId of a group row; objects: group + 1
  struct Group {
    ShapeKind kind;
    std::vector<std::uint32_t> objects;  // indices into scene.objects, in document order
  };
  void rebuildGroups();
  const SceneObject* objectAt(const QModelIndex& index) const;

  const Scene* m_scene = nullptr;
  std::vector<Group> m_groups;                                     // the kinds present, in ShapeKind order
  std::unordered_map<SceneObjectId, std::pair<int, int>> m_where;  // id -> (group, row)
  // Marks the instances of a missing mesh (made once: data() is called per row).
  QIcon m_missingIcon;
};

}  // namespace hgrid::studio
