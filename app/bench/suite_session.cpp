// Suite `session`: edit-to-visible latency of the interactive viewport's
// engine (render/render_session.h) while the user drags a sphere. A
// RenderSession renders builtin:sphereflake with the hierarchical grid at
// 512x512 (quick: 256x256) with its previews; once the first render has
// converged, this thread posts an edit::Move of one level-1 sphere (radius
// 1/6, the one nearest the camera) every 5 ms along a circle for 10 s
// (quick: 3 s), as a mouse drag at 200 Hz would.
//
// latency of an edit = time of the first published frame whose editSeq is at
// least the edit's sequence number - the time just before post() returned it.
// The session's onFrame callback (on the worker) reads latestFrame() and
// notes the time, editSeq, block size and stats in a preallocated buffer; the
// latencies are computed after the drag. frame time = the time between two
// consecutive publications during the drag (what the viewport's refresh
// sees), not the pass's trace time, which is reported beside it. The goal is
// a p99 latency under one 60 Hz frame (16.7 ms) on two cores.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include <glm/geometric.hpp>

#include "bench/bench_suites.h"
#include "render/render_session.h"

namespace hgrid::bench {

namespace {

constexpr double kFrame60HzMs = 1000.0 / 60.0;
constexpr auto kPostInterval = std::chrono::milliseconds(5);
constexpr float kPathRadius = 0.25f;   // the drag: a circle about the sphere's place
constexpr float kPathFrequency = 0.5f;  // turns per second

struct FrameRecord {
  SessionClock::time_point at;
  std::uint64_t editSeq = 0;
  int blockSize = 1;
  double traceMs = 0.0, mraysPerSecond = 0.0, sessionLatencyMs = 0.0;
  bool failed = false;
};

// What onFrame writes from the worker: a fixed-size buffer, so recording a
// frame never allocates; frames past the end are only counted.
class FrameLog {
 public:
  explicit FrameLog(std::size_t capacity) : m_records(capacity) {}

  void record(const Frame& frame, SessionClock::time_point at) {
    std::lock_guard lock(m_mutex);
    if (m_size == m_records.size()) {
      ++m_overflow;
      return;
    }
    m_records[m_size++] = {at,
                           frame.editSeq,
                           frame.blockSize,
                           frame.stats.traceMs,
                           frame.stats.mraysPerSecond,
                           frame.stats.editLatencyMs,
                           frame.failed};
  }
  std::vector<FrameRecord> take(std::size_t& overflow) {
    std::lock_guard lock(m_mutex);
    overflow = m_overflow;
    return {m_records.begin(), m_records.begin() + std::ptrdiff_t(m_size)};
  }

 private:
  std::mutex m_mutex;
  std::vector<FrameRecord> m_records;
  std::size_t m_size = 0, m_overflow = 0;
};

struct PostRecord {
  std::uint64_t seq = 0;
  SessionClock::time_point at;
};

// The sphereflake's level-1 sphere (radius 1/6) nearest the camera: always
// in view, and large enough that its move changes many pixels.
const SceneObject& draggedSphere(const Scene& scene) {
  const SceneObject* best = nullptr;
  float bestDistance = 0.0f;
  for (const SceneObject& o : scene.objects) {
    if (o.kind != ShapeKind::Sphere || std::abs(o.transform.scale.x - 1.0f / 6.0f) > 1e-3f) continue;
    const float d = glm::length(o.transform.translation - scene.camera.from);
    if (!best || d < bestDistance) {
      best = &o;
      bestDistance = d;
    }
  }
  if (!best) throw std::runtime_error("session bench: the sphereflake has no level-1 sphere");
  return *best;
}

BenchReport runSessionSuite(const BenchContext& context) {
  BenchReport report("session");
  const int side = context.quick ? 256 : 512;
  const double dragSeconds = context.quick ? 3.0 : 10.0;

  Scene scene = loadBenchScene("builtin:sphereflake").scene;
  scene.settings.accel = AccelKind::HierarchicalGrid;
  const SceneObject& sphere = draggedSphere(scene);
  const SceneObjectId id = sphere.id;
  const glm::vec3 base = sphere.transform.translation;

  RenderOptions render;
  render.width = render.height = side;

  // Preallocated beyond any plausible frame rate (a frame a millisecond).
  const auto edits = std::size_t(dragSeconds * 1000.0 / double(kPostInterval.count())) + 1;
  FrameLog log(std::size_t(dragSeconds * 1000.0) + 4096);
  std::vector<PostRecord> posts;
  posts.reserve(edits);

  RenderSession* live = nullptr;  // set before the first frame can be published
  std::mutex liveMutex;
  SessionOptions options;
  options.onFrame = [&] {
    const auto now = SessionClock::now();
    std::lock_guard lock(liveMutex);
    if (!live) return;
    if (const std::shared_ptr<const Frame> frame = live->latestFrame()) log.record(*frame, now);
  };

  std::uint64_t rebuilds = 0, passesCancelled = 0;
  std::size_t objects = 0;
  SessionClock::time_point dragStart, dragEnd;
  {
    // The session is built under the lock, so the first onFrame waits for it.
    std::unique_lock lock(liveMutex);
    RenderSession session(std::move(scene), render, options);
    live = &session;
    lock.unlock();

    // The first render converges before the drag begins.
    const std::shared_ptr<const Frame> first = session.waitUntilIdle(std::chrono::seconds(120));
    if (!first) throw std::runtime_error("session bench: the first render did not finish in 2 minutes");
    const std::uint64_t cancelledBefore = first->stats.passesCancelled;
    context.log << "  " << side << "x" << side << ", first render done; dragging sphere " << id << " for "
                << dragSeconds << " s, a move every " << kPostInterval.count() << " ms\n";

    // The drag: one move every 5 ms on an absolute schedule, so a late
    // wake-up shortens the next wait instead of stretching the drag.
    dragStart = SessionClock::now();
    for (std::size_t i = 0; i < edits; ++i) {
      std::this_thread::sleep_until(dragStart + i * kPostInterval);
      const float t = float(i) * float(kPostInterval.count()) / 1000.0f;
      const float angle = 2.0f * 3.14159265f * kPathFrequency * t;
      const glm::vec3 at = base + kPathRadius * glm::vec3(std::cos(angle) - 1.0f, std::sin(angle), 0.0f);
      const auto postedAt = SessionClock::now();
      posts.push_back({session.post(edit::Move{id, at}), postedAt});
    }
    dragEnd = SessionClock::now();

    const std::shared_ptr<const Frame> last = session.waitUntilIdle(std::chrono::seconds(120));
    if (!last) throw std::runtime_error("session bench: the session did not settle after the drag");
    if (last->failed) throw std::runtime_error("session bench: a pass failed: " + last->error);
    rebuilds = last->stats.rebuilds;
    objects = last->stats.objects;
    passesCancelled = last->stats.passesCancelled - cancelledBefore;

    lock.lock();
    live = nullptr;
  }  // the session joins its threads here
  std::size_t overflow = 0;
  const std::vector<FrameRecord> frames = log.take(overflow);

  // Latency per edit: frames are in publication order and their editSeq
  // never decreases, so one pass over both lists pairs them.
  struct Shown {
    std::size_t edit, frame;
    double latencyMs;
  };
  std::vector<Shown> shown;
  std::size_t f = 0;
  for (std::size_t i = 0; i < posts.size(); ++i) {
    while (f < frames.size() && frames[f].editSeq < posts[i].seq) ++f;
    if (f == frames.size()) break;
    shown.push_back({i, f, millisecondsBetween(posts[i].at, frames[f].at)});
  }
  if (shown.empty()) throw std::runtime_error("session bench: no edit was shown");
  const std::size_t unshown = posts.size() - shown.size();
  std::vector<double> latencies;
  for (const Shown& s : shown) latencies.push_back(s.latencyMs);

  // One row per edit; `cdf` is its latency's rank among all, as a fraction.
  std::vector<std::size_t> rank(shown.size());
  {
    std::vector<std::size_t> order(shown.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return latencies[a] < latencies[b]; });
    for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
  }
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const PostRecord& p = posts[shown[k].edit];
    report.addRow({{"edit", shown[k].edit},
                   {"seq", p.seq},
                   {"t_s", millisecondsBetween(dragStart, p.at) / 1000.0},
                   {"latency_ms", shown[k].latencyMs},
                   {"cdf", double(rank[k] + 1) / double(shown.size())},
                   {"shown_block", frames[shown[k].frame].blockSize}});
  }

  // Frames published during the drag: the intervals between them, their
  // passes' trace time and speed, and how many were previews.
  std::vector<double> intervals, traceMs, mrays, sessionLatency;
  std::size_t dragFrames = 0, fullFrames = 0, failed = 0;
  std::optional<SessionClock::time_point> previous;
  for (const FrameRecord& r : frames) {
    if (r.at < dragStart || r.at > dragEnd) continue;
    ++dragFrames;
    if (r.blockSize == 1) ++fullFrames;
    if (r.failed) ++failed;
    if (previous) intervals.push_back(millisecondsBetween(*previous, r.at));
    previous = r.at;
    traceMs.push_back(r.traceMs);
    if (r.mraysPerSecond > 0.0) mrays.push_back(r.mraysPerSecond);
    if (r.sessionLatencyMs > 0.0) sessionLatency.push_back(r.sessionLatencyMs);
  }
  const auto q = [](const std::vector<double>& v, double p) { return v.empty() ? 0.0 : quantile(v, p); };

  // The first render, undisturbed: what one pass of each kind costs.
  double firstPreviewMs = 0.0;
  int firstPreviewBlock = 0;
  std::vector<double> fullMs, fullMrays;
  for (const FrameRecord& r : frames) {
    if (r.at >= dragStart) break;
    if (r.blockSize > 1 && firstPreviewBlock == 0) {  // the coarsest preview
      firstPreviewMs = r.traceMs;
      firstPreviewBlock = r.blockSize;
    }
    if (r.blockSize == 1 && r.traceMs > 0.0) {
      fullMs.push_back(r.traceMs);
      fullMrays.push_back(r.mraysPerSecond);
    }
  }

  const double p50 = quantile(latencies, 0.5), p99 = quantile(latencies, 0.99);
  report.setHeadline("edit_latency_p50_ms", p50);
  report.setHeadline("edit_latency_p99_ms", p99);
  report.setHeadline("edit_latency_max_ms", *std::max_element(latencies.begin(), latencies.end()));
  report.setHeadline("frame_ms_p50", q(intervals, 0.5));
  report.setHeadline("trace_ms_p50", q(traceMs, 0.5));
  report.setHeadline("mrays_per_s_p50", q(mrays, 0.5));
  report.setHeadline("edits_posted", double(posts.size()));
  report.setHeadline("frames", double(dragFrames));
  report.setHeadline("full_frames", double(fullFrames));
  report.setHeadline("passes_cancelled", double(passesCancelled));
  report.setHeadline("session_oldest_edit_latency_p99_ms", q(sessionLatency, 0.99));
  report.setHeadline("first_preview_ms", firstPreviewMs);
  report.setHeadline("first_preview_block", firstPreviewBlock);
  report.setHeadline("first_full_pass_ms", q(fullMs, 0.5));
  report.setHeadline("first_full_pass_mrays_per_s", q(fullMrays, 0.5));
  context.log << "  " << posts.size() << " moves, " << dragFrames << " frames (" << fullFrames
              << " full resolution), " << passesCancelled << " passes cancelled; edit latency p50 " << p50
              << " ms, p99 " << p99 << " ms; frame every " << q(intervals, 0.5)
              << " ms (median); undisturbed first preview (1/" << firstPreviewBlock << ") " << firstPreviewMs << " ms\n";

  report.addPlot({.file = "session-latency-cdf.png",
                  .title = "Edit to visible: a sphere dragged, a move every 5 ms",
                  .x = "latency_ms",
                  .y = "cdf",
                  .xLabel = "latency ms (post to first frame showing it)",
                  .yLabel = "fraction of edits",
                  .logX = true,
                  .xMarks = {kFrame60HzMs},
                  .xMarksLabel = "16.7 ms (60 Hz)"});
  report.addPlot({.file = "session-latency.png",
                  .title = "Edit latency over the drag",
                  .x = "t_s",
                  .y = "latency_ms",
                  .xLabel = "time of the post (s)",
                  .yLabel = "latency ms",
                  .kind = "scatter"});

  report.addNote("goal: edit_latency_p99_ms < 16.7 (one 60 Hz frame) on this machine (" +
                 std::to_string(std::thread::hardware_concurrency()) + " hardware threads)");
  report.addNote("builtin:sphereflake (" + std::to_string(objects) + " objects), hgrid, " + std::to_string(side) + "x" +
                 std::to_string(side) + ", previews 1/32 (from 512 a side), 1/16 (from 256), 1/8, 1/4, 1/2 with one mirror bounce, then 4 spp; "
                 "the first pass after a restart always finishes; the level-1 sphere " +
                 std::to_string(id) + " moved along a circle of radius 0.25 at 0.5 turns/s, a move every 5 ms for " +
                 std::to_string(int(dragSeconds)) + " s after the first render converged");
  report.addNote("latency = first published frame with editSeq >= the edit's seq - the time just before post(); "
                 "frame_ms_p50 = median time between consecutive published frames during the drag; trace_ms_p50 = "
                 "median pass time of those frames (previews included); mrays_per_s_p50 over those frames");
  report.addNote("session_oldest_edit_latency_p99_ms: the session's own SessionStats::editLatencyMs (post to "
                 "publication of the oldest edit a frame first shows), a cross-check");
  report.addNote("first_preview_ms (of block first_preview_block), first_full_pass_ms, first_full_pass_mrays_per_s: the passes of the first "
                 "render, before the drag (rays = every ray the tracer casts: primary, shadow, mirror)");
  if (dragFrames == 0)
    report.addNote("no pass finished during the drag: each move cancels the running pass, and the coarsest preview "
                   "alone takes longer than the 5 ms between moves, so every edit waited for the drag to end");
  if (unshown > 0 || overflow > 0 || failed > 0 || rebuilds > 0)
    report.addNote(std::to_string(unshown) + " edits never shown, " + std::to_string(overflow) +
                   " frames not recorded (buffer full), " + std::to_string(failed) + " failed passes, " +
                   std::to_string(rebuilds) + " background rebuilds");
  return report;
}

const SuiteRegistration kSuite{{100, "session",
                                "edit-to-visible latency of the render session while a sphere of the sphereflake "
                                "is dragged (a move every 5 ms), hgrid",
                                runSessionSuite}};

}  // namespace

}  // namespace hgrid::bench
