#include "check/structure_comparison.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <span>
#include <stdexcept>
#include <unordered_map>

#include "accel/accelerator.h"
#include "check/hit_check.h"
#include "check/random_edits.h"
#include "check/ray_batch.h"
#include "check/timing.h"
#include "scene/scene_shapes.h"

namespace hgrid {

namespace {

constexpr double kStepOfDiagonal = 0.01;    // the selection's step: 1 % of the scene's diagonal
constexpr std::size_t kOracleChunk = 2048;  // brute force rays between two polls of the cancel flag

struct Cancelled {};

// Every stride-th ray, from the first.
std::vector<Ray> everyNth(const std::vector<Ray>& rays, std::uint64_t stride) {
  std::vector<Ray> sample;
  sample.reserve(rays.size() / stride + 1);
  for (std::size_t i = 0; i < rays.size(); i += stride) sample.push_back(rays[i]);
  return sample;
}

// The objects to move, as geometry ids, with their shapes now and one step away.
struct MovedObjects {
  std::vector<GeometryId> ids;
  std::vector<Shape> home, away;
};

MovedObjects movedObjects(const ComparisonRequest& request, const SceneGeometryView& view, float step) {
  std::unordered_map<SceneObjectId, GeometryId> geometryIds;
  for (GeometryId id = 0; id < view.objectIndex.size(); ++id)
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

// One run: its request, the scene's geometry and rays, the structures, and
// the steps it reports.
class Comparison {
 public:
  Comparison(const ComparisonRequest& request, const ComparisonCallbacks& callbacks)
      : m_request(request), m_callbacks(callbacks), m_view(buildGeometry(request.scene)) {}

  ComparisonResult run() {
    ComparisonResult result;
    result.setup = prepare();
    if (m_callbacks.onSetup) m_callbacks.onSetup(result.setup);
    for (AccelKind kind : comparedAccelKinds()) {
      m_rows.push_back({.kind = kind, .checkedRays = result.setup.checkedRays});
      m_accels.push_back(nullptr);
    }
    for (std::size_t k = 0; k < m_rows.size(); ++k) build(k);
    for (std::size_t k = 0; k < m_rows.size(); ++k) check(k);
    timeTraces();
    if (!m_moved.ids.empty()) timeUpdates();
    result.rows = std::move(m_rows);
    return result;
  }

 private:
  int repeats() const { return m_request.repeats; }
  std::string nameOf(std::size_t k) const { return std::string(accelName(m_rows[k].kind)); }

  // The next step, after a poll of the cancel flag.
  void step(const std::string& what) {
    if (m_callbacks.cancelled && m_callbacks.cancelled()) throw Cancelled{};
    if (m_callbacks.onProgress) m_callbacks.onProgress({m_done, m_total, what});
    ++m_done;
  }

  ComparisonSetup prepare() {
    const RaySize size = fittedRaySize(m_request.width, m_request.height, m_request.maxSide);
    const std::size_t kinds = comparedAccelKinds().size();
    SceneGeometry& geometry = m_view.geometry;
    const Aabb bounds = geometry.sceneBounds();
    const float stepLength = float(kStepOfDiagonal) * std::max(bounds.diagonal(), 1e-3f);
    m_moved = movedObjects(m_request, m_view, stepLength);
    // Rays and oracle, a build and a check each, the trace rounds, the update rounds.
    const auto totalSteps = [&](bool shadow) {
      return 2 + 2 * int(kinds) + (shadow ? 2 : 1) * (repeats() + 1) + (m_moved.ids.empty() ? 0 : repeats() + 1);
    };
    m_total = totalSteps(!m_request.scene.pointLights.empty());

    // The bench's rays: shadow rays from Embree's hits, as `hgrid bench embree` makes them.
    step("making the rays");
    {
      const auto reference = makeAccelerator(AccelKind::Embree, m_request.scene.settings.accelSettings);
      reference->build(geometry);
      reference->commit();
      m_batch = makeRayBatch(m_request.scene, m_view, *reference, m_request.camera, size.width, size.height);
    }
    m_total = totalSteps(!m_batch.shadow.empty());

    ComparisonSetup setup;
    setup.width = size.width;
    setup.height = size.height;
    setup.threads = resolveThreads(m_request.threads);
    setup.repeats = repeats();
    setup.primaryRays = m_batch.primary.size();
    setup.shadowRays = m_batch.shadow.size();
    setup.pointLights = m_request.scene.pointLights.size();
    setup.moved = m_moved.ids.size();
    setup.stepLength = stepLength;
    // Brute force tests every object on every ray it answers.
    const double tests = double(setup.primaryRays + setup.shadowRays) * double(std::max<std::size_t>(1, geometry.liveCount()));
    setup.checkStride = std::max<std::uint64_t>(1, std::uint64_t(std::ceil(tests / double(m_request.oracleBudget))));
    m_checked = {everyNth(m_batch.primary, setup.checkStride), everyNth(m_batch.shadow, setup.checkStride)};
    setup.checkedRays = m_checked[0].size() + m_checked[1].size();

    step("brute force answering " + std::to_string(setup.checkedRays) + " rays");
    const auto brute = makeAccelerator(AccelKind::Brute);
    brute->build(geometry);
    setup.oracleMs = 1e3 * secondsOf([&] {
      for (int kind = 0; kind < 2; ++kind) m_answers[kind] = oracleAnswers(*brute, m_checked[kind]);
    });
    return setup;
  }

  // Brute force's answers, a chunk at a time so that a cancel is seen.
  std::vector<Answer> oracleAnswers(const Accelerator& brute, const std::vector<Ray>& rays) const {
    std::vector<Answer> answers;
    answers.reserve(rays.size());
    for (std::size_t first = 0; first < rays.size(); first += kOracleChunk) {
      if (m_callbacks.cancelled && m_callbacks.cancelled()) throw Cancelled{};
      const std::span<const Ray> chunk(rays.data() + first, std::min(kOracleChunk, rays.size() - first));
      const std::vector<Answer> part = closestHits(brute, chunk);
      answers.insert(answers.end(), part.begin(), part.end());
    }
    return answers;
  }

  // The median of `repeats` builds, the last one kept. A structure that
  // fails to build is, as `hgrid check` counts it, wrong on every ray.
  void build(std::size_t k) {
    step("building " + nameOf(k));
    StructureRow& row = m_rows[k];
    try {
      std::vector<double> seconds;
      for (int r = 0; r < repeats(); ++r) {
        m_accels[k].reset();
        seconds.push_back(secondsOf([&] {
          m_accels[k] = makeAccelerator(row.kind, m_request.scene.settings.accelSettings);
          m_accels[k]->build(m_view.geometry);
          m_accels[k]->commit();
        }));
      }
      row.buildMs = 1e3 * median(std::move(seconds));
      row.memoryBytes = m_accels[k]->stats().memoryBytes;
    } catch (const std::exception& e) {
      m_accels[k].reset();
      row.failure = e.what();
      row.mismatches = row.checkedRays;
    }
  }

  // As built, as `hgrid check` checks, before any update moves anything.
  void check(std::size_t k) {
    step("checking " + nameOf(k) + " against brute force");
    if (!m_accels[k]) return;
    StructureRow& row = m_rows[k];
    const Tolerance tolerance = toleranceBetween(AccelKind::Brute, row.kind);
    for (int kind = 0; kind < 2; ++kind) {
      const CheckReport report = checkAgainstAnswers(m_view.geometry, m_answers[kind], *m_accels[k], m_checked[kind], tolerance);
      row.mismatches += report.mismatches + report.occlusionMismatches;
      row.ambiguous += report.ambiguous;
      row.ties += report.ties;
    }
  }

  // Round r traces every structure once; round 0 is the warm-up.
  void timeTraces() {
    const int threads = m_request.threads;
    for (const bool shadow : {false, true}) {
      const std::vector<Ray>& rays = shadow ? m_batch.shadow : m_batch.primary;
      if (rays.empty()) continue;
      std::vector<std::vector<double>> seconds(m_rows.size());
      for (int r = 0; r <= repeats(); ++r) {
        step(std::string("tracing ") + (shadow ? "shadow" : "primary") + " rays, " +
             (r == 0 ? std::string("warm-up") : "run " + std::to_string(r) + " of " + std::to_string(repeats())));
        for (std::size_t k = 0; k < m_rows.size(); ++k) {
          if (!m_accels[k]) continue;
          const Accelerator& accel = *m_accels[k];
          const double s = secondsOf([&] {
            // The bench's rays, in pixel order: coherent, as the bench traces them.
            shadow ? traceOccluded(accel, rays, threads, RayCoherence::Coherent)
                   : traceClosest(accel, rays, threads, RayCoherence::Coherent);
          });
          if (r > 0) seconds[k].push_back(s);
        }
      }
      for (std::size_t k = 0; k < m_rows.size(); ++k) {
        if (!m_accels[k]) continue;
        const double mrays = mraysPerSecond(rays.size(), median(seconds[k]));
        if (shadow)
          m_rows[k].shadowMrays = mrays;
        else
          m_rows[k].primaryMrays = mrays;
      }
    }
  }

  // Each round trip moves the objects away in the geometry and updates and
  // commits every structure (each timed), then the same back. Every
  // structure is up to date with the geometry between round trips, and the
  // geometry is as it was at the end.
  void timeUpdates() {
    std::vector<std::vector<double>> seconds(m_rows.size());
    const auto moveTo = [&](const std::vector<Shape>& shapes, bool timed) {
      for (std::size_t i = 0; i < m_moved.ids.size(); ++i) m_view.geometry.set(m_moved.ids[i], shapes[i]);
      for (std::size_t k = 0; k < m_rows.size(); ++k) {
        if (!m_accels[k]) continue;
        Accelerator& accel = *m_accels[k];
        const double s = secondsOf([&] {
          for (GeometryId id : m_moved.ids) accel.update(id);
          accel.commit();
        });
        if (timed) seconds[k].push_back(s);
      }
    };
    for (int r = 0; r <= repeats(); ++r) {
      step("updating the selection, " + (r == 0 ? std::string("warm-up")
                                                 : "round trip " + std::to_string(r) + " of " + std::to_string(repeats())));
      moveTo(m_moved.away, r > 0);
      moveTo(m_moved.home, r > 0);
    }
    for (std::size_t k = 0; k < m_rows.size(); ++k)
      if (m_accels[k]) m_rows[k].updateMs = 1e3 * median(seconds[k]);
  }

  const ComparisonRequest& m_request;
  const ComparisonCallbacks& m_callbacks;
  SceneGeometryView m_view;  // the structures keep references to its geometry
  RayBatch m_batch;
  MovedObjects m_moved;
  std::array<std::vector<Ray>, 2> m_checked;     // primary, shadow: every checkStride-th ray
  std::array<std::vector<Answer>, 2> m_answers;  // brute force's answers to them
  std::vector<StructureRow> m_rows;
  std::vector<std::unique_ptr<Accelerator>> m_accels;  // null: failed to build
  int m_done = 0, m_total = 1;
};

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
  fittedRaySize(request.width, request.height, request.maxSide);  // a bad size fails before any work
  try {
    return Comparison(request, callbacks).run();
  } catch (const Cancelled&) {
    return {.cancelled = true};
  }
}

}  // namespace hgrid
