#include "accel/hit_check.h"

#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace hgrid {

namespace {
constexpr std::size_t kMaxExamples = 5;

bool closeEnough(float a, float b, float tolerance) {
  return std::fabs(a - b) <= tolerance * std::max(1.0f, std::fabs(b));
}

// Does the ray hit this object (on its own) at about distance t?
bool hitsAt(const SceneGeometry& geometry, ObjectId id, const Ray& ray, float t, float tolerance) {
  if (!geometry.alive(id)) return false;
  Hit h;
  if (!geometry.intersect(id, TraceRay(ray), ray.tMin, ray.tMax, h)) return false;
  return closeEnough(h.t, t, tolerance);
}
}  // namespace

Agreement compareAnswers(const SceneGeometry& geometry, const Ray& ray, const Answer& expected,
                         const Answer& actual, float tolerance) {
  if (!expected.hit && !actual.hit) return Agreement::Same;
  if (expected.hit != actual.hit) return Agreement::Mismatch;
  if (!closeEnough(actual.data.t, expected.data.t, tolerance)) return Agreement::Mismatch;
  if (actual.data.object == expected.data.object) return Agreement::Same;
  const bool tie = hitsAt(geometry, expected.data.object, ray, expected.data.t, tolerance) &&
                   hitsAt(geometry, actual.data.object, ray, expected.data.t, tolerance);
  return tie ? Agreement::Tie : Agreement::Mismatch;
}

Answer closestHit(const Accelerator& accel, const Ray& ray) {
  Answer a;
  a.hit = accel.intersect(ray, a.data);
  return a;
}

std::string describeRay(const Ray& r) {
  std::ostringstream s;
  s.precision(9);
  s << r.origin.x << " " << r.origin.y << " " << r.origin.z << " " << r.direction.x << " " << r.direction.y << " "
    << r.direction.z << " " << r.tMin << " " << r.tMax;
  return s.str();
}

std::vector<Answer> closestHits(const Accelerator& accel, std::span<const Ray> rays) {
  std::vector<Answer> answers(rays.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) answers[i] = closestHit(accel, rays[i]);
  });
  return answers;
}

CheckReport checkAgainstOracle(const SceneGeometry& geometry, const Accelerator& oracle, const Accelerator& actual,
                               std::span<const Ray> rays, float tolerance, bool checkOcclusion) {
  return checkAgainstAnswers(geometry, closestHits(oracle, rays), actual, rays, tolerance, checkOcclusion);
}

CheckReport checkAgainstAnswers(const SceneGeometry& geometry, std::span<const Answer> expectedAnswers,
                                const Accelerator& actual, std::span<const Ray> rays, float tolerance,
                                bool checkOcclusion) {
  if (expectedAnswers.size() != rays.size())
    throw std::invalid_argument("checkAgainstAnswers: " + std::to_string(expectedAnswers.size()) +
                                " answers for " + std::to_string(rays.size()) + " rays");
  std::vector<Agreement> agreement(rays.size());
  std::vector<std::uint8_t> occlusionWrong(rays.size(), 0);
  std::vector<Answer> actualAnswers(rays.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      actualAnswers[i] = closestHit(actual, rays[i]);
      agreement[i] = compareAnswers(geometry, rays[i], expectedAnswers[i], actualAnswers[i], tolerance);
      // A near-tangent hit may legitimately differ between kernels; any-hit is
      // compared only where the closest hit is clear of tolerance trouble.
      if (checkOcclusion && agreement[i] == Agreement::Same)
        occlusionWrong[i] = actual.occluded(rays[i]) != expectedAnswers[i].hit;
    }
  });
  CheckReport report;
  report.rays = rays.size();
  for (std::size_t i = 0; i < rays.size(); ++i) {
    if (agreement[i] == Agreement::Tie) ++report.ties;
    const bool bad = agreement[i] == Agreement::Mismatch || occlusionWrong[i];
    if (agreement[i] == Agreement::Mismatch) ++report.mismatches;
    if (occlusionWrong[i]) ++report.occlusionMismatches;
    if (bad && report.examples.size() < kMaxExamples) {
      std::ostringstream s;
      s.precision(9);
      const auto show = [&](const Answer& a) {
        if (!a.hit) return std::string("miss");
        std::ostringstream o;
        o.precision(9);
        o << "object " << a.data.object << " t " << a.data.t;
        return o.str();
      };
      s << "ray " << i << " [" << describeRay(rays[i]) << "]: expected " << show(expectedAnswers[i]) << ", got "
        << show(actualAnswers[i]);
      if (occlusionWrong[i]) s << " (occluded() disagrees)";
      report.examples.push_back(s.str());
    }
  }
  return report;
}

}  // namespace hgrid
