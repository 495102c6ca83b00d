// The engine of the interactive viewport (design.md, "Data flow"): one
// long-lived worker thread that owns its copy of the scene, the acceleration
// structure and the film, consumes a thread-safe edit queue and renders
// progressively. No Qt; the studio wraps it.
//
// * post() never waits on rendering: it queues the edit and raises the
//   cancel flag the pass checks before each tile, so a new edit cuts the pass
//   short and is visible one preview pass later. The first pass after a
//   restart (the coarsest preview) is never cut short: under a stream of
//   edits (a drag) every frame would be cancelled otherwise.
// * Between passes the worker drains the queue as one batch: moves, scales
//   and rotations of one object coalesce into one change (into its add, when
//   it was added in the same batch), an edit aimed at an object deleted
//   earlier in the batch is dropped, and the rest is applied by the
//   document's own applyEdit (scene/scene_edit.h) in constant time per
//   object (found by id in a hash table, geometry set + update); the scene
//   keeps the document's object order, so a delete or an add before the end
//   also renumbers the objects behind it. A batch that changes the scene
//   restarts the progressive schedule; a camera-only batch restarts it
//   without touching the structure. Requests (pick, snapshot) are barriers:
//   nothing coalesces across them.
// * Frames are published latest-wins: after each finished pass the worker
//   swaps in a new Frame; latestFrame() returns it, and the optional onFrame
//   callback (called on the worker: it must only notify, e.g. post a queued
//   Qt signal) says there is one. A slow reader misses frames, never slows
//   the worker.
// * Background rebuild, double-buffered, as the paper's conclusion suggests:
//   the live igrid / hgrid does not rebuild itself (unless stretched past
//   kLiveStretchLimit, session_world.h); when its logical diagonal
//   passes the rebuild threshold times the physical one, a copy of the
//   geometry is built into a second structure on another thread while
//   rendering goes on with the first. Edits that arrive meanwhile are applied
//   to the first and logged; when the second is built the log is replayed on
//   it, and the two swap between passes (no frame is traced against a
//   half-built structure; the film stays, as the image does not change).
//   The same rebuild runs when deleted objects' ids outnumber the live ones
//   (session_world.h): its copy holds the live objects only, so the per-id
//   tables stay in proportion to the scene however many adds and deletes.
// * Playing advances the scene's motion paths: after each full-resolution
//   pass the worker posts the moves for the current animation time to its
//   own queue, so they take the same path as the user's edits (previews are
//   skipped while playing). A frame carries the time its objects are at;
//   pausing keeps that time, so playing again goes on from what is shown.
//   A load stops playing: a new scene starts paused at time 0.
// * Figures for charts: every frame's figures (FrameSample, no image) also
//   go into a ring of the last kFrameSamples, which samplesSince() reads, so
//   a reader that misses frames still sees every frame's figures. The grids'
//   per-level counts ride on each frame at O(levels) (levelStats()), never
//   O(cells).
// * Errors are values: an edit applyEdit refuses (a NaN, an unknown mesh, a
//   material past the end) and a bad render size are not applied, are
//   counted in editsRejected, and their reasons ride on the next frame;
//   an exception in a pass publishes an error frame with the last image, and
//   the worker waits for the next edit; any other failure (out of memory)
//   makes the structure again from the scene and is published the same way.
//   The destructor cancels the pass (the first one too) and joins both
//   threads.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "accel/accelerator.h"
#include "render/image.h"
#include "render/progressive_renderer.h"
#include "render/session_edit.h"
#include "scene/scene.h"

namespace hgrid {

using SessionClock = std::chrono::steady_clock;

struct SessionStats {
  // Post to publication of the oldest edit first shown by this frame (0 when
  // the frame shows no new edit), and of the newest.
  double editLatencyMs = 0.0;
  double newestEditLatencyMs = 0.0;
  double updateMs = 0.0;  // applying the last batch of edits to scene and structure
  double traceMs = 0.0;   // the pass of this frame
  double mraysPerSecond = 0.0;
  std::uint64_t rays = 0;  // traced by the pass
  std::uint64_t rebuilds = 0;          // background rebuilds swapped in
  std::uint64_t compactions = 0;       // of those, the ones started for dead ids, not for the box
  std::uint64_t passesCancelled = 0;   // cut short by a new edit
  bool rebuildRunning = false;
  float logicalOverPhysicalDiagonal = 1.0f;
  std::uint64_t editsPosted = 0, editsApplied = 0, editsCoalesced = 0, editsDropped = 0, editsRejected = 0;
  // Posted items that are no scene edit but a command to the session (render
  // options, play, select, overlay, pick, snapshot). Once the session is
  // idle, posted = applied + coalesced + dropped + rejected + commands.
  std::uint64_t editsCommands = 0;
  std::size_t objects = 0;
  // Ids in the live geometry's per-object tables: the live objects and the
  // deleted ones whose ids are not reused (scene_geometry.h).
  std::size_t geometryIds = 0;

  bool operator==(const SessionStats&) const = default;
};

struct Frame {
  std::uint64_t number = 0;  // publication count, from 1
  SessionClock::time_point publishedAt;
  Image image;               // displayable (see ProgressiveRenderer::image)
  Camera camera;             // the image's: overlays are projected with it
  int samplesPerPixel = 0;
  int blockSize = 1;         // 8, 4, 2 for a preview, 1 for a full pass
  bool converged = false;    // the target spp is reached
  std::uint64_t editSeq = 0;  // every edit posted with a sequence number <= this is shown
  SessionStats stats;
  bool playing = false;        // the motion paths are playing
  float animationTime = 0.0f;  // seconds: the motion paths' time the objects are at
  std::vector<LevelStats> levels;  // the structure's levelStats(): grids only, [0] = leaves
  std::shared_ptr<const GridOverlay> overlay;  // when enabled and the structure is a grid
  std::string error;  // edits rejected since the last frame, or the pass's exception
  bool failed = false;  // the pass threw: image is the last good one
};

// A frame's figures without its image, as samplesSince() keeps them.
struct FrameSample {
  std::uint64_t number = 0;
  SessionClock::time_point publishedAt;
  int samplesPerPixel = 0;
  int blockSize = 1;
  bool playing = false;
  float animationTime = 0.0f;
  SessionStats stats;

  bool operator==(const FrameSample&) const = default;
};
FrameSample sampleOf(const Frame& frame);

inline constexpr std::size_t kFrameSamples = 1024;  // frames samplesSince() can look back

struct SessionOptions {
  std::function<void()> onFrame;  // on the worker after each publication; must not block
  int threads = 0;                // tracing threads; 0 = all cores
  // Tests: called on the rebuild thread once the second structure is built,
  // before the worker may swap it in (edits posted meanwhile are replayed).
  std::function<void()> beforeRebuildSwap;
  // Tests: called on the worker before each pass; what it throws fails the pass.
  std::function<void()> beforePass;
};

class RenderSession {
 public:
  // Throws InvalidGeometry or std::invalid_argument (naming the problem) for
  // a scene or options it cannot render; nothing is started then.
  RenderSession(Scene scene, RenderOptions render, SessionOptions options = {});
  ~RenderSession();
  RenderSession(const RenderSession&) = delete;
  RenderSession& operator=(const RenderSession&) = delete;

  // Thread-safe, never waits on rendering. Returns the edit's sequence
  // number (from 1, in posting order over all threads).
  std::uint64_t post(Edit edit);
  // post(Pick) and post(Snapshot) with futures.
  std::future<std::optional<SceneObjectId>> pick(int x, int y);
  std::future<Scene> snapshot();

  std::shared_ptr<const Frame> latestFrame() const;
  // The figures of the frames published after frame `afterNumber`, oldest
  // first: all of them while they are among the last kFrameSamples, else
  // the last kFrameSamples. Thread-safe; copies under the lock the worker
  // takes once per frame.
  std::vector<FrameSample> samplesSince(std::uint64_t afterNumber) const;
  // Blocks until every edit posted so far is applied, the render has reached
  // its spp (or failed), nothing moves (paused, or no motion path has its
  // object) and no rebuild runs; returns the frame then, or nullptr after
  // the timeout.
  std::shared_ptr<const Frame> waitUntilIdle(std::chrono::milliseconds timeout);

 private:
  struct Worker;
  std::unique_ptr<Worker> m_worker;
};

}  // namespace hgrid
