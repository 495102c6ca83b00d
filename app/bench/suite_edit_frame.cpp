// Suite `edit-frame`: what one interactive frame costs while objects move,
// the case the paper's dynamic structures are for, as a curve over the
// fraction of the scene moved each frame. The scene has N = 10^4 or 10^5
// objects: a ground plane (two large triangles) under small spheres and
// small triangles in equal numbers, so both of Embree's geometry kinds are
// edited (its refit applies to triangles only; see embree_accel.h). Each
// frame moves 0.01 %, 0.1 %, 1 %, 10 % or 100 % of them (at least one; the
// same moves, drawn from a seed, for every structure), updates and commits
// the structure, then traces one frame of primary rays (256x256 from a
// camera framing the scene, on every hardware thread, as the viewport
// would). The structures: hgrid, igrid, our BVH (refit, rebuilt when the
// refit degrades), and Embree's three edit modes, each tracing single rays
// and coherent streams.
//
// frame time = update time (update() of each moved object + commit()) +
// trace time, per frame; the figures are medians over the frames. The rays
// go out in 8x8 tiles as one coherent batch per task, as the viewport's
// wavefront hands them over (grids: packets; Embree: streams). Writing
// the moved shapes into the shared SceneGeometry is the same for every
// structure and not counted. The structures are timed interleaved, one
// frame of each in turn, their order rotating from frame to frame, so a
// noisy neighbour or a warm cache favours none. Moves displace an object
// from its original place by up to 2 units (the plane is 100 across), so
// the scene neither drifts nor grows over the frames.
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "accel/embree/embree_accel.h"
#include "check/random_edits.h"
#include "check/ray_families.h"
#include "bench/bench_suites.h"
#include "check/ray_batch.h"

namespace hgrid::bench {

namespace {

constexpr std::size_t kSizes[] = {10000, 100000};
constexpr double kFractions[] = {1e-4, 1e-3, 1e-2, 1e-1, 1.0};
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
SceneGeometry makeScene(std::size_t objects, std::uint64_t seed) {
  SceneGeometry g;
  const float p = 1.25f * kHalfWidth;
  g.add(makeTriangle({-p, 0.0f, -p}, {p, 0.0f, -p}, {p, 0.0f, p}));
  g.add(makeTriangle({-p, 0.0f, -p}, {p, 0.0f, p}, {-p, 0.0f, p}));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  while (g.liveCount() < objects) {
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

// Frame after frame, k distinct movable objects (all but the plane), each
// put at its original shape displaced by a random offset.
class MoveStream {
 public:
  MoveStream(const SceneGeometry& original, std::size_t k, std::uint64_t seed)
      : m_original(original), m_k(k), m_rng(seed) {
    for (GeometryId id = 2; id < original.idCapacity(); ++id) m_movable.push_back(id);
  }
  const std::vector<Move>& next() {
    std::uniform_real_distribution<float> offset(-kMaxOffset, kMaxOffset);
    m_frame.clear();
    // A partial Fisher-Yates shuffle picks k distinct ids.
    for (std::size_t i = 0; i < m_k; ++i) {
      std::swap(m_movable[i], m_movable[i + std::size_t(m_rng() % (m_movable.size() - i))]);
      const glm::vec3 d(offset(m_rng), 0.25f * offset(m_rng), offset(m_rng));
      m_frame.push_back({m_movable[i], translated(m_original.shape(m_movable[i]), d)});
    }
    return m_frame;
  }

 private:
  const SceneGeometry& m_original;
  std::size_t m_k;
  std::mt19937_64 m_rng;
  std::vector<GeometryId> m_movable;
  std::vector<Move> m_frame;
};

// Every structure of the curve: ours (hgrid with bricks, then pure), then Embree's edit modes with single
// rays (as the viewport traces) and with coherent streams.
std::vector<AccelVariant> frameVariants() {
  std::vector<AccelVariant> variants =
      withEmbreeModes({AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid, AccelKind::Bvh});
  variants.insert(variants.begin() + 1, pureHgridVariant());
  for (EmbreeMode mode : allEmbreeModes()) {
    const AccelSettings settings{.embreeMode = mode, .embreeRays = EmbreeRays::Stream};
    variants.push_back({embreeConfigLabel(settings), AccelKind::Embree, settings});
  }
  return variants;
}

// "0.01%", "1%", "100%".
std::string fractionLabel(double fraction) {
  std::ostringstream out;
  out << fraction * 100.0 << "%";
  return out.str();
}

// For headline names: "0p01pct", "1pct".
std::string fractionName(double fraction) {
  std::string label = fractionLabel(fraction);
  label.pop_back();
  std::replace(label.begin(), label.end(), '.', 'p');
  return label + "pct";
}

BenchReport runEditFrameSuite(const BenchContext& context) {
  BenchReport report("edit-frame");
  const int threads = resolveThreads(0);  // every core
  const int warmup = context.quick ? 1 : 2;
  const int frames = context.quick ? 5 : 15;
  const Camera camera{{0.0f, 38.0f, 62.0f}, {0.0f, 2.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 60.0f};
  const std::vector<Ray> rays = inTileOrder(cameraRays(camera, kSide, kSide), kSide, kSide);

  for (const std::size_t objects : kSizes) {
    const SceneGeometry original = makeScene(objects, 1);
    SceneGeometry geometry = original;
    std::vector<Structure> structures;
    for (const AccelVariant& v : frameVariants())
      structures.push_back({v.label, buildAccel(v.kind, geometry, v.settings), v.kind == AccelKind::Embree});
    context.log << "  " << geometry.liveCount() << " objects, " << rays.size() << " primary rays, " << threads
                << " threads\n";
    const std::string size = objects >= 100000 ? "100k" : "10k";
    std::string crossover;  // the first fraction at which an Embree mode is faster
    for (const double fraction : kFractions) {
      const std::size_t k = std::max<std::size_t>(1, std::size_t(std::llround(fraction * double(objects))));
      MoveStream moves(original, std::min(k, objects - 2), 100 + k);
      std::vector<Measured> measured(structures.size());
      std::size_t hitSpread = 0;
      for (int f = 0; f < warmup + frames; ++f) {
        const std::vector<Move>& frame = moves.next();
        for (const Move& m : frame) geometry.set(m.id, m.shape);
        for (std::size_t j = 0; j < structures.size(); ++j) {
          const std::size_t s = (j + std::size_t(f)) % structures.size();
          Accelerator& accel = *structures[s].accel;
          const auto start = std::chrono::steady_clock::now();
          for (const Move& m : frame) accel.update(m.id);
          accel.commit();
          const double update = secondsSince(start);
          const auto traced = std::chrono::steady_clock::now();
          measured[s].hits = traceClosest(accel, rays, threads, RayCoherence::Coherent);
          const double trace = secondsSince(traced);
          if (f < warmup) continue;
          measured[s].update.push_back(update);
          measured[s].trace.push_back(trace);
          measured[s].frame.push_back(update + trace);
        }
        // Every structure sees the same scene: their hit counts may differ
        // only by rays that a rounding decides (Embree's kernels are not ours).
        const auto [lo, hi] = std::minmax_element(
            measured.begin(), measured.end(), [](const Measured& a, const Measured& b) { return a.hits < b.hits; });
        hitSpread = std::max(hitSpread, hi->hits - lo->hits);
      }

      double hgridFrame = 0.0, bestEmbree = 0.0;
      std::string bestMode;
      for (std::size_t s = 0; s < structures.size(); ++s) {
        const double update = median(measured[s].update), trace = median(measured[s].trace);
        const double frame = median(measured[s].frame);
        report.addRow({{"structure", structures[s].label},
                       {"objects", objects},
                       {"fraction", fraction},
                       {"fraction_label", fractionLabel(fraction)},
                       {"k", k},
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
      report.setHeadline("hgrid_vs_best_embree_" + size + "_" + fractionName(fraction), bestEmbree / hgridFrame);
      if (crossover.empty() && bestEmbree < hgridFrame) crossover = fractionLabel(fraction) + " (" + bestMode + ")";
      context.log << "  " << size << " " << fractionLabel(fraction) << ": best Embree " << bestMode << " "
                  << 1e3 * bestEmbree << " ms, hgrid " << 1e3 * hgridFrame
                  << " ms a frame; hit counts differ by up to " << hitSpread << " rays\n";
      report.addNote(size + " objects, " + fractionLabel(fraction) + " moved: best Embree " + bestMode);
    }
    report.addNote(size + " objects: " +
                   (crossover.empty() ? std::string("hgrid's frame is ahead of every Embree mode at every fraction")
                                      : "an Embree mode's frame is ahead of hgrid's from " + crossover + " moved"));
  }

  report.addPlot({.file = "edit-frame.png",
                  .title = "Frame: update + 256x256 primary rays",
                  .x = "fraction",
                  .y = "frame_ms",
                  .xLabel = "fraction of the objects moved per frame",
                  .yLabel = "frame ms (median)",
                  .series = {"structure"},
                  .panel = "objects",
                  .logX = true,
                  .logY = true});
  report.addPlot({.file = "edit-frame-update.png",
                  .title = "Update + commit of the moved objects",
                  .x = "fraction",
                  .y = "update_ms",
                  .xLabel = "fraction of the objects moved per frame",
                  .yLabel = "update ms (median)",
                  .series = {"structure"},
                  .panel = "objects",
                  .logX = true,
                  .logY = true});
  report.addNote("hgrid_vs_best_embree_N_F = the best Embree frame time / hgrid's, N objects, a fraction F of them "
                 "moved a frame");
  report.addNote("frame = update (update() of each moved object + commit()) + trace of " + std::to_string(rays.size()) +
                 " primary rays on " + std::to_string(threads) + " threads; medians over " + std::to_string(frames) +
                 " frames after " + std::to_string(warmup) + " warm-up");
  return report;
}

const SuiteRegistration kSuite{{70, "edit-frame",
                                "frame time (update + primary rays) against the fraction of 10^4 or 10^5 objects "
                                "moved, 0.01% to 100%; hgrid, igrid, bvh and every Embree mode",
                                runEditFrameSuite}};

}  // namespace

}  // namespace hgrid::bench
