// The studio's document (Tiled's shape: a model with no widgets). It owns
// the editor-side Scene, the render options, the selection, the file path,
// and the undo stack whose clean state is the modified flag. The scene
// changes only through apply(), which calls the engine's applyEdit (the one
// place an edit's meaning is written, shared with the render session's
// worker) and posts the applied edit to the session, so the two never
// disagree; the GUI thread never waits on the worker. Undo commands
// (document_commands.h) call the setters below; one changed() signal tells
// the docks and the viewport what to refresh.
#pragma once

#include <QObject>
#include <QString>
#include <QUndoStack>

#include <functional>
#include <optional>
#include <vector>

#include "render/progressive_renderer.h"
#include "render/session_edit.h"
#include "scene/scene_edit.h"
#include "studio_types.h"

namespace hgrid::studio {

struct DocumentChange {
  enum class Kind {
    Reset,       // a new scene: everything
    Objects,     // objects added, removed or reordered
    Transforms,  // the transforms of `ids`
    ObjectData,  // the names or materials of `ids`
    Materials,
    Camera,
    Settings,  // the structure and its settings
    RenderOptions,
  };
  Kind kind = Kind::Reset;
  ObjectIds ids;
};

// An object and where it sits (or sat) in the document's order.
struct PlacedObject {
  std::size_t position = 0;
  SceneObject object;
};

class SceneDocument : public QObject {
  Q_OBJECT

 public:
  explicit SceneDocument(Scene scene, QString filePath = {}, QObject* parent = nullptr);

  const Scene& scene() const { return m_scene; }
  const RenderOptions& renderOptions() const { return m_renderOptions; }
  QUndoStack* undoStack() { return &m_undoStack; }
  const QString& filePath() const { return m_filePath; }
  QString displayName() const;  // the file's name, or the scene's for an unsaved one
  bool isModified() const { return !m_undoStack.isClean(); }

  // Where applied edits go (the session's post); none until set.
  void setPoster(std::function<void(Edit)> post) { m_post = std::move(post); }

  // The one way the scene changes: applyEdit, then the edit is posted.
  EditResult apply(const SceneEdit& edit);

  // What the undo commands call; each is all or nothing and emits changed().
  // False (nothing changed, editRefused emitted) when an edit is refused.
  bool setTransforms(const ObjectTransforms& transforms);
  bool insertObjects(const std::vector<PlacedObject>& objects);  // in ascending position
  // The same list; `nextId` (the undo of an add) gives the id counter back.
  bool removeObjects(const std::vector<PlacedObject>& objects, std::optional<SceneObjectId> nextId = std::nullopt);
  bool addMesh(const MeshResource& mesh);  // appended to the scene's meshes
  bool removeLastMesh();
  bool rename(SceneObjectId id, const std::string& name);
  bool setMaterial(std::uint32_t index, const Material& material);
  bool setSettings(const SceneSettings& settings);
  bool setRenderOptions(const RenderOptions& options);
  bool setCamera(const Camera& camera);  // also how the viewport moves it: not an undo step

  // What the session renders: the render options with the viewport's size,
  // the cost mode while the cost overlay is on, and no previews when the
  // preference turns them off. None of these is an undo step.
  RenderOptions sessionRenderOptions() const;
  void setRenderSize(int width, int height);
  void setCostView(bool on);
  void setPreviews(bool on);

  // The objects of `ids` with their positions, in ascending position.
  std::vector<PlacedObject> placed(const ObjectIds& ids) const;
  std::optional<std::size_t> positionOf(SceneObjectId id) const { return m_positions.find(id); }
  const SceneObject* object(SceneObjectId id) const;  // constant time; null when not there

  const ObjectIds& selection() const { return m_selection; }
  void setSelection(ObjectIds ids);  // unknown ids are left out
  void selectAll();                  // every object, in the scene's order

  // New / Open: a new scene and path, the undo history cleared, posted as a load.
  void replace(Scene scene, QString filePath);
  // Marks the document modified with no undo step to go back to (a
  // recovered scene differs from its file, but has no history).
  void markModified() { m_undoStack.resetClean(); }
  // Saves atomically (the engine's writer) and marks the stack clean; throws
  // ProjectError naming the file, leaving the document modified.
  void saveAs(const QString& filePath);

 Q_SIGNALS:
  void changed(const hgrid::studio::DocumentChange& change);
  void selectionChanged(const hgrid::studio::ObjectIds& ids);
  void modifiedChanged(bool modified);
  void filePathChanged(const QString& filePath);
  void editRefused(const QString& reason);

 private:
  // Applies `edits` in order; when one is refused, applies the inverses of
  // those already applied (in reverse) and reports the refusal.
  bool applyAll(const std::vector<SceneEdit>& edits, const std::vector<SceneEdit>& inverses);
  bool applyOne(const SceneEdit& edit, const DocumentChange& change);  // then `change` is emitted
  void post(Edit edit);

  Scene m_scene;
  ObjectPositions m_positions;
  RenderOptions m_renderOptions;
  int m_renderWidth = 512, m_renderHeight = 512;
  bool m_costView = false;
  bool m_previews = true;
  QString m_filePath;
  ObjectIds m_selection;
  QUndoStack m_undoStack;
  std::function<void(Edit)> m_post;
};

}  // namespace hgrid::studio
