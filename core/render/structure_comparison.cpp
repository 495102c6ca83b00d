#include "render/structure_comparison.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <stdexcept>
#include <unordered_map>

#include "accel/accelerator.h"
#include "accel/hit_check.h"
#include "accel/random_edits.h"
#include "render/ray_batch.h"
#include "scene/scene_shapes.h"

namespace hgrid {

namespace {

constexpr double kStepOfDiagonal = 0.01;     // the selection's step: 1 % of the scene's diagonal
constexpr std::size_t kOracleChunk = 2048;   // brute force rays between two polls of the cancel flag

struct Cancelled {};

class Run {
 public:
  Run(const ComparisonRequest& request, const ComparisonCallbacks& callbacks)
      : m_request(request), m_callbacks(callbacks) {}

  void poll() const {
    if (m_callbacks.cancelled && m_callbacks.cancelled()) throw Cancelled{};
  }

  // The median of m_request.repeats timed runs after one untimed warm-up.
  template <class Job>
  double medianSeconds(Job&& job) const {
    job();
    std::vector<double> seconds;
    for (int r = 0; r < m_request.repeats; ++r) {
      poll();
      seconds.push_back(timed(job));
    }
    return median(std::move(seconds));
  }

  template <class Job>
  static double timed(Job&& job) {
    const auto start = std::chrono::steady_clock::now();
    job();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  static double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  }

  const ComparisonRequest& request() const { return m_request; }
  const ComparisonCallbacks& callbacks() const { return m_callbacks; }

 private:
  const ComparisonRequest& m_request;
  const ComparisonCallbacks& m_callbacks;
};

// Every stride-th ray, from the first.
std::vector<Ray> everyNth(const std::vector<Ray>& rays, std::uint64_t stride) {
  std::vector<Ray> sample;
  sample.reserve(rays.size() / stride + 1);
  for (std::size_t i = 0; i < rays.size(); i += stride) sample.push_back(rays[i]);
  return sample;
}

// Brute force's answers, a chunk at a time so that a cancel is seen.
std::vector<Answer> oracleAnswers(const Run& run, const Accelerator& brute, const std::vector<Ray>& rays) {
  std::vector<Answer> answers;
  answers.reserve(rays.size());
  for (std::size_t first = 0; first < rays.size(); first += kOracleChunk) {
    run.poll();
    const std::span<const Ray> chunk(rays.data() + first, std::min(kOracleChunk, rays.size() - first));
    const std::vector<Answer> part = closestHits(brute, chunk);
    answers.insert(answers.end(), part.begin(), part.end());
  }
  return answers;
}

// The objects to move, as geometry ids, with their shapes now and one step away.
struct MovedObjects {
  std::vector<ObjectId> ids;
  std::vector<Shape> home, away;
};

MovedObjects movedObjects(const ComparisonRequest& request, const SceneGeometryView& view, float step) {
  std::unordered_map<SceneObjectId, ObjectId> geometryIds;
  for (ObjectId id = 0; id < view.objectIndex.size(); ++id)
    geometryIds.emplace(request.scene.objects[view.objectIndex[id]].id, id);
  MovedObjects moved;
  for (SceneObjectId objectId : request.moved) {
    const auto it = geometryIds.find(objectId);
    if (it == geometryIds.end() || std::find(moved.ids.begin(), moved.ids.end(), it->second) != moved.ids.end())
      continue;
    moved.ids.push_back(it->second);
    moved.home.push_back(view.geometry.shape(it->second));
    moved.away.push_back(translated(moved.home.back(), glm::vec3(step, 0.0f, 0.0f)));
  }
  return moved;
}

// Milliseconds of update() of every moved object and commit(), the median
// over round trips (away and back, each timed). The geometry is as it was
// afterwards.
double updateMilliseconds(const Run& run, Accelerator& accel, SceneGeometry& geometry, const MovedObjects& moved) {
  const auto moveTo = [&](const std::vector<Shape>& shapes) {
    for (std::size_t i = 0; i < moved.ids.size(); ++i) geometry.set(moved.ids[i], shapes[i]);
    return Run::timed([&] {
      for (ObjectId id : moved.ids) accel.update(id);
      accel.commit();
    });
  };
  std::vector<double> seconds;
  for (int r = 0; r <= run.request().repeats; ++r) {  // the first round trip warms up
    run.poll();
    const double away = moveTo(moved.away), back = moveTo(moved.home);
    if (r == 0) continue;
    seconds.push_back(away);
    seconds.push_back(back);
  }
  return 1e3 * Run::median(std::move(seconds));
}

struct CheckedRays {
  std::vector<Ray> primary, shadow;
  std::vector<Answer> primaryAnswers, shadowAnswers;
};

StructureRow measure(const Run& run, AccelKind kind, SceneGeometry& geometry, const RayBatch& batch,
                     const CheckedRays& checked, const MovedObjects& moved) {
  const ComparisonRequest& request = run.request();
  StructureRow row;
  row.kind = kind;
  row.checkedRays = checked.primary.size() + checked.shadow.size();
  std::unique_ptr<Accelerator> accel;
  try {
    std::vector<double> seconds;
    for (int r = 0; r < request.repeats; ++r) {
      run.poll();
      accel.reset();
      seconds.push_back(Run::timed([&] {
        accel = makeAccelerator(kind, request.scene.settings.accelSettings);
        accel->build(geometry);
        accel->commit();
      }));
    }
    row.buildMs = 1e3 * Run::median(std::move(seconds));
  } catch (const std::exception& e) {
    // As `hgrid check` counts it: wrong on every ray.
    row.failure = e.what();
    row.mismatches = row.checkedRays;
    return row;
  }
  row.memoryBytes = accel->stats().memoryBytes;

  const int threads = request.threads;
  row.primaryMrays = mraysPerSecond(batch.primary.size(),
                                    run.medianSeconds([&] { traceClosest(*accel, batch.primary, threads); }));
  if (!batch.shadow.empty())
    row.shadowMrays = mraysPerSecond(batch.shadow.size(),
                                     run.medianSeconds([&] { traceOccluded(*accel, batch.shadow, threads); }));

  // Checked as built, as `hgrid check` checks, before the update moves anything.
  const Tolerance tolerance = toleranceBetween(AccelKind::Brute, kind);
  for (const auto& [rays, answers] : {std::pair{&checked.primary, &checked.primaryAnswers},
                                      std::pair{&checked.shadow, &checked.shadowAnswers}}) {
    run.poll();
    const CheckReport report = checkAgainstAnswers(geometry, *answers, *accel, *rays, tolerance);
    row.mismatches += report.mismatches + report.occlusionMismatches;
    row.ambiguous += report.ambiguous;
    row.ties += report.ties;
  }

  if (!moved.ids.empty()) row.updateMs = updateMilliseconds(run, *accel, geometry, moved);
  return row;
}

}  // namespace

RaySize fittedRaySize(int width, int height, int maxSide) {
  if (width < 1 || height < 1 || maxSide < 1)
    throw std::invalid_argument("structure comparison: the size " + std::to_string(width) + "x" +
                                std::to_string(height) + " (at most " + std::to_string(maxSide) +
                                ") must be positive");
  const double scale = std::min(1.0, double(maxSide) / double(std::max(width, height)));
  return {std::max(1, int(std::lround(width * scale))), std::max(1, int(std::lround(height * scale)))};
}

ComparisonResult compareStructures(const ComparisonRequest& request, const ComparisonCallbacks& callbacks) {
  if (request.repeats < 1)
    throw std::invalid_argument("structure comparison: repeats must be at least 1, got " +
                                std::to_string(request.repeats));
  if (request.oracleBudget < 1) throw std::invalid_argument("structure comparison: the oracle's budget must be positive");
  const RaySize size = fittedRaySize(request.width, request.height, request.maxSide);
  const Run run(request, callbacks);
  ComparisonResult result;
  try {
    SceneGeometryView view = buildGeometry(request.scene);
    SceneGeometry& geometry = view.geometry;

    // The bench's rays: shadow rays from Embree's hits, as `hgrid bench embree` makes them.
    RayBatch batch;
    {
      const auto reference = makeAccelerator(AccelKind::Embree, request.scene.settings.accelSettings);
      reference->build(geometry);
      reference->commit();
      batch = makeRayBatch(request.scene, view, *reference, request.camera, size.width, size.height);
    }

    ComparisonSetup& setup = result.setup;
    setup.width = size.width;
    setup.height = size.height;
    setup.threads = resolveThreads(request.threads);
    setup.primaryRays = batch.primary.size();
    setup.shadowRays = batch.shadow.size();
    setup.pointLights = request.scene.pointLights.size();
    // Brute force tests every object on every ray it answers.
    const double tests = double(setup.primaryRays + setup.shadowRays) * double(std::max<std::size_t>(1, geometry.liveCount()));
    setup.checkStride = std::max<std::uint64_t>(1, std::uint64_t(std::ceil(tests / double(request.oracleBudget))));

    CheckedRays checked{everyNth(batch.primary, setup.checkStride), everyNth(batch.shadow, setup.checkStride), {}, {}};
    setup.checkedRays = checked.primary.size() + checked.shadow.size();
    const Aabb bounds = geometry.sceneBounds();
    const float step = float(kStepOfDiagonal) * std::max(bounds.diagonal(), 1e-3f);
    const MovedObjects moved = movedObjects(request, view, step);
    setup.moved = moved.ids.size();
    setup.stepLength = step;

    const auto brute = makeAccelerator(AccelKind::Brute);
    brute->build(geometry);
    setup.oracleMs = 1e3 * Run::timed([&] {
      checked.primaryAnswers = oracleAnswers(run, *brute, checked.primary);
      checked.shadowAnswers = oracleAnswers(run, *brute, checked.shadow);
    });
    if (callbacks.onSetup) callbacks.onSetup(setup);

    for (AccelKind kind : comparedAccelKinds()) {
      run.poll();
      if (callbacks.onStructure) callbacks.onStructure(kind);
      result.rows.push_back(measure(run, kind, geometry, batch, checked, moved));
      if (callbacks.onRow) callbacks.onRow(result.rows.back());
    }
  } catch (const Cancelled&) {
    result.cancelled = true;
  }
  return result;
}

}  // namespace hgrid
