// What a RenderSession publishes (render_session.h): a Frame (the image, the
// camera it was traced with, the figures of the pass and the session, the
// grids' per-level counts and overlay) and its figures without the image, a
// FrameSample, as the session's ring of the last kFrameSamples keeps them.
// Plain data, apart from the session, so that what shows a frame (the
// viewport, the charts) needs no more than this.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "accel/accelerator.h"
#include "render/image.h"
#include "scene/scene.h"

namespace hgrid {

using SessionClock = std::chrono::steady_clock;

inline double millisecondsBetween(SessionClock::time_point from, SessionClock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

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
inline FrameSample sampleOf(const Frame& frame) {
  return {frame.number, frame.publishedAt, frame.samplesPerPixel, frame.blockSize,
          frame.playing, frame.animationTime, frame.stats};
}

inline constexpr std::size_t kFrameSamples = 1024;  // frames samplesSince() can look back

}  // namespace hgrid
