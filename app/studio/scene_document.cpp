#include "scene_document.h"

#include <QFileInfo>

#include <algorithm>
#include <iterator>

#include "io/project_file.h"

namespace hgrid::studio {

SceneDocument::SceneDocument(Scene scene, QString filePath, QObject* parent)
    : QObject(parent), m_scene(std::move(scene)), m_positions(m_scene), m_filePath(std::move(filePath)) {
  connect(&m_undoStack, &QUndoStack::cleanChanged, this, [this](bool clean) { Q_EMIT modifiedChanged(!clean); });
}

QString SceneDocument::displayName() const {
  if (!m_filePath.isEmpty()) return QFileInfo(m_filePath).fileName();
  return m_scene.name.empty() ? tr("untitled") : QString::fromStdString(m_scene.name);
}

void SceneDocument::post(Edit edit) {
  if (m_post) m_post(std::move(edit));
}

EditResult SceneDocument::apply(const SceneEdit& edit) {
  EditResult result = applyEdit(m_scene, m_positions, edit);
  if (result.applied()) post(toEdit(edit));
  return result;
}

bool SceneDocument::applyAll(const std::vector<SceneEdit>& edits, const std::vector<SceneEdit>& inverses) {
  for (std::size_t i = 0; i < edits.size(); ++i) {
    const EditResult result = apply(edits[i]);
    if (result.applied()) continue;
    for (std::size_t j = i; j-- > 0;) apply(inverses[j]);
    Q_EMIT editRefused(QString::fromStdString(result.reason));
    return false;
  }
  return true;
}

bool SceneDocument::setTransforms(const ObjectTransforms& transforms) {
  std::vector<SceneEdit> edits, inverses;
  ObjectIds ids;
  for (const ObjectTransform& t : transforms) {
    const SceneObject* o = object(t.id);
    if (!o) continue;
    const Transform& now = o->transform;
    if (t.transform.translation != now.translation) {
      edits.push_back(edit::Move{t.id, t.transform.translation});
      inverses.push_back(edit::Move{t.id, now.translation});
    }
    if (t.transform.rotation != now.rotation) {
      edits.push_back(edit::Rotate{t.id, t.transform.rotation});
      inverses.push_back(edit::Rotate{t.id, now.rotation});
    }
    if (t.transform.scale != now.scale) {
      edits.push_back(edit::Scale{t.id, t.transform.scale});
      inverses.push_back(edit::Scale{t.id, now.scale});
    }
    ids.push_back(t.id);
  }
  if (edits.empty()) return true;
  if (!applyAll(edits, inverses)) return false;
  Q_EMIT changed({DocumentChange::Kind::Transforms, ids});
  return true;
}

bool SceneDocument::insertObjects(const std::vector<PlacedObject>& objects) {
  std::vector<SceneEdit> edits, inverses;
  for (const PlacedObject& p : objects) {  // ascending: each lands where it was
    edits.emplace_back(std::in_place_type<edit::Add>, p.object, p.position);
    inverses.emplace_back(edit::Delete{p.object.id});
  }
  if (!applyAll(edits, inverses)) return false;
  Q_EMIT changed({DocumentChange::Kind::Objects, {}});
  return true;
}

bool SceneDocument::removeObjects(const std::vector<PlacedObject>& objects, std::optional<SceneObjectId> nextId) {
  std::vector<SceneEdit> edits, inverses;
  for (auto p = objects.rbegin(); p != objects.rend(); ++p) {  // descending: the worker reindexes only the tail
    const bool last = std::next(p) == objects.rend();
    edits.emplace_back(edit::Delete{p->object.id, last ? nextId : std::nullopt});
    inverses.emplace_back(std::in_place_type<edit::Add>, p->object, p->position);
  }
  if (!applyAll(edits, inverses)) return false;
  ObjectIds kept;
  for (SceneObjectId id : m_selection)
    if (m_positions.find(id)) kept.push_back(id);
  Q_EMIT changed({DocumentChange::Kind::Objects, {}});
  if (kept != m_selection) setSelection(kept);
  return true;
}

bool SceneDocument::applyOne(const SceneEdit& edit, const DocumentChange& change) {
  if (!applyAll({edit}, {})) return false;
  Q_EMIT changed(change);
  return true;
}

bool SceneDocument::addMesh(const MeshResource& mesh) {
  return applyOne(edit::AddMesh{mesh}, {DocumentChange::Kind::Objects, {}});
}

bool SceneDocument::removeLastMesh() { return applyOne(edit::RemoveLastMesh{}, {DocumentChange::Kind::Objects, {}}); }

bool SceneDocument::rename(SceneObjectId id, const std::string& name) {
  return applyOne(edit::Rename{id, name}, {DocumentChange::Kind::ObjectData, {id}});
}

bool SceneDocument::setMaterial(std::uint32_t index, const Material& material) {
  return applyOne(edit::SetMaterial{index, material}, {DocumentChange::Kind::Materials, {}});
}

bool SceneDocument::setSettings(const SceneSettings& settings) {
  return applyOne(edit::SwitchAccel{settings.accel, settings.accelSettings}, {DocumentChange::Kind::Settings, {}});
}

bool SceneDocument::setRenderOptions(const RenderOptions& options) {
  try {
    checkRenderOptions(options);
  } catch (const std::exception& e) {
    Q_EMIT editRefused(QString::fromUtf8(e.what()));
    return false;
  }
  m_renderOptions = options;
  post(edit::SetRenderOptions{sessionRenderOptions()});
  Q_EMIT changed({DocumentChange::Kind::RenderOptions, {}});
  return true;
}

RenderOptions SceneDocument::sessionRenderOptions() const {
  RenderOptions options = m_renderOptions;
  options.width = m_renderWidth;
  options.height = m_renderHeight;
  if (m_costView) options.mode = RenderMode::Cost;
  options.previews = options.previews && m_previews;
  return options;
}

void SceneDocument::setRenderSize(int width, int height) {
  width = std::clamp(width, 1, kMaxRenderSide);
  height = std::clamp(height, 1, kMaxRenderSide);
  if (width == m_renderWidth && height == m_renderHeight) return;
  m_renderWidth = width;
  m_renderHeight = height;
  post(edit::SetRenderOptions{sessionRenderOptions()});
}

void SceneDocument::setCostView(bool on) {
  if (on == m_costView) return;
  m_costView = on;
  post(edit::SetRenderOptions{sessionRenderOptions()});
}

void SceneDocument::setPreviews(bool on) {
  if (on == m_previews) return;
  m_previews = on;
  post(edit::SetRenderOptions{sessionRenderOptions()});
}

bool SceneDocument::setCamera(const Camera& camera) {
  return applyOne(edit::SetCamera{camera}, {DocumentChange::Kind::Camera, {}});
}

const SceneObject* SceneDocument::object(SceneObjectId id) const {
  const auto at = m_positions.find(id);
  return at ? &m_scene.objects[*at] : nullptr;
}

std::vector<PlacedObject> SceneDocument::placed(const ObjectIds& ids) const {
  std::vector<PlacedObject> out;
  for (SceneObjectId id : ids)
    if (const auto at = m_positions.find(id)) out.push_back({*at, m_scene.objects[*at]});
  std::sort(out.begin(), out.end(),
            [](const PlacedObject& a, const PlacedObject& b) { return a.position < b.position; });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const PlacedObject& a, const PlacedObject& b) { return a.position == b.position; }),
            out.end());
  return out;
}

void SceneDocument::setSelection(ObjectIds ids) {
  std::erase_if(ids, [&](SceneObjectId id) { return !m_positions.find(id); });
  if (ids == m_selection) return;
  m_selection = std::move(ids);
  post(edit::Select{m_selection.empty() ? std::nullopt : std::optional<SceneObjectId>(m_selection.front())});
  Q_EMIT selectionChanged(m_selection);
}

void SceneDocument::selectAll() {
  ObjectIds all;
  for (const SceneObject& o : m_scene.objects) all.push_back(o.id);
  setSelection(std::move(all));
}

void SceneDocument::replace(Scene scene, QString filePath) {
  ObjectPositions positions(scene);  // throws for a scene with an id twice, before anything changes
  m_undoStack.clear();
  m_scene = std::move(scene);
  m_positions = std::move(positions);
  m_filePath = std::move(filePath);
  m_selection.clear();
  post(edit::LoadScene{std::make_shared<const Scene>(m_scene)});
  post(edit::Select{});
  Q_EMIT selectionChanged(m_selection);
  Q_EMIT changed({DocumentChange::Kind::Reset, {}});
  Q_EMIT filePathChanged(m_filePath);
  Q_EMIT modifiedChanged(false);
}

void SceneDocument::saveAs(const QString& filePath) {
  saveProject(m_scene, filePath.toStdString());
  m_undoStack.setClean();
  if (filePath != m_filePath) {
    m_filePath = filePath;
    Q_EMIT filePathChanged(m_filePath);
  }
}

}  // namespace hgrid::studio
