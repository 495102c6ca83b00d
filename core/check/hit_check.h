// Comparing one structure's answers with an oracle's, ray by ray: the rule
// that `hgrid check` and the tests share.
//
// Two answers agree when both miss, or both hit with distances within
// relative * scale, where scale = max(1, t, (|origin| + |hit point|) / |d|)
// (max norms) is the size of the float error a distance can carry. The
// object ids must be equal, with one exception: a tie, where our kernels hit
// both objects, each on its own, at distances equal within the same-kernel
// tolerance (a sphereflake child touching its parent, two triangles sharing
// an edge).
//
// When the oracle's kernels are not ours (Embree), a ray whose answer is
// decided by one rounding can come out either way in two correct kernels.
// Such a disagreement is counted as ambiguous, apart from mismatches, only
// when (1) a hit of either side is at a decision boundary: near a triangle's
// edge or in its plane, a sphere grazed near its silhouette, or within 16
// ulps of the origin ("near" is a band of 1e-3, barycentric or relative to
// the radius, plus 8 ulps of the coordinates involved against the triangle's
// smallest altitude or the sphere's radius), and (2) our own kernels, testing
// every object, give exactly the answer of the side that uses them, so a
// traversal error of ours is never excused. With the same kernels (brute
// force) nothing is excused.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "accel/accelerator.h"

namespace hgrid {

// Whose kernels are not ours: where Embree answers.
enum class ForeignKernels { None, Oracle, Checked };

struct Tolerance {
  float relative = 1e-5f;
  ForeignKernels foreign = ForeignKernels::None;
  bool sameKernels() const { return foreign == ForeignKernels::None; }
};

// Documented in design.md, "Numerics".
inline constexpr Tolerance kBruteTolerance{1e-5f, ForeignKernels::None};  // same routines: only ties differ
inline constexpr Tolerance kEmbreeTolerance{2e-4f, ForeignKernels::Checked};      // Embree checked against ours
inline constexpr Tolerance kEmbreeOracleTolerance{2e-4f, ForeignKernels::Oracle};  // ours checked against Embree

// The tolerance for `checked` against `oracle` (brute or embree): Embree's
// on either side, unless both are Embree.
Tolerance toleranceBetween(AccelKind oracle, AccelKind checked);

struct Answer {
  bool hit = false;
  Hit data;
};

enum class Agreement { Same, Tie, Ambiguous, Mismatch };

Agreement compareAnswers(const SceneGeometry& geometry, const Ray& ray, const Answer& expected,
                         const Answer& actual, Tolerance tolerance);

Answer closestHit(const Accelerator& accel, const Ray& ray);

struct CheckReport {
  std::uint64_t rays = 0;
  std::uint64_t mismatches = 0;
  std::uint64_t ties = 0;
  std::uint64_t ambiguous = 0;            // different kernels, decided by rounding (see above)
  std::uint64_t occlusionMismatches = 0;  // occluded() against the closest hit
  std::vector<std::string> examples;      // the first few mismatches, described
};

// Fire every ray at both structures (closest hit and, unless disabled, any
// hit) and count disagreements. Parallel over rays; deterministic result.
CheckReport checkAgainstOracle(const SceneGeometry& geometry, const Accelerator& oracle, const Accelerator& actual,
                               std::span<const Ray> rays, Tolerance tolerance, bool checkOcclusion = true);

// The same in two steps, so that several structures are checked against one
// run of a slow oracle: its closest hits once (answers[i] for rays[i]), then
// each structure against those answers. With `batches`, the structure
// answers through its batch calls (intersectBatch, occludedBatch) in batches
// of at most 256 rays with that coherence hint, instead of one call per ray.
std::vector<Answer> closestHits(const Accelerator& accel, std::span<const Ray> rays);
CheckReport checkAgainstAnswers(const SceneGeometry& geometry, std::span<const Answer> expected,
                                const Accelerator& actual, std::span<const Ray> rays, Tolerance tolerance,
                                bool checkOcclusion = true, std::optional<RayCoherence> batches = std::nullopt);

std::string describeRay(const Ray& ray);

}  // namespace hgrid
