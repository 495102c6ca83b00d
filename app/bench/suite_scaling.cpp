// Suite `scaling`: the constant-time claim of the hierarchical grid (Reinhard,
// Smits, Hansen, EGWR 2000, section 4: "insertion and deletion can be
// achieved in constant time") measured against the scene size and against
// the object size, beside the interactive grid, the BVH and Embree, and what
// each structure costs in memory.
//  * vs N: N random small objects (spheres and triangles of edge log-uniform
//    in [1e-3, 1e-2] of the unit box they fill), N = 10^2 ... 10^6 (quick:
//    10^5); each structure is built over them at its automatic resolution,
//    then a batch of M = N/10 (10 to 1,000) more such objects, added to the
//    geometry beforehand, is inserted and committed, then removed and
//    committed, round after round. The figure is the median over repeats of
//    phase time / M. The grids' commit is a no-op; the BVH rebuilds on a
//    commit after inserts and refits after removals, and Embree (in each of
//    its edit modes, the instanced one up to 10^5 objects) rebuilds a BVH on
//    every commit that adds or removes, so their figures are per object of a
//    batch of M.
//  * vs object size: N = 10^4 objects as above, then batches of 50 objects of
//    edge log-uniform within one of eight half-decade bins from 1e-4 to 1 of
//    the box edge, placed wholly inside the box (no rebuild, no wrap); Embree
//    in its default mode only.
//  * memory: stats().memoryBytes right after the build, per object and per
//    cell (grid cells, BVH nodes; Embree has no cells). For Embree it is what
//    Embree's memory monitor counted for the device plus our shared buffers.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "bench/bench_suites.h"

namespace hgrid::bench {

namespace {

struct Variant : AccelVariant {
  std::size_t maxObjects = 0;  // largest N of the N sweep; 0 = all
};

// The grids first (the slopes are theirs): igrid, hgrid with bricks and the
// paper's pure hgrid; the BVH, and Embree in each of its edit modes.
constexpr std::size_t kGridVariants = 3;
std::vector<Variant> variants() {
  std::vector<Variant> vs;
  vs.push_back({pureHgridVariant(), 0});
  // An instanced Embree object is a scene of its own, some 1.4 kB: at 10^6
  // objects that is beyond what a benchmark should take of a shared machine.
  for (const AccelVariant& v :
       withEmbreeModes({AccelKind::InteractiveGrid, AccelKind::HierarchicalGrid, AccelKind::Bvh})) {
    const bool instanced = v.kind == AccelKind::Embree && v.settings.embreeMode == EmbreeMode::Instanced;
    vs.push_back({v, instanced ? std::size_t(100'000) : 0});
  }
  std::rotate(vs.begin(), vs.begin() + 1, vs.begin() + kGridVariants);  // igrid, hgrid, hgrid-pure
  return vs;
}

// A sphere (40%) or a triangle of edge `size` wholly inside the unit box.
Shape randomShape(std::mt19937_64& rng, float size) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float half = 0.5f * size;
  const glm::vec3 c(half + u(rng) * (1.0f - size), half + u(rng) * (1.0f - size), half + u(rng) * (1.0f - size));
  if (u(rng) < 0.4f) return makeSphere(c, half);
  const auto corner = [&] { return c + size * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f); };
  return makeTriangle(corner(), corner(), corner());
}

float logUniform(std::mt19937_64& rng, float lo, float hi) {
  return lo * std::pow(hi / lo, std::uniform_real_distribution<float>(0.0f, 1.0f)(rng));
}

// The largest N of the sweep a variant runs at, and its headline keys there:
// "hgrid_insert_us", or "embree_instanced_insert_us_n100000" when it stops
// short of the sweep's largest N.
std::size_t lastN(const Variant& v, std::size_t largest) {
  return v.maxObjects ? std::min(largest, v.maxObjects) : largest;
}
std::string headlineKey(const Variant& v, std::size_t largest, const std::string& what) {
  const std::size_t n = lastN(v, largest);
  return headlineName(v.label) + what + (n == largest ? "" : "_n" + std::to_string(n));
}

std::vector<GeometryId> addObjects(SceneGeometry& geometry, std::mt19937_64& rng, std::size_t count, float sizeLo,
                                 float sizeHi) {
  std::vector<GeometryId> ids;
  ids.reserve(count);
  for (std::size_t i = 0; i < count; ++i) ids.push_back(geometry.add(randomShape(rng, logUniform(rng, sizeLo, sizeHi))));
  return ids;
}

// Seconds spent inserting and removing, per run of a job: the edits with
// their commit() (the maintenance amortised over them), and the insert
// calls alone (the work before a grid shows the object).
struct PhaseTimes {
  std::vector<double> insert, remove, insertCalls;
};

// `rounds` rounds of: insert the probes, commit; remove them, commit.
void insertRemoveRounds(Accelerator& accel, const std::vector<GeometryId>& probes, int rounds, PhaseTimes* times) {
  double insertSeconds = 0.0, removeSeconds = 0.0, callSeconds = 0.0;
  for (int r = 0; r < rounds; ++r) {
    auto start = std::chrono::steady_clock::now();
    for (GeometryId id : probes) accel.insert(id);
    callSeconds += secondsSince(start);
    accel.commit();
    insertSeconds += secondsSince(start);
    start = std::chrono::steady_clock::now();
    for (GeometryId id : probes) accel.remove(id);
    accel.commit();
    removeSeconds += secondsSince(start);
  }
  if (times) {
    times->insert.push_back(insertSeconds);
    times->remove.push_back(removeSeconds);
    times->insertCalls.push_back(callSeconds);
  }
}

// Mean cells written per probe insert (grids; 0 for the others), untimed.
double meanCellsWritten(Accelerator& accel, const std::vector<GeometryId>& probes) {
  double cells = 0.0;
  for (GeometryId id : probes) {
    accel.insert(id);
    cells += double(accel.lastInsertCellCount());
  }
  accel.commit();
  for (GeometryId id : probes) accel.remove(id);
  accel.commit();
  return cells / double(probes.size());
}

struct OpResult {
  double insertUs = 0.0, removeUs = 0.0;
  double insertCallUs = 0.0;  // the insert calls without commit()
  int rounds = 0;
  double cellsPerInsert = 0.0;
  std::uint64_t rebuilds = 0;
};

// Insert/remove cost of the probes in every structure, interleaved.
std::vector<OpResult> timeInsertRemove(const std::vector<std::unique_ptr<Accelerator>>& accels,
                                       const std::vector<GeometryId>& probes, double target, RepeatPolicy policy) {
  std::vector<OpResult> results(accels.size());
  std::vector<PhaseTimes> times(accels.size());
  std::vector<std::function<void()>> jobs;
  for (std::size_t a = 0; a < accels.size(); ++a) {
    Accelerator* accel = accels[a].get();
    results[a].rounds = calibrateCount([&, accel](int n) { insertRemoveRounds(*accel, probes, n, nullptr); }, target);
    jobs.push_back([&, a, accel] { insertRemoveRounds(*accel, probes, results[a].rounds, &times[a]); });
  }
  timeInterleaved(jobs, policy);
  for (std::size_t a = 0; a < accels.size(); ++a) {
    // The warm-up runs recorded their times too: drop them.
    const auto timed = [&](const std::vector<double>& all) {
      return std::vector<double>(all.begin() + policy.warmup, all.end());
    };
    const double perOp = 1e6 / (double(results[a].rounds) * double(probes.size()));
    results[a].insertUs = median(timed(times[a].insert)) * perOp;
    results[a].removeUs = median(timed(times[a].remove)) * perOp;
    results[a].insertCallUs = median(timed(times[a].insertCalls)) * perOp;
    const AccelKind kind = accels[a]->kind();
    if (isWrappedGrid(kind))
      results[a].cellsPerInsert = meanCellsWritten(*accels[a], probes);
    results[a].rebuilds = accels[a]->stats().rebuilds;
  }
  return results;
}

// Least-squares slope of log(y) against log(x).
double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return 0.0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (double(n) * sxy - sx * sy) / (double(n) * sxx - sx * sx);
}

void sweepN(const BenchContext& context, BenchReport& report) {
  std::vector<std::size_t> counts;
  const std::size_t largest = context.quick ? 100'000 : 1'000'000;
  for (std::size_t n = 100; n <= largest; n *= 10) counts.push_back(n);
  const double target = context.quick ? 0.01 : 0.03;
  const std::vector<Variant> all = variants();
  std::vector<std::vector<double>> insertUs(kGridVariants), removeUs(kGridVariants);  // the grids, for the slopes
  std::vector<double> ns;
  for (std::size_t n : counts) {
    std::vector<Variant> vs;
    for (const Variant& v : all)
      if (v.maxObjects == 0 || n <= v.maxObjects) vs.push_back(v);
    SceneGeometry geometry;
    std::mt19937_64 rng(n);
    addObjects(geometry, rng, n, 1e-3f, 1e-2f);
    std::vector<std::unique_ptr<Accelerator>> accels;
    for (const Variant& v : vs) {
      accels.push_back(buildAccel(v.kind, geometry, v.settings));
      const AccelStats stats = accels.back()->stats();
      Json row{{"sweep", "memory"},
               {"n", n},
               {"accel", v.label},
               {"memory_bytes", stats.memoryBytes},
               {"bytes_per_object", perItem(double(stats.memoryBytes), double(stats.objects))},
               {"cells", stats.cells},
               {"references_per_object", perItem(double(stats.references), double(stats.objects))},
               {"levels", stats.levels.size()}};
      if (stats.cells > 0) row["bytes_per_cell"] = perItem(double(stats.memoryBytes), double(stats.cells));
      report.addRow(std::move(row));
      if (n == lastN(v, largest)) {
        const double bytes = perItem(double(stats.memoryBytes), double(n));
        report.setHeadline(headlineKey(v, largest, "_bytes_per_object"), bytes);
        if (v.kind == AccelKind::Embree && v.settings.embreeMode == AccelSettings{}.embreeMode)
          report.setHeadline("embree_bytes_per_object", bytes);  // the default mode's
      }
    }
    // The probes join the geometry after the builds, so no structure holds them yet.
    const std::size_t batch = std::clamp<std::size_t>(n / 10, 10, 1000);
    const std::vector<GeometryId> probes = addObjects(geometry, rng, batch, 1e-3f, 1e-2f);
    // Fewer repeats for the large scenes, where a BVH or Embree round is a
    // rebuild of 10^5 or 10^6 objects; the calibration has warmed all up.
    RepeatPolicy policy = context.repeats();
    if (n >= 100'000) policy = {0, 3};
    const std::vector<OpResult> results = timeInsertRemove(accels, probes, target, policy);
    ns.push_back(double(n));
    for (std::size_t a = 0; a < vs.size(); ++a) {
      if (a < kGridVariants) {
        insertUs[a].push_back(results[a].insertUs);
        removeUs[a].push_back(results[a].removeUs);
      }
      for (bool insert : {true, false})
        report.addRow({{"sweep", "n"},
                       {"n", n},
                       {"accel", vs[a].label},
                       {"op", insert ? "insert" : "delete"},
                       {"batch", batch},
                       {"rounds", results[a].rounds},
                       {"us_per_op", insert ? results[a].insertUs : results[a].removeUs},
                       {"us_per_call", insert ? results[a].insertCallUs : results[a].removeUs},
                       {"cells_per_insert", results[a].cellsPerInsert},
                       {"rebuilds", results[a].rebuilds}});
      if (n == lastN(vs[a], largest)) {
        report.setHeadline(headlineKey(vs[a], largest, "_insert_us"), results[a].insertUs);
        if (isWrappedGrid(vs[a].kind))
          report.setHeadline(headlineKey(vs[a], largest, "_insert_call_us"), results[a].insertCallUs);
        report.setHeadline(headlineKey(vs[a], largest, "_delete_us"), results[a].removeUs);
      }
    }
    context.log << "  N = " << n << ": hgrid insert " << results[1].insertUs << " us, delete " << results[1].removeUs
                << " us; igrid " << results[0].insertUs << " / " << results[0].removeUs << " us\n";
  }
  for (std::size_t a = 0; a < kGridVariants; ++a) {  // the grids: the constant-time claim
    report.setHeadline(all[a].label + "_insert_slope", logLogSlope(ns, insertUs[a]));
    report.setHeadline(all[a].label + "_delete_slope", logLogSlope(ns, removeUs[a]));
  }
}

void sweepSize(const BenchContext& context, BenchReport& report) {
  constexpr std::size_t kPopulation = 10'000;
  constexpr std::size_t kBatch = 50;
  constexpr int kBins = 8;  // half decades from 1e-4 to 1
  const double target = context.quick ? 0.01 : 0.03;
  SceneGeometry geometry;
  std::mt19937_64 rng(7);
  addObjects(geometry, rng, kPopulation, 1e-3f, 1e-2f);
  // Embree's other modes cost the same whatever the size (a commit rebuilds
  // a BVH over all objects): the default one stands for them here.
  std::vector<Variant> vs;
  for (const Variant& v : variants())
    if (v.kind != AccelKind::Embree || v.settings.embreeMode == AccelSettings{}.embreeMode) vs.push_back(v);
  std::vector<std::unique_ptr<Accelerator>> accels;
  for (const Variant& v : vs) accels.push_back(buildAccel(v.kind, geometry, v.settings));
  std::vector<std::vector<double>> insertUs(vs.size());
  for (int bin = 0; bin < kBins; ++bin) {
    const float lo = std::pow(10.0f, -4.0f + 0.5f * float(bin)), hi = std::pow(10.0f, -4.0f + 0.5f * float(bin + 1));
    const std::vector<GeometryId> probes = addObjects(geometry, rng, kBatch, lo, hi);
    const std::vector<OpResult> results = timeInsertRemove(accels, probes, target, context.repeats());
    for (std::size_t a = 0; a < vs.size(); ++a) {
      insertUs[a].push_back(results[a].insertUs);
      for (bool insert : {true, false})
        report.addRow({{"sweep", "size"},
                       {"n", kPopulation},
                       {"size_lo", lo},
                       {"size_hi", hi},
                       {"size", std::sqrt(lo * hi)},
                       {"accel", vs[a].label},
                       {"op", insert ? "insert" : "delete"},
                       {"batch", kBatch},
                       {"rounds", results[a].rounds},
                       {"us_per_op", insert ? results[a].insertUs : results[a].removeUs},
                       {"cells_per_insert", results[a].cellsPerInsert},
                       {"rebuilds", results[a].rebuilds}});
    }
    context.log << "  size " << lo << " .. " << hi << ": hgrid insert " << results[1].insertUs << " us, igrid "
                << results[0].insertUs << " us\n";
    // Out of the geometry again, so the next bin's population is the same.
    for (GeometryId id : probes) geometry.remove(id);
  }
  for (std::size_t a = 0; a < 2; ++a)
    report.setHeadline(vs[a].label + "_insert_largest_over_smallest_size", insertUs[a].back() / insertUs[a].front());
}

BenchReport runScalingSuite(const BenchContext& context) {
  BenchReport report("scaling");
  sweepN(context, report);
  sweepSize(context, report);
  report.addPlot({.file = "scaling-n.png",
                  .title = "Cost of one insert / delete vs scene size (small random objects)",
                  .x = "n",
                  .y = "us_per_op",
                  .xLabel = "objects in the structure",
                  .yLabel = "us per object",
                  .series = {"accel"},
                  .panel = "op",
                  .where = {{"sweep", "n"}},
                  .logX = true,
                  .logY = true});
  report.addPlot({.file = "scaling-size.png",
                  .title = "Cost of one insert / delete vs object size (10^4 objects present)",
                  .x = "size",
                  .y = "us_per_op",
                  .xLabel = "object edge / scene edge",
                  .yLabel = "us per object",
                  .series = {"accel"},
                  .panel = "op",
                  .where = {{"sweep", "size"}},
                  .logX = true,
                  .logY = true});
  report.addPlot({.file = "scaling-memory.png",
                  .title = "Memory per object after the build",
                  .x = "n",
                  .y = "bytes_per_object",
                  .xLabel = "objects",
                  .yLabel = "bytes per object",
                  .series = {"accel"},
                  .where = {{"sweep", "memory"}},
                  .logX = true,
                  .logY = true});
  report.addNote("us_per_op = median over repeats of (phase time / batch objects); a phase is `batch` inserts "
                 "(or removals) and one commit: for bvh and embree the commit's rebuild or refit, shared by the batch");
  report.addNote("cells_per_insert = mean lastInsertCellCount over the batch (grids only)");
  report.addNote("memory rows: stats().memoryBytes after the build; embree = its device memory monitor plus our "
                 "shared buffers; bytes_per_cell is per grid cell or BVH node");
  report.addNote("*_slope = least-squares slope of log(us) against log(N): 0 is constant time");
  return report;
}

const SuiteRegistration kSuite{
    {60, "scaling", "insert/delete cost vs scene size and object size; memory per object and per cell", runScalingSuite}};

}  // namespace

}  // namespace hgrid::bench
