// Suite `soak`: a million random edits into one RenderSession,
// then proof that none was lost and that the image is the scene's. Two
// threads post 1,000,000 edits in all (--edits N; quick: 100,000) at once,
// with no lock-step between them, into a session rendering builtin:triangles
// at 128x128 with the hierarchical grid (previews on, 4 spp); the edits are
// soak_edits.h's: adds, deletes, moves, scales, rotations, materials,
// selections, refused and unknown ones, excursions far out that make the
// session rebuild in the background, switches of the branching factor. A
// poster keeps at most kBacklog edits ahead of the newest frame, so the
// queue is bounded and edits per second is what the session takes in, not
// what a thread can push.
//
// At the end, once the session is idle and converged:
// * accounting: the threads' post() calls = the session's editsPosted =
//   applied + coalesced + dropped + rejected + commands; and the replay
//   below must agree edit for edit: rejected = what applyEdit refuses,
//   dropped = what it finds missing, applied + coalesced = what it applies,
//   commands = the selections;
// * order: the sequence numbers the threads recorded are 1..N, each once;
//   merged by them, the streams drawn again (soak_edits.h) are applied by
//   applyEdit to a copy of the starting scene, which must equal the
//   session's own scene (a snapshot);
// * the frame: that scene gets a fresh geometry and structure and is
//   rendered from scratch with the session's options to the same samples,
//   and the two images must be equal bit for bit. They can be: rays and
//   samples depend on (seed, pixel, sample) only, every structure answers the
//   closest hit by the same intersection code on the same shape (the batch
//   kernels' lanes are bit for bit the scalar test), and the film adds the
//   same samples in the same order. Only two objects hit at exactly the same
//   t could be told apart by the structures' test order; a nonzero count
//   says so.
// Any of these failing fails the suite (exit 1, the failures listed).
//
// Memory: VmRSS (process_memory.h) is sampled every 1 % of the edits, after
// malloc_trim gives the free heap back. The
// live grid's size legitimately swings with the excursions (from a few
// thousand cells to the cost model's cap of 2^21 leaf cells, some 12 MB,
// while a far object makes the scene a cluster in a corner of its box), so
// the figure compares floors, which a leak raises and a passing grid does
// not: the lowest sample of the second tenth of the edits (the tenth after
// the first 100,000 of the full run; after the first 10,000 of the quick
// one, where 100,000 would be all of it) against the lowest of the last
// tenth. rss_growth_after_100k_pct is that growth, the goal under 10 %; the
// peak over the same baseline is reported beside it, and the same floors of
// malloc's bytes in use (heap_growth_after_100k_pct, glibc builds without
// ASan), which a leak grows whatever the allocator keeps. That matters:
// glibc's per-thread arenas keep the pages of a large grid freed on the
// worker even through malloc_trim, so after a 2^21-cell grid RSS can stay
// 10-25 MB up while the heap in use is back to a few MB; with one arena
// (MALLOC_ARENA_MAX=1) RSS comes back down with it. The scene stays
// between about 200 and 2000 objects, so growth is a leak, not a bigger
// scene.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_suites.h"
#include "bench/bench_timing.h"
#include "bench/process_memory.h"
#include "bench/soak_edits.h"
#include "render/render_session.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_edit.h"
#include "scene/scene_shapes.h"

namespace hgrid::bench {

namespace {

constexpr int kThreads = 2;
constexpr int kSide = 128;
constexpr std::uint64_t kFullEdits = 1'000'000, kQuickEdits = 100'000;
constexpr std::uint64_t kBacklog = 1024;   // edits a poster may be ahead of the newest frame
constexpr std::uint64_t kBacklogCheck = 64;  // posts between two looks at the newest frame
constexpr std::uint64_t kSamples = 100;    // RSS samples over the run
constexpr std::uint64_t kBaselineShare = 10;  // the baseline: after 1 / 10 of the edits
constexpr double kRssGoalPct = 10.0;
constexpr auto kStallLimit = std::chrono::seconds(120);  // no frame for that long: the session is stuck
constexpr std::uint32_t kMaterials = 8;

struct Sample {
  std::uint64_t edits = 0;  // posted by both threads when taken
  double seconds = 0.0;
  std::uint64_t rss = 0;
  std::optional<std::uint64_t> heap;  // malloc's bytes in use, where known
  std::uint64_t frames = 0, rebuilds = 0, shownSeq = 0;
  std::size_t objects = 0, geometryIds = 0;
  std::uint64_t cells = 0;  // of the live grid, all levels
  float stretch = 1.0f;     // its logical over physical diagonal
};

// Samples taken by whichever poster crosses a mark, into a buffer allocated
// before the run.
class Sampler {
 public:
  // One every `every` edits of `edits`, the last edit and edit 0 included.
  Sampler(const RenderSession& session, SessionClock::time_point start, std::uint64_t edits, std::uint64_t every)
      : m_session(session), m_start(start) {
    m_samples.reserve(edits / every + 2);
  }
  void take(std::uint64_t edits) {
    Sample s;
    s.edits = edits;
    s.seconds = secondsSince(m_start);
    s.rss = residentBytesInUse().value_or(0);
    s.heap = heapBytesInUse();
    if (const std::shared_ptr<const Frame> frame = m_session.latestFrame()) {
      s.frames = frame->number;
      s.rebuilds = frame->stats.rebuilds;
      s.shownSeq = frame->editSeq;
      s.objects = frame->stats.objects;
      s.geometryIds = frame->stats.geometryIds;
      s.stretch = frame->stats.logicalOverPhysicalDiagonal;
      for (const LevelStats& level : frame->levels) s.cells += level.cells;
    }
    std::lock_guard lock(m_mutex);
    if (m_samples.size() < m_samples.capacity()) m_samples.push_back(s);
  }
  std::vector<Sample> sorted() {
    std::lock_guard lock(m_mutex);
    std::vector<Sample> samples = m_samples;
    std::sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.edits < b.edits; });
    return samples;
  }

 private:
  const RenderSession& m_session;
  SessionClock::time_point m_start;
  std::mutex m_mutex;
  std::vector<Sample> m_samples;
};

// builtin:triangles (200 triangles over a ground plane) with kMaterials
// materials, so that assignments and material changes have a choice.
Scene soakScene() {
  Scene scene = makeTrianglesScene(1);
  for (std::uint32_t m = std::uint32_t(scene.materials.size()); m < kMaterials; ++m) {
    Material material;
    material.name = "soak " + std::to_string(m);
    const float t = float(m) / float(kMaterials);
    material.baseColor = {0.2f + 0.7f * t, 0.9f - 0.6f * t, 0.3f + 0.4f * std::fabs(0.5f - t)};
    material.ambient = 0.1f;
    material.mirror = m % 3 == 0 ? 0.3f : 0.0f;
    scene.materials.push_back(material);
  }
  return scene;
}

// The streams of the threads: each gets every kThreads-th starting object
// but the ground plane (object 0), adds in the triangles' region, and
// excursions measured on the whole scene (the ground plane sets the
// physical box).
std::vector<SoakStreamConfig> streamConfigs(const Scene& scene, std::uint64_t edits) {
  Aabb region, all;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Aabb bounds = shapeBounds(shapeOf(scene, scene.objects[i]));
    all.extend(bounds);
    if (i > 0) region.extend(bounds);
  }
  std::vector<SoakStreamConfig> configs(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    SoakStreamConfig& c = configs[std::size_t(t)];
    c.thread = t;
    c.threads = kThreads;
    c.seed = std::uint64_t(t) + 1;
    c.edits = edits / kThreads + (std::uint64_t(t) < edits % kThreads ? 1 : 0);
    for (std::size_t i = 1; i < scene.objects.size(); ++i)
      if (int(i % kThreads) == t) {
        c.ownedIds.push_back(scene.objects[i].id);
        c.ownedKinds.push_back(scene.objects[i].kind);
      }
    c.firstNewId = scene.nextId;
    c.materials = std::uint32_t(scene.materials.size());
    c.settings = scene.settings;
    c.region = region;
    c.sceneDiagonal = all.diagonal();
    // When the return is drawn, the poster's last look at the newest frame
    // (at most kBacklogCheck posts back) saw at most kBacklog edits unshown:
    // the far move had been applied.
    c.returnAfter = kBacklog + kBacklogCheck + 1;
  }
  return configs;
}

std::uint64_t shownSeq(const RenderSession& session) {
  const std::shared_ptr<const Frame> frame = session.latestFrame();
  return frame ? frame->editSeq : 0;
}

// Blocks while the session shows no edit for kStallLimit; throws then.
void waitUntilShown(const RenderSession& session, std::uint64_t seq, std::uint64_t slack) {
  const auto start = SessionClock::now();
  while (shownSeq(session) + slack < seq) {
    if (SessionClock::now() - start > kStallLimit)
      throw std::runtime_error("soak: the session showed edit " + std::to_string(shownSeq(session)) + " for " +
                               std::to_string(kStallLimit.count()) + " s while edit " + std::to_string(seq) +
                               " waited");
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
}

// One poster: draws its stream, posts each edit and records its sequence
// number (seqs was filled before the run, so recording touches no new page).
void postStream(RenderSession& session, SoakEditStream& stream, std::vector<std::uint64_t>& seqs,
                std::atomic<std::uint64_t>& posted, std::uint64_t sampleEvery, std::uint64_t total, Sampler& sampler) {
  std::uint64_t seq = 0;
  for (std::size_t i = 0; !stream.done(); ++i) {
    if (i % kBacklogCheck == 0) waitUntilShown(session, seq, kBacklog);
    seq = session.post(stream.next());
    seqs[i] = seq;
    const std::uint64_t n = posted.fetch_add(1, std::memory_order_relaxed) + 1;
    if (n % sampleEvery == 0 || n == total) sampler.take(n);
  }
}

// The edits of the run in queue order, drawn again and applied to the
// starting scene by applyEdit, as the session's world does.
struct Replay {
  Scene scene;
  std::uint64_t applied = 0, missing = 0, refused = 0, commands = 0;
  std::size_t objectsMin = 0, objectsMax = 0;
  std::string orderError;  // the first sequence number out of place
};

Replay replay(const Scene& start, const std::vector<SoakStreamConfig>& configs,
              const std::vector<std::vector<std::uint64_t>>& seqs) {
  Replay r{.scene = start, .objectsMin = start.objects.size(), .objectsMax = start.objects.size()};
  ObjectPositions positions(r.scene);
  std::vector<SoakEditStream> streams;
  for (const SoakStreamConfig& c : configs) streams.emplace_back(c);
  std::vector<std::size_t> next(streams.size(), 0);
  const auto total = std::uint64_t([&] {
    std::size_t n = 0;
    for (const auto& s : seqs) n += s.size();
    return n;
  }());
  for (std::uint64_t expected = 1; expected <= total; ++expected) {
    std::size_t from = streams.size();
    for (std::size_t t = 0; t < streams.size(); ++t)
      if (next[t] < seqs[t].size() && (from == streams.size() || seqs[t][next[t]] < seqs[from][next[from]])) from = t;
    if (seqs[from][next[from]] != expected) {
      r.orderError = "sequence number " + std::to_string(expected) + " expected, thread " + std::to_string(from) +
                     " recorded " + std::to_string(seqs[from][next[from]]);
      return r;
    }
    ++next[from];
    const Edit edit = streams[from].next();
    const std::optional<SceneEdit> sceneEdit = sceneEditOf(edit);
    if (!sceneEdit) {
      ++r.commands;
      continue;
    }
    switch (applyEdit(r.scene, positions, *sceneEdit).status) {
      case EditResult::Status::Applied: ++r.applied; break;
      case EditResult::Status::Missing: ++r.missing; break;
      case EditResult::Status::Refused: ++r.refused; break;
    }
    r.objectsMin = std::min(r.objectsMin, r.scene.objects.size());
    r.objectsMax = std::max(r.objectsMax, r.scene.objects.size());
  }
  return r;
}

// The scene rendered from nothing: fresh geometry, a structure of its
// settings built once, no previews, the session's samples.
Image renderFromScratch(const Scene& scene, RenderOptions options) {
  const SceneGeometryView view = buildGeometry(scene);
  std::unique_ptr<Accelerator> accel = makeAccelerator(scene.settings.accel, scene.settings.accelSettings);
  accel->build(view.geometry);
  accel->commit();
  options.previews = false;
  return render(scene, view, *accel, options);
}

struct ImageDifference {
  std::size_t pixels = 0;  // differing in any channel
  double maxAbs = 0.0;
};

ImageDifference compare(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::runtime_error("soak: the frame is " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                             ", the render from scratch " + std::to_string(b.width) + "x" + std::to_string(b.height));
  ImageDifference d;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec3 p = a.pixels[i], q = b.pixels[i];
    if (p != q) ++d.pixels;
    for (int c = 0; c < 3; ++c) d.maxAbs = std::max(d.maxAbs, double(std::fabs(p[c] - q[c])));
  }
  return d;
}

double megabytes(std::uint64_t bytes) { return double(bytes) / double(1 << 20); }

BenchReport runSoakSuite(const BenchContext& context) {
  BenchReport report("soak");
  const std::uint64_t edits = context.edits.value_or(context.quick ? kQuickEdits : kFullEdits);
  const std::uint64_t sampleEvery = std::max<std::uint64_t>(1, edits / kSamples);
  const Scene start = soakScene();
  const std::vector<SoakStreamConfig> configs = streamConfigs(start, edits);

  RenderOptions render;
  render.width = render.height = kSide;
  context.log << "  " << edits << " edits from " << kThreads << " threads into a session rendering " << start.name
              << " (" << start.objects.size() << " objects) at " << kSide << "x" << kSide << ", hgrid, "
              << render.spp << " spp\n";

  // Filled before the run: recording a sequence number touches no new page.
  std::vector<std::vector<std::uint64_t>> seqs;
  for (const SoakStreamConfig& c : configs) seqs.emplace_back(c.edits, ~std::uint64_t(0));
  std::vector<SoakEditStream> streams;
  for (const SoakStreamConfig& c : configs) streams.emplace_back(c);

  std::atomic<std::uint64_t> posted{0};
  std::shared_ptr<const Frame> last;
  Scene snapshot;
  double appliedSeconds = 0.0;
  std::vector<Sample> samples;
  {
    RenderSession session(start, render);
    if (!session.waitUntilIdle(kStallLimit)) throw std::runtime_error("soak: the first render did not converge");
    const auto begin = SessionClock::now();
    Sampler sampler(session, begin, edits, sampleEvery);
    sampler.take(0);
    std::vector<std::thread> posters;
    std::vector<std::exception_ptr> errors(kThreads);
    for (int t = 0; t < kThreads; ++t)
      posters.emplace_back([&, t] {
        try {
          postStream(session, streams[std::size_t(t)], seqs[std::size_t(t)], posted, sampleEvery, edits, sampler);
        } catch (...) {
          errors[std::size_t(t)] = std::current_exception();
        }
      });
    for (std::thread& p : posters) p.join();
    for (const std::exception_ptr& e : errors)
      if (e) std::rethrow_exception(e);
    waitUntilShown(session, edits, 0);
    appliedSeconds = secondsSince(begin);
    samples = sampler.sorted();

    last = session.waitUntilIdle(std::chrono::minutes(10));
    if (!last) throw std::runtime_error("soak: the session did not settle in 10 minutes after the last edit");
    std::future<Scene> scene = session.snapshot();
    if (scene.wait_for(kStallLimit) != std::future_status::ready)
      throw std::runtime_error("soak: the session did not answer a snapshot");
    snapshot = scene.get();
  }
  context.log << "  posted and applied in " << appliedSeconds << " s; replaying and rendering from scratch\n";

  // Accounting, from the idle frame (the snapshot came after it).
  const SessionStats& s = last->stats;
  const std::uint64_t threadsPosted = posted.load();
  const std::uint64_t accounted = s.editsApplied + s.editsCoalesced + s.editsDropped + s.editsRejected + s.editsCommands;
  const std::uint64_t unaccounted = std::uint64_t(std::llabs(std::int64_t(threadsPosted) - std::int64_t(accounted))) +
                                    std::uint64_t(std::llabs(std::int64_t(threadsPosted) - std::int64_t(s.editsPosted)));
  if (threadsPosted != edits)
    report.addFailure("the threads posted " + std::to_string(threadsPosted) + " edits, not " + std::to_string(edits));
  if (unaccounted != 0)
    report.addFailure(std::to_string(unaccounted) + " edits unaccounted: the threads posted " +
                      std::to_string(threadsPosted) + ", the session counted " + std::to_string(s.editsPosted) +
                      " posted = " + std::to_string(s.editsApplied) + " applied + " + std::to_string(s.editsCoalesced) +
                      " coalesced + " + std::to_string(s.editsDropped) + " dropped + " +
                      std::to_string(s.editsRejected) + " rejected + " + std::to_string(s.editsCommands) + " commands");
  if (last->failed) report.addFailure("the last frame failed: " + last->error);
  if (!last->converged || last->samplesPerPixel != render.spp)
    report.addFailure("the idle frame is not converged (" + std::to_string(last->samplesPerPixel) + " of " +
                      std::to_string(render.spp) + " spp)");

  // The same edits in the same order, applied to the starting scene.
  const auto replayStart = SessionClock::now();
  const Replay r = replay(start, configs, seqs);
  if (!r.orderError.empty()) report.addFailure("the recorded order is not the queue's: " + r.orderError);
  const auto expect = [&](std::uint64_t session, std::uint64_t replayed, const std::string& what) {
    if (session != replayed)
      report.addFailure("the session counted " + std::to_string(session) + " " + what + ", the replay " +
                        std::to_string(replayed));
  };
  expect(s.editsRejected, r.refused, "rejected (refused by applyEdit)");
  expect(s.editsDropped, r.missing, "dropped (missing objects)");
  expect(s.editsApplied + s.editsCoalesced, r.applied, "applied + coalesced");
  expect(s.editsCommands, r.commands, "commands (selections)");
  if (!(snapshot == r.scene)) report.addFailure("the session's scene differs from the replayed one");

  const Image scratch = renderFromScratch(r.scene, render);
  const ImageDifference diff = compare(last->image, scratch);
  if (diff.pixels != 0)
    report.addFailure("the converged frame differs from the render from scratch in " + std::to_string(diff.pixels) +
                      " pixels (largest difference " + std::to_string(diff.maxAbs) + ")");
  const double checkSeconds = secondsSince(replayStart);

  // Memory: the floor of the second tenth against the floor of the last.
  if (samples.empty() || samples.back().edits != edits) throw std::runtime_error("soak: no sample at the last edit");
  const std::uint64_t tenth = edits / kBaselineShare;
  const auto floorOf = [&](std::uint64_t from, std::uint64_t to) {
    const Sample* lowest = nullptr;
    for (const Sample& x : samples)
      if (x.edits >= from && x.edits <= to && (!lowest || x.rss < lowest->rss)) lowest = &x;
    if (!lowest) throw std::runtime_error("soak: no sample between edits " + std::to_string(from) + " and " + std::to_string(to));
    return *lowest;
  };
  const Sample baseline = floorOf(tenth, 2 * tenth), end = floorOf(edits - tenth, edits);
  double peak = 0.0;
  for (const Sample& x : samples)
    if (x.edits >= tenth) peak = std::max(peak, double(x.rss));
  const double growthPct = 100.0 * (double(end.rss) - double(baseline.rss)) / double(baseline.rss);
  // The same floors of malloc's bytes in use, where known: what a leak grows.
  std::optional<double> heapGrowthPct;
  {
    std::optional<std::uint64_t> base, tail;
    for (const Sample& x : samples) {
      if (!x.heap) continue;
      if (x.edits >= tenth && x.edits <= 2 * tenth) base = std::min(base.value_or(*x.heap), *x.heap);
      if (x.edits >= edits - tenth) tail = std::min(tail.value_or(*x.heap), *x.heap);
    }
    if (base && tail && *base > 0) heapGrowthPct = 100.0 * (double(*tail) - double(*base)) / double(*base);
  }
  const double peakGrowthPct = 100.0 * (peak - double(baseline.rss)) / double(baseline.rss);

  const Sample* previous = nullptr;
  for (const Sample& x : samples) {
    Json row{{"edits", x.edits},        {"t_s", x.seconds},        {"rss_mb", megabytes(x.rss)},
             {"heap_mb", x.heap ? Json(megabytes(*x.heap)) : Json()},
             {"frames", x.frames},      {"rebuilds", x.rebuilds},  {"objects", x.objects},
             {"edits_shown", x.shownSeq}, {"geometry_ids", x.geometryIds}, {"grid_cells", x.cells},
             {"logical_over_physical", x.stretch}};
    if (previous && x.seconds > previous->seconds)
      row["edits_per_s"] = double(x.edits - previous->edits) / (x.seconds - previous->seconds);
    if (x.edits >= tenth) row["rss_goal_mb"] = megabytes(baseline.rss) * (1.0 + kRssGoalPct / 100.0);
    report.addRow(std::move(row));
    previous = &x;
  }

  report.setHeadline("edits_per_second", double(edits) / appliedSeconds);
  report.setHeadline("edits_unaccounted", double(unaccounted));
  report.setHeadline("rss_growth_after_100k_pct", growthPct);
  report.setHeadline("rss_peak_growth_after_100k_pct", peakGrowthPct);
  if (heapGrowthPct) report.setHeadline("heap_growth_after_100k_pct", *heapGrowthPct);
  report.setHeadline("rss_mb_at_baseline", megabytes(baseline.rss));
  report.setHeadline("rss_mb_at_end", megabytes(end.rss));
  report.setHeadline("rss_mb_at_last_edit", megabytes(samples.back().rss));
  report.setHeadline("rss_mb_peak", megabytes(std::uint64_t(peak)));
  report.setHeadline("baseline_edits", double(tenth));
  report.setHeadline("edits", double(edits));
  report.setHeadline("frames", double(last->number));
  report.setHeadline("rebuilds", double(s.rebuilds));
  report.setHeadline("compactions", double(s.compactions));
  report.setHeadline("passes_cancelled", double(s.passesCancelled));
  report.setHeadline("edits_applied", double(s.editsApplied));
  report.setHeadline("edits_coalesced", double(s.editsCoalesced));
  report.setHeadline("edits_dropped", double(s.editsDropped));
  report.setHeadline("edits_rejected", double(s.editsRejected));
  report.setHeadline("edits_commands", double(s.editsCommands));
  report.setHeadline("objects_min", double(r.objectsMin));
  report.setHeadline("objects_max", double(r.objectsMax));
  report.setHeadline("frame_pixels_differing", double(diff.pixels));
  report.setHeadline("frame_max_abs_difference", diff.maxAbs);

  SoakEditCounts drawn;
  for (const SoakEditStream& stream : streams) {
    const SoakEditCounts& c = stream.counts();
    drawn.adds += c.adds, drawn.deletes += c.deletes, drawn.moves += c.moves, drawn.farMoves += c.farMoves;
    drawn.scales += c.scales, drawn.rotations += c.rotations, drawn.materials += c.materials;
    drawn.switches += c.switches, drawn.selects += c.selects, drawn.refused += c.refused;
    drawn.unknownIds += c.unknownIds, drawn.otherThread += c.otherThread;
  }
  context.log << "  " << edits / appliedSeconds << " edits/s, " << last->number << " frames, " << s.rebuilds
              << " rebuilds (" << s.compactions << " compacting); RSS floor " << megabytes(baseline.rss)
              << " MB after " << tenth << " edits, " << megabytes(end.rss) << " MB at the end (" << growthPct
              << " %), peak " << megabytes(std::uint64_t(peak)) << " MB; frame vs scratch: " << diff.pixels
              << " pixels differ; replay and render " << checkSeconds << " s\n";

  report.addPlot({.file = "soak.png",
                  .title = "Soak: " + std::to_string(edits) + " edits from 2 threads, 128x128, hgrid",
                  .x = "edits",
                  .xLabel = "edits posted",
                  .kind = "stack",
                  .xMarks = {double(tenth), double(2 * tenth), double(edits - tenth)},
                  .xMarksLabel = "baseline and end windows",
                  .stack = {{{"rss_mb", "rss_goal_mb", "heap_mb"}, "MB"},
                            {{"edits_per_s"}, "edits / s"},
                            {{"frames", "rebuilds"}, "count", true},
                            {{"grid_cells", "geometry_ids", "objects"}, "live grid cells, ids, objects", true}}});

  report.addNote("goal: rss_growth_after_100k_pct < 10: the lowest RSS sample of the last tenth of the edits against "
                 "the lowest of the second tenth (edits " + std::to_string(tenth) + " to " + std::to_string(2 * tenth) +
                 "); the live grid's size swings with the excursions (rss_mb_peak), a leak raises the floor; "
                 "edits_unaccounted = 0; frame_pixels_differing = 0");
  report.addNote("edits drawn: " + std::to_string(drawn.adds) + " adds, " + std::to_string(drawn.deletes) +
                 " deletes, " + std::to_string(drawn.moves) + " moves, " + std::to_string(drawn.farMoves) +
                 " excursions far out (and as many back), " + std::to_string(drawn.scales) + " scales, " +
                 std::to_string(drawn.rotations) + " rotations, " + std::to_string(drawn.materials) +
                 " material assignments and changes, " + std::to_string(drawn.switches) + " branching switches, " +
                 std::to_string(drawn.selects) + " selections, " + std::to_string(drawn.refused) +
                 " with values applyEdit refuses, " + std::to_string(drawn.unknownIds) + " aimed at unknown ids, " +
                 std::to_string(drawn.otherThread) + " aimed at the other thread's objects");
  report.addNote("edits_per_second: all edits over the time from the first post to the first frame showing the "
                 "last; a poster keeps at most " + std::to_string(kBacklog) + " edits ahead of the newest frame");
  report.addNote("frame: the idle session's converged frame against a render from scratch (fresh geometry and "
                 "structure, no previews, same options and samples) of the scene the replayed edits describe; "
                 "expected equal bit for bit");
  return report;
}

const SuiteRegistration kSuite{{110, "soak",
                                "a million random edits from two threads into one render session (128x128, "
                                "hgrid, background rebuilds): no edit unaccounted, the frame equals a render from "
                                "scratch, resident memory over the run",
                                runSoakSuite}};

}  // namespace

}  // namespace hgrid::bench
