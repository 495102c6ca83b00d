// Speed beside error, structure by structure, for one scene and one view:
// what the studio's Tools > Compare Structures shows. Every
// structure of comparedAccelKinds() is built over the scene, traces the rays
// of `hgrid bench embree` (ray_batch.h: one primary ray per pixel centre,
// shadow rays from the hits to each point light) and has its answers to the
// same rays compared with brute force by the rule of `hgrid check`
// (hit_check.h, toleranceBetween), so its figures can be set beside theirs.
//
// Timing follows the bench's rule (app/bench/bench_timing.h): every figure
// is the median of a few runs after a warm-up, and the structures are timed
// interleaved (run 1 of each, then run 2 of each, ...), so a neighbour's
// burst, or the viewport rendering beside the comparison, slows all of them
// alike. The rays are traced on the threads asked for. Updating the
// selection is timed as the session does it: the objects set one small step
// away in the geometry, then update() each and commit() (timed), then back
// (timed). Brute force tests every object on every ray, so on a large scene
// it answers every k-th ray only (k keeps it within a budget of object
// tests); the setup says which. A caller's cancel flag is polled between
// steps.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "accel/accel_settings.h"
#include "scene/scene.h"

namespace hgrid {

struct ComparisonRequest {
  Scene scene;                         // a copy: its meshes are shared, immutable assets
  Camera camera;                       // the view
  int width = 256, height = 256;       // the view's size, fitted into maxSide (fittedRaySize)
  int maxSide = 512;
  std::vector<SceneObjectId> moved;    // the objects whose update is timed (the selection)
  int threads = 0;                     // tracing threads; 0 = every core
  int repeats = 3;                     // timed runs after one warm-up; each figure is their median
  std::uint64_t oracleBudget = 200'000'000;  // object tests brute force may spend on the check (~2 s)
};

// What a run fires, known before the first structure is measured.
struct ComparisonSetup {
  int width = 0, height = 0;  // one primary ray per pixel of this grid
  int threads = 0;
  int repeats = 0;  // timed runs of each figure
  std::uint64_t primaryRays = 0, shadowRays = 0;
  std::uint64_t pointLights = 0;
  std::uint64_t checkStride = 1;  // brute force answered every checkStride-th ray of each kind
  std::uint64_t checkedRays = 0;  // so many rays, primary and shadow
  std::uint64_t moved = 0;        // objects of the request's `moved` that are in the scene
  double stepLength = 0.0;        // how far they are moved
  double oracleMs = 0.0;          // brute force's time on the checked rays
};

struct StructureRow {
  AccelKind kind = AccelKind::Grid;
  std::string failure;  // not empty: the structure failed to build and nothing else was measured
  double buildMs = 0.0;
  std::optional<double> updateMs;     // none without objects to move
  double primaryMrays = 0.0;
  std::optional<double> shadowMrays;  // none without shadow rays
  std::uint64_t memoryBytes = 0;
  std::uint64_t checkedRays = 0;  // = setup.checkedRays
  std::uint64_t mismatches = 0;   // closest-hit and any-hit disagreements with brute force
  std::uint64_t ambiguous = 0;    // decided by rounding in Embree's kernels (hit_check.h)
  std::uint64_t ties = 0;
};

struct ComparisonResult {
  ComparisonSetup setup;
  std::vector<StructureRow> rows;  // comparedAccelKinds(), in its order; none when cancelled
  bool cancelled = false;
};

// Where a run is: `done` of `total` steps, the one starting now described.
struct ComparisonProgress {
  int done = 0, total = 1;
  std::string step;
};

// Called on the thread that runs the comparison.
struct ComparisonCallbacks {
  std::function<void(const ComparisonSetup&)> onSetup;
  std::function<void(const ComparisonProgress&)> onProgress;
  std::function<bool()> cancelled;  // polled between steps
};

// width x height scaled down, aspect kept, so that neither side exceeds
// maxSide; each side at least 1.
struct RaySize {
  int width = 1, height = 1;
};
RaySize fittedRaySize(int width, int height, int maxSide);

// Throws InvalidGeometry for a scene the engine cannot hold, and
// std::invalid_argument for a bad size, repeat count or budget.
ComparisonResult compareStructures(const ComparisonRequest& request, const ComparisonCallbacks& callbacks = {});

}  // namespace hgrid
