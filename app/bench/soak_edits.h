// The random edits of the soak suite (suite_soak.cpp). Each posting thread
// draws its edits from a SoakEditStream of its own, which decides only from
// its seed and what it drew before, never from the session or the other
// thread. So the oracle draws the very same edits again from streams with the
// same seeds, merged in the order of the sequence numbers post() returned,
// instead of keeping a million edits in memory, which would show as the RSS
// growth the soak looks for.
//
// What a stream draws: adds of spheres and triangles in the region of the
// starting scene (some before the end of the object list), deletes, moves,
// scales, rotations, material assignments and material changes, selections
// (a session command), and edits the session must refuse (a NaN, an
// infinity, a rotation that is no unit quaternion, a material past the end,
// an id in use) or drop (an unknown id). A thread adds and deletes only its
// own objects (new ids of its residue modulo the thread count, and the
// starting objects it is given), so it knows their count and keeps it in a
// band: the scene stays bounded, and memory growth is a leak, not a bigger
// scene. Moves, scales, rotations and materials also aim at the other
// threads' ids, which their owner may be deleting at that moment.
//
// Rebuilds: now and then an object goes far out (3 to 6 diagonals of the
// starting scene's bounds, in a random direction) and comes back into the
// region returnAfter to twice that many draws later (the poster makes sure
// the session has applied the far move by then: were the two in one batch,
// they would coalesce and the structure would never see the object far), so
// the live grid's logical box outgrows its physical one and the session
// rebuilds in the background. A rebuild's physical box holds the far object
// (it is built over the geometry of the moment it starts), so the grid stays
// large after it (and fine: the cost model gives a scene clustered in a
// corner of its box up to 2^21 leaf cells, some 12 MB); a switch to the
// hierarchical grid with the other branching factor (what the studio's
// structure settings post), right after each return and now and then
// besides, builds the structure over the scene as it is, after which the
// next excursion triggers a background rebuild again. The last edit of a stream brings its far object
// back, so the final scene lies in the region.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "math/aabb.h"
#include "render/session_edit.h"
#include "scene/scene.h"

namespace hgrid::bench {

struct SoakEditCounts {
  std::uint64_t adds = 0, deletes = 0, moves = 0, farMoves = 0, returns = 0, scales = 0, rotations = 0,
                materials = 0, switches = 0, selects = 0;
  std::uint64_t refused = 0;      // values applyEdit refuses
  std::uint64_t unknownIds = 0;   // aimed at ids that never existed
  std::uint64_t otherThread = 0;  // aimed at another thread's objects
};

struct SoakStreamConfig {
  int thread = 0, threads = 2;
  std::uint64_t seed = 1;
  std::uint64_t edits = 0;  // the stream's length
  // The thread's share of the starting objects (their ids and kinds).
  std::vector<SceneObjectId> ownedIds;
  std::vector<ShapeKind> ownedKinds;
  SceneObjectId firstNewId = 0;  // the starting scene's nextId
  std::uint32_t materials = 1;   // the starting scene's material count (never changes)
  SceneSettings settings;        // the starting structure settings (switches alternate the branching)
  Aabb region;                   // where objects are added and moved
  float sceneDiagonal = 1.0f;    // of the starting scene's bounds: excursions go 3 to 6 of them out
  std::size_t minOwned = 250, maxOwned = 750;  // the band of the thread's own object count
  double farEvery = 1000.0;          // edits between excursions, on average (while none is out)
  std::uint64_t returnAfter = 1000;  // draws an excursion lasts at least
  double switchEvery = 5000.0;  // edits between structure switches, on average
};

class SoakEditStream {
 public:
  explicit SoakEditStream(SoakStreamConfig config);

  bool done() const { return m_drawn == m_config.edits; }
  Edit next();  // a scene edit or a selection; only while !done()

  const SoakEditCounts& counts() const { return m_counts; }

 private:
  double uniform(double lo, double hi);
  std::size_t below(std::size_t n);  // uniform in [0, n)
  glm::vec3 inRegion();
  glm::vec3 unitVector();
  glm::quat unitRotation();
  std::size_t ownIndex(bool deletable);  // a random own object; deletable: not the one far out
  SceneObjectId otherThreadId();
  SceneObjectId unknownId();

  Edit add();
  Edit erase();
  Edit move(SceneObjectId id);
  Edit scale(std::size_t index);
  Edit farMove();
  Edit refused();
  Edit unknown();
  Edit otherThread();
  Edit material();
  Edit switchAccel();

  SoakStreamConfig m_config;
  std::mt19937_64 m_rng;
  std::vector<SceneObjectId> m_ids;  // own objects alive, as far as this stream knows (it is the only deleter)
  std::vector<ShapeKind> m_kinds;
  std::uint64_t m_drawn = 0;
  std::uint64_t m_newIds = 0;  // own ids handed out so far
  std::optional<SceneObjectId> m_far;  // the object far out
  std::uint64_t m_returnAt = 0;        // the draw that brings it back
  bool m_switchNext = false;           // the draw after a return switches
  SoakEditCounts m_counts;
};

}  // namespace hgrid::bench
