// Comparing one structure's answers with an oracle's, ray by ray: the rule
// that `hgrid check` and the tests share.
//
// Two answers agree when both miss, or both hit with distances within
// tolerance * max(1, t). The object ids must be equal, with one exception: a
// tie, where the ray really does hit both objects at that distance (checked
// by intersecting each with the shared geometry routines), as where a
// sphereflake child touches its parent or two triangles share an edge.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "accel/accelerator.h"

namespace hgrid {

// Relative distance tolerances, documented in the README.
inline constexpr float kBruteTolerance = 1e-5f;   // same intersection routines: only ties differ
inline constexpr float kEmbreeTolerance = 2e-4f;  // Embree's own sphere and triangle kernels

struct Answer {
  bool hit = false;
  Hit data;
};

enum class Agreement { Same, Tie, Mismatch };

Agreement compareAnswers(const SceneGeometry& geometry, const Ray& ray, const Answer& expected,
                         const Answer& actual, float tolerance);

Answer closestHit(const Accelerator& accel, const Ray& ray);

struct CheckReport {
  std::uint64_t rays = 0;
  std::uint64_t mismatches = 0;
  std::uint64_t ties = 0;
  std::uint64_t occlusionMismatches = 0;  // occluded() against the closest hit
  std::vector<std::string> examples;      // the first few mismatches, described
};

// Fire every ray at both structures (closest hit and, unless disabled, any
// hit) and count disagreements. Parallel over rays; deterministic result.
CheckReport checkAgainstOracle(const SceneGeometry& geometry, const Accelerator& oracle, const Accelerator& actual,
                               std::span<const Ray> rays, float tolerance, bool checkOcclusion = true);

// The same in two steps, so that several structures are checked against one
// run of a slow oracle: its closest hits once (answers[i] for rays[i]), then
// each structure against those answers.
std::vector<Answer> closestHits(const Accelerator& accel, std::span<const Ray> rays);
CheckReport checkAgainstAnswers(const SceneGeometry& geometry, std::span<const Answer> expected,
                                const Accelerator& actual, std::span<const Ray> rays, float tolerance,
                                bool checkOcclusion = true);

std::string describeRay(const Ray& ray);

}  // namespace hgrid
