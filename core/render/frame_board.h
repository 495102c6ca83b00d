// Where a RenderSession's worker publishes its frames (render_session.h):
// latest-wins, the latest Frame swapped in under a lock any reader takes for
// a pointer copy, and every frame's figures in a ring of the last
// kFrameSamples, so a reader that misses frames still sees each one's
// figures. It also gathers what the next frame carries besides the worker's
// state: the error text since the last frame (rejected edits, a failed pass)
// and the post times of the edits it is the first to show.
//
// latest() and samplesSince() are thread-safe; the rest is the worker's.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "render/frame.h"

namespace hgrid {

class FrameBoard {
 public:
  static constexpr std::size_t kSpareFrames = 3;

  std::shared_ptr<const Frame> latest() const;
  // The figures of the frames published after frame `afterNumber`, oldest
  // first, at most the last kFrameSamples.
  std::vector<FrameSample> samplesSince(std::uint64_t afterNumber) const;

  // "source: what", after those before it since the last frame.
  void addError(std::string_view source, std::string_view what);
  // A batch of edits posted between these times was applied: the next frame shows them.
  void editsApplied(SessionClock::time_point oldestPostedAt, SessionClock::time_point newestPostedAt);

  // A new frame with the next number, published now. It is a frame
  // published before that its last reader has let go, when there is one:
  // its image's storage is reused (ProgressiveRenderer::imageInto), as a
  // new image of a megapixel costs page faults worth several passes.
  std::shared_ptr<Frame> next();
  // Gives the frame from next() the error text and the edit latencies since
  // the last frame, and publishes it.
  void publish(std::shared_ptr<Frame> frame);

 private:
  mutable std::mutex m_mutex;
  std::shared_ptr<const Frame> m_frame;
  // Where a frame goes when its last holder lets go, on whatever thread
  // that is, for next() to reuse; shared with the frames' deleters, as a
  // reader may hold a frame past the board's end.
  struct SpareFrames {
    SpareFrames() { frames.reserve(kSpareFrames); }  // a deleter's push_back never allocates
    std::mutex mutex;
    std::vector<std::unique_ptr<Frame>> frames;  // at most kSpareFrames
  };
  std::shared_ptr<SpareFrames> m_spare = std::make_shared<SpareFrames>();
  std::vector<FrameSample> m_samples = std::vector<FrameSample>(kFrameSamples);  // frame n at n % kFrameSamples

  // The worker's own.
  std::uint64_t m_count = 0;
  std::string m_errors;
  bool m_unshown = false;  // edits applied since the last frame
  SessionClock::time_point m_oldestUnshown, m_newestUnshown;
};

}  // namespace hgrid
