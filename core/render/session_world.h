// What a RenderSession's worker renders (render_session.h): its scene, the
// geometry derived from it and the acceleration structure over it, kept in
// step by scene edits in constant time per object.
//
// Every scene edit goes through applyEdit (scene/scene_edit.h), the same
// function the studio's document calls, so the two scenes agree edit for
// edit, refusals included; the world writes no scene field itself. It marks
// the object an edit changed; flush() then brings each marked object's
// shape to the geometry and the structure once (insert, or set + update)
// and commits. So several moves, scales and rotations of one object before
// a flush cost one structure update: that is the coalescing. A delete
// reaches the structure at once (an object added since the last flush never
// reached it); an edit aimed at an object that is not there is dropped.
// Objects are found by id through a hash table (ObjectPositions). The scene
// keeps the document's object order, so a delete or an add before the end
// shifts the objects behind it: their positions and the geometry's
// objectIndex are fixed from EditResult::firstMoved on, which is the tail
// only (the document deletes several objects from the last one down). Apart
// from that, only load and switch, which rebuild, are linear in the scene.
//
// The live igrid / hgrid does not rebuild itself below kLiveStretchLimit:
// rebuildDue() says when the logical box has outgrown the scene's threshold,
// and the session rebuilds a second structure in the background
// (background_rebuild.h). While one runs, every geometry change is also
// appended to the log the rebuild replays before swapIn(). Geometry ids are
// never reused, so adds and deletes leave dead rows in every per-id table:
// compactionDue() says when they outnumber the live objects (by
// kCompactionSlack), and the same background rebuild, which copies only the
// live objects under new ids, compacts them; swapIn() translates the world's
// ids.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "accel/accelerator.h"
#include "render/session_edit.h"
#include "scene/scene.h"
#include "scene/scene_edit.h"
#include "scene/scene_shapes.h"

namespace hgrid {

// One change of the geometry, as the background rebuild replays it.
struct GeometryChange {
  enum class Kind { Add, Set, Remove } kind = Kind::Add;
  GeometryId id = 0;
  Shape shape;  // Add, Set
};

// Dead geometry ids (deleted objects' ids, never reused) may outnumber the
// live ones by this many before a background rebuild compacts them.
inline constexpr std::size_t kCompactionSlack = 1024;

enum class EditOutcome {
  Applied,    // changed the scene
  Coalesced,  // changed an object already changed since the last flush
  Dropped,    // aimed at an object that is not there (EditResult::Status::Missing)
  Ignored,    // not a scene edit (render options, requests): the caller's
};

// How far the live igrid / hgrid may stretch before it rebuilds itself at
// once, at the commit of the edit that stretched it: the logical over the
// physical diagonal. A ray walks the logical grid cell by cell, so an object
// moved 1e20 away would make every walk 1e20 cells long (a pass that never
// ends, found by fuzz_edits) while the background rebuild is still running.
// Far above any threshold the session's rebuild uses (2 by default).
inline constexpr float kLiveStretchLimit = 1024.0f;

// The structure a world renders with, given the scene's settings: the live
// igrid / hgrid rebuilds itself only past kLiveStretchLimit, whatever the
// scene's threshold (the session rebuilds in the background at that one).
std::unique_ptr<Accelerator> makeLiveAccelerator(const SceneSettings& settings);

class SessionWorld {
 public:
  // Builds the geometry and the structure; throws InvalidGeometry naming the
  // object, or std::invalid_argument, for a scene it cannot hold (a bad
  // camera or settings, an id twice).
  explicit SessionWorld(Scene scene);

  // Applies a scene edit by applyEdit, or a load. Throws
  // std::invalid_argument with applyEdit's reason, changing nothing, for an
  // edit it refuses (a non-finite value, an add of an id in use, a material
  // past the end); a load that throws keeps the old scene. A switch flushes
  // first; a load drops what is pending. The session's commands: Ignored.
  EditOutcome apply(const Edit& edit);
  // Brings the marked objects' shapes (made from the scene now) to the
  // geometry and structure, then commits. applyEdit checked each shape, so
  // nothing is refused.
  void flush();

  // Geometry and structure made again from the scene (after a failure
  // half way through a flush).
  void rebuild() { rebuildAll(Scene(m_scene)); }

  const Scene& scene() const { return m_scene; }
  const SceneGeometryView& view() const { return *m_view; }
  const Accelerator& accel() const { return *m_accel; }
  bool pendingFlush() const { return !m_marked.empty(); }

  std::optional<GeometryId> geometryIdOf(SceneObjectId id) const;
  std::optional<SceneObjectId> sceneObjectOf(GeometryId geometryId) const;

  // The threshold of the scene's settings is passed by the live structure.
  bool rebuildDue() const;
  // Deleted objects' ids outnumber the live ones by more than kCompactionSlack.
  bool compactionDue() const;
  // While a rebuild runs: geometry changes are appended here (nullptr: not).
  void setChangeLog(std::vector<GeometryChange>* log) { m_log = log; }
  // A rebuilt view and structure for the same objects (the log replayed),
  // under new ids: newIds[old] (BackgroundRebuild::Result).
  void swapIn(std::unique_ptr<SceneGeometryView> view, std::unique_ptr<Accelerator> accel,
              const std::vector<GeometryId>& newIds);

 private:
  struct Marked {
    SceneObjectId id = 0;
    bool live = true;  // false: deleted before the flush
  };

  // Scene, geometry, structure and positions for a whole scene, all or nothing.
  void rebuildAll(Scene scene);
  EditOutcome applyScene(const SceneEdit& edit);
  EditOutcome mark(SceneObjectId id);  // Applied on first mark, then Coalesced
  void erase(SceneObjectId id);        // from the structure and the marks: gone from the scene
  void reindexFrom(std::size_t first);  // objectIndex of the objects from scene index `first` on
  void switchAccel(const SceneSettings& before);
  void record(GeometryChange change);

  Scene m_scene;
  ObjectPositions m_positions;  // id -> index in m_scene.objects, kept by applyEdit
  std::unique_ptr<SceneGeometryView> m_view;
  std::unique_ptr<Accelerator> m_accel;
  std::unordered_map<SceneObjectId, GeometryId> m_geometryIds;  // objects flushed to the geometry
  std::vector<Marked> m_marked;                               // in first-mark order
  std::unordered_map<SceneObjectId, std::size_t> m_markedAt;  // id -> index in m_marked
  std::vector<GeometryChange>* m_log = nullptr;
  bool m_uncommitted = false;  // a delete reached the structure since the last commit
};

}  // namespace hgrid
