// Every change of the document is one of these QUndoCommands (Tiled's
// shape). ChangeValueCommand is the generic one: a value before and after and
// the document setter that puts either in place; commands of one interaction
// (one drag, one field edit, one slider stroke) and one target merge into a
// single step, and a merged step that ends where it began is obsolete, so
// QUndoStack drops it. Objects come and go through ObjectsCommand: a delete
// of several objects at once, its undo putting each back with its id, name,
// material and transform where it was in the order. The push* functions are
// what the main window calls; they build the command from the document's
// current state.
#pragma once

#include <QUndoCommand>

#include <functional>

#include "scene_document.h"

namespace hgrid::studio {

enum CommandId { kTransformCommand = 1, kMaterialCommand, kRenderOptionsCommand, kFieldOfViewCommand };

template <class T>
class ChangeValueCommand : public QUndoCommand {
 public:
  using Setter = std::function<bool(const T&)>;
  // interaction 0: merges with nothing; target: what the value belongs to
  // (a hash of the object ids, a material index).
  ChangeValueCommand(const QString& text, int mergeId, std::uint64_t interaction, std::uint64_t target, T before,
                     T after, Setter set)
      : QUndoCommand(text),
        m_mergeId(mergeId),
        m_interaction(interaction),
        m_target(target),
        m_before(std::move(before)),
        m_after(std::move(after)),
        m_set(std::move(set)) {}

  void redo() override {
    if (!m_set(m_after)) setObsolete(true);  // refused: QUndoStack::push drops it
  }
  void undo() override { m_set(m_before); }
  int id() const override { return m_interaction ? m_mergeId : -1; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = static_cast<const ChangeValueCommand*>(other);  // same id(): same type
    if (o->m_interaction != m_interaction || o->m_target != m_target || o->isObsolete()) return false;
    m_after = o->m_after;
    setObsolete(m_after == m_before);
    return true;
  }

 private:
  int m_mergeId;
  std::uint64_t m_interaction, m_target;
  T m_before, m_after;
  Setter m_set;
};

class ObjectsCommand : public QUndoCommand {
 public:
  enum class Kind { Add, Delete };
  ObjectsCommand(SceneDocument& document, Kind kind, std::vector<PlacedObject> objects, const QString& text);
  void redo() override;
  void undo() override;

 private:
  void insert();
  void remove();

  SceneDocument& m_document;
  Kind m_kind;
  std::vector<PlacedObject> m_objects;  // ascending position
  SceneObjectId m_nextIdBefore;         // the undo of an add puts the id counter back
};

// A mesh file's geometry and one instance of it: the undo takes both back.
class MeshInstanceCommand : public QUndoCommand {
 public:
  MeshInstanceCommand(SceneDocument& document, MeshResource mesh, PlacedObject instance, const QString& text);
  void redo() override;
  void undo() override;

 private:
  SceneDocument& m_document;
  MeshResource m_mesh;
  PlacedObject m_instance;  // its mesh index is the one the mesh gets
  SceneObjectId m_nextIdBefore;
};

void pushTransforms(SceneDocument& document, const ObjectTransforms& after, std::uint64_t interaction);
void pushRename(SceneDocument& document, SceneObjectId id, const QString& name);
void pushMaterial(SceneDocument& document, std::uint32_t index, const Material& material, std::uint64_t interaction);
void pushSettings(SceneDocument& document, const SceneSettings& settings);
void pushRenderOptions(SceneDocument& document, const RenderOptions& options, std::uint64_t interaction);
// The camera's field of view alone: an undo leaves where the camera was moved to.
void pushFieldOfView(SceneDocument& document, float degrees, std::uint64_t interaction);
// New objects at the end with fresh ids (their given ids are replaced). An
// ObjectsCommand selects the objects it brings back (an add, an undone delete).
void pushAdd(SceneDocument& document, std::vector<SceneObject> objects, const QString& text);
void pushDelete(SceneDocument& document, const ObjectIds& ids);
// `mesh` as a new mesh of the scene with one instance placed by `transform`; selects it.
void pushMeshInstance(SceneDocument& document, MeshResource mesh, const Transform& transform);
void pushDuplicate(SceneDocument& document, const ObjectIds& ids);
// Add > Sphere, Add > Triangle: one at the camera's target, sized to a tenth
// of the view's distance (a triangle facing the camera).
void pushPrimitive(SceneDocument& document, ShapeKind kind);

}  // namespace hgrid::studio
