#include "document_commands.h"

#include <QCoreApplication>

#include <glm/geometric.hpp>

#include "render/pinhole_camera.h"

namespace hgrid::studio {

namespace {

QString tr(const char* text) { return QCoreApplication::translate("DocumentCommands", text); }

std::uint64_t hashIds(const ObjectTransforms& transforms) {
  std::uint64_t h = 1469598103934665603ull;
  for (const ObjectTransform& t : transforms) h = (h ^ t.id) * 1099511628211ull;
  return h;
}

}  // namespace

ObjectsCommand::ObjectsCommand(SceneDocument& document, Kind kind, std::vector<PlacedObject> objects,
                               const QString& text)
    : QUndoCommand(text),
      m_document(document),
      m_kind(kind),
      m_objects(std::move(objects)),
      m_nextIdBefore(document.scene().nextId) {}

void ObjectsCommand::insert() {
  if (!m_document.insertObjects(m_objects)) {
    setObsolete(true);
    return;
  }
  ObjectIds ids;  // what comes back is selected, as in Blender
  for (const PlacedObject& p : m_objects) ids.push_back(p.object.id);
  m_document.setSelection(ids);
}

void ObjectsCommand::remove() {
  const auto nextId = m_kind == Kind::Add ? std::optional<SceneObjectId>(m_nextIdBefore) : std::nullopt;
  if (!m_document.removeObjects(m_objects, nextId)) setObsolete(true);
}

void ObjectsCommand::redo() { m_kind == Kind::Add ? insert() : remove(); }
void ObjectsCommand::undo() { m_kind == Kind::Add ? remove() : insert(); }

MeshInstanceCommand::MeshInstanceCommand(SceneDocument& document, MeshResource mesh, PlacedObject instance,
                                         const QString& text)
    : QUndoCommand(text),
      m_document(document),
      m_mesh(std::move(mesh)),
      m_instance(std::move(instance)),
      m_nextIdBefore(document.scene().nextId) {}

void MeshInstanceCommand::redo() {
  if (!m_document.addMesh(m_mesh)) {
    setObsolete(true);
    return;
  }
  if (!m_document.insertObjects({m_instance})) {
    m_document.removeLastMesh();
    setObsolete(true);
    return;
  }
  m_document.setSelection({m_instance.object.id});
}

void MeshInstanceCommand::undo() {
  m_document.removeObjects({m_instance}, m_nextIdBefore);
  m_document.removeLastMesh();
}

void pushTransforms(SceneDocument& document, const ObjectTransforms& after, std::uint64_t interaction) {
  ObjectTransforms before;
  for (const ObjectTransform& t : after)
    if (const SceneObject* o = document.object(t.id)) before.push_back({t.id, o->transform});
  if (before.size() != after.size() || before == after) return;
  const QString text = after.size() == 1
                           ? tr("Transform %1").arg(QString::fromStdString(document.object(after[0].id)->name))
                           : tr("Transform %1 objects").arg(after.size());
  document.undoStack()->push(new ChangeValueCommand<ObjectTransforms>(
      text, kTransformCommand, interaction, hashIds(after), before, after,
      [&document](const ObjectTransforms& t) { return document.setTransforms(t); }));
}

void pushRename(SceneDocument& document, SceneObjectId id, const QString& name) {
  const SceneObject* o = document.object(id);
  if (!o || o->name == name.toStdString()) return;
  document.undoStack()->push(new ChangeValueCommand<std::string>(
      tr("Rename %1 to %2").arg(QString::fromStdString(o->name), name), -1, 0, id, o->name, name.toStdString(),
      [&document, id](const std::string& n) { return document.rename(id, n); }));
}

void pushMaterial(SceneDocument& document, std::uint32_t index, const Material& material, std::uint64_t interaction) {
  if (index >= document.scene().materials.size() || document.scene().materials[index] == material) return;
  document.undoStack()->push(new ChangeValueCommand<Material>(
      tr("Edit material %1").arg(QString::fromStdString(material.name)), kMaterialCommand, interaction, index,
      document.scene().materials[index], material,
      [&document, index](const Material& m) { return document.setMaterial(index, m); }));
}

void pushSettings(SceneDocument& document, const SceneSettings& settings) {
  if (document.scene().settings == settings) return;
  document.undoStack()->push(new ChangeValueCommand<SceneSettings>(
      tr("Change structure settings"), -1, 0, 0, document.scene().settings, settings,
      [&document](const SceneSettings& s) { return document.setSettings(s); }));
}

void pushRenderOptions(SceneDocument& document, const RenderOptions& options, std::uint64_t interaction) {
  if (document.renderOptions() == options) return;
  document.undoStack()->push(new ChangeValueCommand<RenderOptions>(
      tr("Change render settings"), kRenderOptionsCommand, interaction, 0, document.renderOptions(), options,
      [&document](const RenderOptions& o) { return document.setRenderOptions(o); }));
}

void pushFieldOfView(SceneDocument& document, float degrees, std::uint64_t interaction) {
  const float before = document.scene().camera.fovDegrees;
  if (before == degrees) return;
  document.undoStack()->push(new ChangeValueCommand<float>(
      tr("Change the field of view"), kFieldOfViewCommand, interaction, 0, before, degrees, [&document](float fov) {
        Camera camera = document.scene().camera;  // where the viewport has moved it since
        camera.fovDegrees = fov;
        return document.setCamera(camera);
      }));
}

void pushAdd(SceneDocument& document, std::vector<SceneObject> objects, const QString& text) {
  if (objects.empty()) return;
  std::vector<PlacedObject> placed;
  SceneObjectId next = document.scene().nextId;
  std::size_t position = document.scene().objects.size();
  for (SceneObject& o : objects) {
    o.id = next++;
    placed.push_back({position++, std::move(o)});
  }
  document.undoStack()->push(new ObjectsCommand(document, ObjectsCommand::Kind::Add, std::move(placed), text));
}

void pushDelete(SceneDocument& document, const ObjectIds& ids) {
  std::vector<PlacedObject> placed = document.placed(ids);
  if (placed.empty()) return;
  const QString text = placed.size() == 1 ? tr("Delete %1").arg(QString::fromStdString(placed[0].object.name))
                                          : tr("Delete %1 objects").arg(placed.size());
  document.undoStack()->push(new ObjectsCommand(document, ObjectsCommand::Kind::Delete, std::move(placed), text));
}

void pushDuplicate(SceneDocument& document, const ObjectIds& ids) {
  std::vector<SceneObject> copies;
  for (const PlacedObject& p : document.placed(ids)) {
    SceneObject copy = p.object;
    copy.name += ".copy";
    copies.push_back(std::move(copy));
  }
  const QString text = copies.size() == 1 ? tr("Duplicate") : tr("Duplicate %1 objects").arg(copies.size());
  pushAdd(document, std::move(copies), text);
}

void pushPrimitive(SceneDocument& document, ShapeKind kind) {
  const Camera& camera = document.scene().camera;
  const float size = 0.1f * glm::length(camera.at - camera.from);
  SceneObject o;
  o.kind = kind;
  o.transform.translation = camera.at;
  if (kind == ShapeKind::Sphere) {
    o.name = "sphere";
    o.transform.scale = glm::vec3(size);
  } else {
    o.name = "triangle";  // facing the camera
    const PinholeCamera view(camera, 1, 1);
    o.vertices[0] = size * (-view.right() - 0.5f * view.up());
    o.vertices[1] = size * (view.right() - 0.5f * view.up());
    o.vertices[2] = size * view.up();
  }
  pushAdd(document, {o}, kind == ShapeKind::Sphere ? tr("Add sphere") : tr("Add triangle"));
}

}  // namespace hgrid::studio

namespace hgrid::studio {

void pushMeshInstance(SceneDocument& document, MeshResource mesh, const Transform& transform) {
  SceneObject instance;
  instance.id = document.scene().nextId;
  instance.name = mesh.name;
  instance.kind = ShapeKind::Mesh;
  instance.mesh = std::uint32_t(document.scene().meshes.size());
  instance.transform = transform;
  const QString text = tr("Import %1").arg(QString::fromStdString(mesh.name));
  document.undoStack()->push(new MeshInstanceCommand(
      document, std::move(mesh), PlacedObject{document.scene().objects.size(), std::move(instance)}, text));
}

}  // namespace hgrid::studio
