// Suite `edit-frame`: what one interactive frame costs while objects move,
// the case the paper's dynamic structures are for. The scene has N = 10^4
// objects: a ground plane (two large triangles) under 4,999 small spheres
// and 4,999 small triangles, so both of Embree's geometry kinds are edited
// (its refit applies to triangles only; see embree_accel.h). Each frame
// moves k of them (1, 1% and 10% of N; the same moves, generated once from
// a seed, for every structure), updates and commits the structure, then
// traces one frame of primary rays (256x256 from a camera framing the
// scene, on every hardware thread, as the viewport would).
//
// frame time = update time (update() of each moved object + commit()) +
// trace time, per frame; the figures are medians over the frames. Writing
// the moved shapes into the shared SceneGeometry is the same for every
// structure and not counted. The structures are timed interleaved, one
// frame of each in turn, their order rotating from frame to frame, so a
// noisy neighbour or a warm cache favours none. Moves displace an object
// from its original place by up to 2 units (the plane is 100 across), so
// the scene neither drifts nor grows over the frames.
#include <algorithm>
#include <cmath>
#include <random>

#include "check/random_edits.h"
#include "check/ray_families.h"
#include "bench/bench_suites.h"
#include "check/ray_batch.h"

namespace hgrid::bench {

namespace {

constexpr std::size_t kObjects = 10000;
constexpr int kSide = 256;
constexpr float kHalfWidth = 40.0f;  // objects' centres in [-40, 40] x [0.5, 8] x [-40, 40]
constexpr float kMaxOffset = 2.0f;

struct Structure {
  std::string label;
  std::unique_ptr<Accelerator> accel;
  bool embree = false;
};

struct Move {
  GeometryId id;
  Shape shape;
};

struct Measured {
  std::vector<double> update, trace, frame;  // seconds, one per timed frame
  std::size_t hits = 0;                        // of the last frame
};

// The plane first (objects 0 and 1, never moved), then spheres and
// triangles in turn, sizes 0.2 to 1.
SceneGeometry makeScene(std::uint64_t seed) {
  SceneGeometry g;
  const float p = 1.25f * kHalfWidth;
  g.add(makeTriangle({-p, 0.0f, -p}, {p, 0.0f, -p}, {p, 0.0f, p}));
  g.add(makeTriangle({-p, 0.0f, -p}, {p, 0.0f, p}, {-p, 0.0f, p}));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  while (g.liveCount() < kObjects) {
    const glm::vec3 c(kHalfWidth * (2.0f * u(rng) - 1.0f), 0.5f + 7.5f * u(rng), kHalfWidth * (2.0f * u(rng) - 1.0f));
    const float size = 0.2f + 0.8f * u(rng);
    if (g.liveCount() % 2 == 0) {
      g.add(makeSphere(c, 0.5f * size));
    } else {
      const auto corner = [&] { return c + size * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f); };
      g.add(makeTriangle(corner(), corner(), corner()));
    }
  }
  return g;
}

// Per frame, k distinct movable objects, each put at its original shape
// displaced by a random offset.
std::vector<std::vector<Move>> makeMoves(const SceneGeometry& original, std::size_t k, int frames,
                                         std::uint64_t seed) {
  std::vector<GeometryId> movable;
  for (GeometryId id = 2; id < original.idCapacity(); ++id) movable.push_back(id);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> offset(-kMaxOffset, kMaxOffset);
  std::vector<std::vector<Move>> moves(static_cast<std::size_t>(frames));
  for (auto& frame : moves) {
    // A partial Fisher-Yates shuffle picks k distinct ids.
    for (std::size_t i = 0; i < k; ++i) {
      std::swap(movable[i], movable[i + std::size_t(rng() % (movable.size() - i))]);
      const glm::vec3 d(offset(rng), 0.25f * offset(rng), offset(rng));
      frame.push_back({movable[i], translated(original.shape(movable[i]), d)});
    }
  }
  return moves;
}

std::string kLabel(std::size_t k) {
  if (k == 1) return "1";
  return std::to_string(k * 100 / kObjects) + "%";
}

std::string headlineSuffix(std::size_t k) { return k == 1 ? "k1" : std::to_string(k * 100 / kObjects) + "pct"; }

BenchReport runEditFrameSuite(const BenchContext& context) {
  BenchReport report("edit-frame");
  const int threads = resolveThreads(0);  // every core
  const int warmup = context.quick ? 1 : 2;
  const int frames = context.quick ? 9 : 21;

  const SceneGeometry original = makeScene(1);
  SceneGeometry geometry = original;
  const Camera camera{{0.0f, 38.0f, 62.0f}, {0.0f, 2.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 60.0f};
  const std::vector<Ray> rays = cameraRays(camera, kSide, kSide);

  std::vector<Structure> structures;
  for (const AccelVariant& v :
       withEmbreeModes({AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid, AccelKind::Bvh}))
    structures.push_back({v.label, buildAccel(v.kind, geometry, v.settings), v.kind == AccelKind::Embree});
  context.log << "  " << geometry.liveCount() << " objects, " << rays.size() << " primary rays, " << threads
              << " threads\n";

  std::vector<std::string> bestModes;
  for (const std::size_t k : {std::size_t(1), kObjects / 100, kObjects / 10}) {
    const auto moves = makeMoves(original, k, warmup + frames, 100 + k);
    std::vector<Measured> measured(structures.size());
    std::size_t hitSpread = 0;
    for (int f = 0; f < warmup + frames; ++f) {
      for (const Move& m : moves[std::size_t(f)]) geometry.set(m.id, m.shape);
      for (std::size_t j = 0; j < structures.size(); ++j) {
        const std::size_t s = (j + std::size_t(f)) % structures.size();
        Accelerator& accel = *structures[s].accel;
        const auto start = std::chrono::steady_clock::now();
        for (const Move& m : moves[std::size_t(f)]) accel.update(m.id);
        accel.commit();
        const double update = secondsSince(start);
        const auto traced = std::chrono::steady_clock::now();
        measured[s].hits = traceClosest(accel, rays, threads);
        const double trace = secondsSince(traced);
        if (f < warmup) continue;
        measured[s].update.push_back(update);
        measured[s].trace.push_back(trace);
        measured[s].frame.push_back(update + trace);
      }
      // Every structure sees the same scene: their hit counts may differ only
      // by rays that a rounding decides (Embree's kernels are not ours).
      const auto [lo, hi] = std::minmax_element(measured.begin(), measured.end(),
                                                [](const Measured& a, const Measured& b) { return a.hits < b.hits; });
      hitSpread = std::max(hitSpread, hi->hits - lo->hits);
    }

    double hgridFrame = 0.0, bestEmbree = 0.0;
    std::string bestMode;
    for (std::size_t s = 0; s < structures.size(); ++s) {
      const double update = median(measured[s].update), trace = median(measured[s].trace);
      const double frame = median(measured[s].frame);
      report.addRow({{"structure", structures[s].label},
                     {"k", k},
                     {"k_label", kLabel(k)},
                     {"update_ms", 1e3 * update},
                     {"trace_ms", 1e3 * trace},
                     {"frame_ms", 1e3 * frame},
                     {"update_us_per_move", 1e6 * update / double(k)},
                     {"frames", frames},
                     {"hits", measured[s].hits}});
      if (structures[s].label == "hgrid") hgridFrame = frame;
      if (structures[s].embree && (bestMode.empty() || frame < bestEmbree)) {
        bestEmbree = frame;
        bestMode = structures[s].label;
      }
    }
    report.setHeadline("hgrid_vs_best_embree_" + headlineSuffix(k), bestEmbree / hgridFrame);
    bestModes.push_back(kLabel(k) + ": " + bestMode);
    context.log << "  k=" << k << ": best Embree " << bestMode << " " << 1e3 * bestEmbree << " ms, hgrid "
                << 1e3 * hgridFrame << " ms a frame; hit counts differ by up to " << hitSpread << " rays\n";
  }

  report.addPlot({.file = "edit-frame.png",
                  .title = "Frame: update + 256x256 primary rays",
                  .x = "k",
                  .y = "frame_ms",
                  .xLabel = "objects moved per frame (of 10^4)",
                  .yLabel = "frame ms (median)",
                  .series = {"structure"},
                  .logX = true,
                  .logY = true});
  report.addPlot({.file = "edit-frame-update.png",
                  .title = "Update + commit of the k moved objects",
                  .x = "k",
                  .y = "update_ms",
                  .xLabel = "objects moved per frame (of 10^4)",
                  .yLabel = "update ms (median)",
                  .series = {"structure"},
                  .logX = true,
                  .logY = true});
  std::string best = "best Embree mode by frame time:";
  for (const std::string& b : bestModes) best += " " + b + ";";
  report.addNote(best);
  report.addNote("hgrid_vs_best_embree_K = best Embree frame time / hgrid frame time with K objects moved a frame");
  report.addNote("frame = update (update() of each moved object + commit()) + trace of " + std::to_string(rays.size()) +
                 " primary rays on " + std::to_string(threads) + " threads; medians over " + std::to_string(frames) +
                 " frames after " + std::to_string(warmup) + " warm-up");
  return report;
}

const SuiteRegistration kSuite{{70, "edit-frame",
                                "frame time (update + primary rays) with 1, 1% and 10% of 10^4 objects moved, "
                                "hgrid, igrid, bvh and every Embree mode",
                                runEditFrameSuite}};

}  // namespace

}  // namespace hgrid::bench
