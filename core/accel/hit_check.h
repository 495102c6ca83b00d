// Comparing one structure's answers with an oracle's, ray by ray: the rule
// that `hgrid check` and the tests share.
//
// Two answers agree when both miss, or both hit with distances within
// relative * scale, where scale = max(1, t, (|origin| + |hit point|) / |d|)
// (max norms) is the size of the float error a distance can carry. The
// object ids must be equal, with one exception: a tie, where the ray really
// does hit both objects at that distance (checked by intersecting each with
// the shared geometry routines), as where a sphereflake child touches its
// parent or two triangles share an edge.
//
// When the oracle's kernels are not ours (Embree), a ray whose answer is
// decided by one rounding can come out either way in two correct kernels: a
// hit near a triangle's edge, or a ray in its plane; a sphere grazed near its
// silhouette; a hit at a distance within rounding of the origin. "Near" is a
// band of 1e-3 (barycentric, or relative to the radius) plus 8 ulps of the
// coordinates involved measured against the triangle's smallest altitude or
// the sphere's radius, so a shape small against its distance from the origin
// is ambiguous everywhere. Such disagreements are counted as ambiguous, apart
// from mismatches. With the same kernels (brute force) nothing is excused.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "accel/accelerator.h"

namespace hgrid {

struct Tolerance {
  float relative = 1e-5f;
  bool sameKernels = true;  // false: excuse disagreements at decision boundaries
};

// Documented in the README.
inline constexpr Tolerance kBruteTolerance{1e-5f, true};    // same intersection routines: only ties differ
inline constexpr Tolerance kEmbreeTolerance{2e-4f, false};  // Embree's own sphere and triangle kernels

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
// each structure against those answers.
std::vector<Answer> closestHits(const Accelerator& accel, std::span<const Ray> rays);
CheckReport checkAgainstAnswers(const SceneGeometry& geometry, std::span<const Answer> expected,
                                const Accelerator& actual, std::span<const Ray> rays, Tolerance tolerance,
                                bool checkOcclusion = true);

std::string describeRay(const Ray& ray);

}  // namespace hgrid
