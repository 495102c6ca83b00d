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
//   the worker (frame_board.h).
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
//   tables stay in proportion to the scene however many adds and deletes
//   (rebuild_swap.h).
// * Playing advances the scene's motion paths: after each full-resolution
//   pass the worker posts the moves for the current animation time to its
//   own queue, so they take the same path as the user's edits (previews are
//   skipped while playing). A frame carries the time its objects are at;
//   pausing keeps that time, so playing again goes on from what is shown.
//   A load stops playing: a new scene starts paused at time 0
//   (animation_clock.h).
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
#include <vector>

#include "render/frame.h"
#include "render/progressive_renderer.h"
#include "render/session_edit.h"
#include "scene/scene.h"

namespace hgrid {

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
