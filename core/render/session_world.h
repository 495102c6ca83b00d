// What a RenderSession's worker renders (render_session.h): its scene, the
// geometry derived from it and the acceleration structure over it, kept in
// step by scene edits in constant time per object.
//
// Edits change the scene's fields at once and mark the object; flush() then
// brings each marked object's shape to the geometry and the structure once
// (insert, or set + update) and commits. So several moves, scales and
// rotations of one object before a flush cost one structure update: that is
// the coalescing. A delete reaches the structure at once (an object added
// since the last flush never reached it); an edit aimed at an object that is
// not there is dropped. Ids map to scene slots through a hash table and the
// scene's arrays lose an object by swap-remove, so nothing is linear in the
// scene's size except load and switch, which rebuild.
//
// The live igrid / hgrid never rebuilds itself (its threshold is infinite):
// rebuildDue() says when the logical box has outgrown the scene's threshold,
// and the session rebuilds a second structure in the background
// (background_rebuild.h). While one runs, every geometry change is also
// appended to the log the rebuild replays before swapIn().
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

namespace hgrid {

// One change of the geometry, as the background rebuild replays it.
struct GeometryChange {
  enum class Kind { Add, Set, Remove } kind = Kind::Add;
  ObjectId id = 0;
  Shape shape;  // Add, Set
};

enum class EditOutcome {
  Applied,    // changed the scene
  Coalesced,  // changed an object already changed since the last flush
  Dropped,    // aimed at an object that is not there
  Ignored,    // not a scene edit (render options, requests): the caller's
};

// The structure a world renders with, given the scene's settings: the live
// igrid / hgrid with an infinite threshold (the session rebuilds instead).
std::unique_ptr<Accelerator> makeLiveAccelerator(const SceneSettings& settings);

class SessionWorld {
 public:
  // Builds the geometry and the structure; throws InvalidGeometry naming the
  // object for a scene it cannot hold.
  explicit SessionWorld(Scene scene);

  // Applies a scene edit (session_edit.h). Throws InvalidGeometry or
  // std::invalid_argument, changing nothing, for an edit the scene rejects
  // (a non-finite value, an add of an id in use, a material past the end);
  // a load that throws keeps the old scene. A switch flushes first; a load
  // drops what is pending.
  EditOutcome apply(const Edit& edit);
  // Brings the marked objects to the geometry and structure, then commits.
  // Shapes were checked when the edits were applied, so nothing is refused.
  void flush();

  // Geometry and structure made again from the scene (after a failure
  // half way through a flush).
  void rebuild() { rebuildAll(Scene(m_scene)); }

  const Scene& scene() const { return m_scene; }
  const SceneGeometryView& view() const { return *m_view; }
  const Accelerator& accel() const { return *m_accel; }
  bool pendingFlush() const { return !m_marked.empty(); }

  std::optional<ObjectId> geometryIdOf(SceneObjectId id) const;
  std::optional<SceneObjectId> objectIdOf(ObjectId geometryId) const;

  // The threshold of the scene's settings is passed by the live structure.
  bool rebuildDue() const;
  // While a rebuild runs: geometry changes are appended here (nullptr: not).
  void setChangeLog(std::vector<GeometryChange>* log) { m_log = log; }
  // A rebuilt view and structure for the same geometry (the log replayed).
  void swapIn(std::unique_ptr<SceneGeometryView> view, std::unique_ptr<Accelerator> accel);

 private:
  struct Slot {
    std::uint32_t index = 0;            // into m_scene.objects
    std::optional<ObjectId> geometry;   // none until its first flush
  };
  struct Marked {
    SceneObjectId id = 0;
    Shape shape;  // the object's shape after its latest edit
    bool live = true;  // false: deleted before the flush
  };

  // Scene, geometry, structure and slots for a whole scene, all or nothing.
  void rebuildAll(Scene scene);
  // The object's transform changed by `change`: its new shape checked and
  // marked for the flush, or the transform put back and the error thrown.
  template <class Change>
  EditOutcome changeTransform(SceneObjectId id, Change&& change);
  EditOutcome mark(SceneObjectId id, Shape shape);  // Applied on first mark, then Coalesced
  EditOutcome add(const SceneObject& object);
  EditOutcome erase(SceneObjectId id);
  void switchAccel(const SceneSettings& settings);
  void record(GeometryChange change);

  Scene m_scene;
  std::unique_ptr<SceneGeometryView> m_view;
  std::unique_ptr<Accelerator> m_accel;
  std::unordered_map<SceneObjectId, Slot> m_slots;
  std::vector<Marked> m_marked;                        // in first-mark order
  std::unordered_map<SceneObjectId, std::size_t> m_markedAt;  // id -> index in m_marked
  std::vector<GeometryChange>* m_log = nullptr;
  bool m_uncommitted = false;  // a delete reached the structure since the last commit
};

// Throws std::invalid_argument naming the problem for a camera no image can
// be made with (non-finite, eye at the target, up along the view, field of
// view outside (0, 180) degrees).
void checkCamera(const Camera& camera);

}  // namespace hgrid
