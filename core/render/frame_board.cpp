#include "render/frame_board.h"

#include <algorithm>
#include <utility>

namespace hgrid {

std::shared_ptr<const Frame> FrameBoard::latest() const {
  std::lock_guard lock(m_mutex);
  return m_frame;
}

std::vector<FrameSample> FrameBoard::samplesSince(std::uint64_t afterNumber) const {
  std::lock_guard lock(m_mutex);
  const std::uint64_t newest = m_frame ? m_frame->number : 0;
  const std::uint64_t first = std::max(afterNumber + 1, newest >= kFrameSamples ? newest - kFrameSamples + 1 : 1);
  std::vector<FrameSample> samples;
  if (first <= newest) samples.reserve(newest - first + 1);
  for (std::uint64_t n = first; n <= newest; ++n) samples.push_back(m_samples[n % kFrameSamples]);
  return samples;
}

void FrameBoard::addError(std::string_view source, std::string_view what) {
  if (!m_errors.empty()) m_errors += "; ";
  m_errors.append(source).append(": ").append(what);
}

void FrameBoard::editsApplied(SessionClock::time_point oldestPostedAt, SessionClock::time_point newestPostedAt) {
  if (!m_unshown) m_oldestUnshown = oldestPostedAt;
  m_newestUnshown = newestPostedAt;
  m_unshown = true;
}

std::shared_ptr<Frame> FrameBoard::next() {
  std::unique_ptr<Frame> reused;
  {
    std::lock_guard lock(m_spare->mutex);
    if (!m_spare->frames.empty()) {
      reused = std::move(m_spare->frames.back());
      m_spare->frames.pop_back();
    }
  }
  if (reused) {
    Image image = std::move(reused->image);
    *reused = Frame{};
    reused->image = std::move(image);
  } else {
    reused = std::make_unique<Frame>();
  }
  std::shared_ptr<Frame> frame(reused.release(), [spare = m_spare](Frame* done) {
    std::unique_ptr<Frame> owned(done);
    std::lock_guard lock(spare->mutex);
    if (spare->frames.size() < kSpareFrames) spare->frames.push_back(std::move(owned));
  });
  frame->publishedAt = SessionClock::now();
  frame->number = ++m_count;
  return frame;
}

void FrameBoard::publish(std::shared_ptr<Frame> frame) {
  frame->error = std::exchange(m_errors, {});
  SessionStats& stats = frame->stats;
  stats.editLatencyMs = m_unshown ? millisecondsBetween(m_oldestUnshown, frame->publishedAt) : 0.0;
  stats.newestEditLatencyMs = m_unshown ? millisecondsBetween(m_newestUnshown, frame->publishedAt) : 0.0;
  m_unshown = false;
  std::shared_ptr<const Frame> previous;  // let go outside the lock: it may go to the spares
  std::lock_guard lock(m_mutex);
  m_samples[frame->number % kFrameSamples] = sampleOf(*frame);
  previous = std::exchange(m_frame, std::move(frame));
}

}  // namespace hgrid
