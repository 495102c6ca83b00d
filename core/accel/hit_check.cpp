#include "accel/hit_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace hgrid {

namespace {
constexpr std::size_t kMaxExamples = 5;
constexpr float kEdgeBand = 1e-3f;        // barycentric / relative-radius band of an ambiguous hit

float maxAbs(const glm::vec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

// The float error a hit distance can carry, in units of t.
float distanceScale(const Ray& ray, float t) {
  const float d = glm::length(ray.direction);
  return std::max({1.0f, std::fabs(t), (maxAbs(ray.origin) + maxAbs(ray.at(t))) / d});
}

bool closeEnough(const Ray& ray, float a, float b, Tolerance tolerance) {
  return std::fabs(a - b) <= tolerance.relative * distanceScale(ray, b);
}

// Does the ray hit this object (on its own) at about distance t?
bool hitsAt(const SceneGeometry& geometry, ObjectId id, const Ray& ray, float t, Tolerance tolerance) {
  if (!geometry.alive(id)) return false;
  Hit h;
  if (!geometry.intersect(id, TraceRay(ray), ray.tMin, ray.tMax, h)) return false;
  return closeEnough(ray, h.t, t, tolerance);
}

// The band, in barycentric or relative-radius units, within which two
// correct float kernels may decide a hit differently: a fixed part, plus the
// rounding of coordinates of this magnitude measured against the shape's size.
float ambiguityBand(float coordinateMagnitude, float shapeSize) {
  constexpr float kRoundingUlps = 8.0f * std::numeric_limits<float>::epsilon();
  return kEdgeBand + kRoundingUlps * coordinateMagnitude / std::max(shapeSize, 1e-30f);
}

bool nearTriangleEdge(const Hit& h, const Triangle& tri, const Ray& ray) {
  const glm::vec3 n = tri.geometricNormal();
  const float nl = glm::length(n), dl = glm::length(ray.direction);
  // Seen edge-on, the whole triangle is a decision boundary.
  if (!(nl > 0.0f) || std::fabs(glm::dot(n, ray.direction)) <= kEdgeBand * nl * dl) return true;
  const float longestEdge = std::max(
      {glm::length(tri.v1 - tri.v0), glm::length(tri.v2 - tri.v1), glm::length(tri.v0 - tri.v2)});
  const float altitude = nl / longestEdge;
  const float band = ambiguityBand(maxAbs(ray.origin) + maxAbs(ray.at(h.t)), altitude);
  return std::min({h.u, h.v, 1.0f - h.u - h.v}) <= band;
}

// Is this hit decided by a rounding, so that another correct kernel may differ?
bool atDecisionBoundary(const SceneGeometry& geometry, const Ray& ray, const Answer& a, Tolerance tolerance) {
  if (!a.hit) return false;
  const Hit& h = a.data;
  if (std::fabs(h.t) * glm::length(ray.direction) <= tolerance.relative * (maxAbs(ray.origin) + 1.0f)) return true;
  if (!geometry.alive(h.object)) return false;
  const Shape& shape = geometry.shape(h.object);
  if (const auto* s = std::get_if<Sphere>(&shape)) {
    const glm::vec3 f = ray.origin - s->center;
    const glm::vec3& d = ray.direction;
    const glm::vec3 perp = f - (glm::dot(f, d) / glm::dot(d, d)) * d;
    const float band = ambiguityBand(maxAbs(s->center) + maxAbs(ray.origin), s->radius);
    return glm::length(perp) >= s->radius * (1.0f - band);
  }
  if (const auto* tri = std::get_if<Triangle>(&shape)) return nearTriangleEdge(h, *tri, ray);
  const auto& inst = std::get<MeshInstance>(shape);
  const MeshAsset& mesh = inst.blas->mesh();
  if (h.primitive >= mesh.triangleCount()) return false;
  const glm::mat4 toObject = glm::inverse(inst.objectToWorld);
  const Ray local{glm::vec3(toObject * glm::vec4(ray.origin, 1.0f)),
                  glm::vec3(toObject * glm::vec4(ray.direction, 0.0f)), ray.tMin, ray.tMax};
  return nearTriangleEdge(h, mesh.triangle(h.primitive), local);
}
}  // namespace

Agreement compareAnswers(const SceneGeometry& geometry, const Ray& ray, const Answer& expected,
                         const Answer& actual, Tolerance tolerance) {
  const auto disagree = [&] {
    const bool excused = !tolerance.sameKernels && (atDecisionBoundary(geometry, ray, expected, tolerance) ||
                                                    atDecisionBoundary(geometry, ray, actual, tolerance));
    return excused ? Agreement::Ambiguous : Agreement::Mismatch;
  };
  if (!expected.hit && !actual.hit) return Agreement::Same;
  if (expected.hit != actual.hit) return disagree();
  if (!closeEnough(ray, actual.data.t, expected.data.t, tolerance)) return disagree();
  if (actual.data.object == expected.data.object) return Agreement::Same;
  const bool tie = hitsAt(geometry, expected.data.object, ray, expected.data.t, tolerance) &&
                   hitsAt(geometry, actual.data.object, ray, expected.data.t, tolerance);
  return tie ? Agreement::Tie : disagree();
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
                               std::span<const Ray> rays, Tolerance tolerance, bool checkOcclusion) {
  return checkAgainstAnswers(geometry, closestHits(oracle, rays), actual, rays, tolerance, checkOcclusion);
}

CheckReport checkAgainstAnswers(const SceneGeometry& geometry, std::span<const Answer> expectedAnswers,
                                const Accelerator& actual, std::span<const Ray> rays, Tolerance tolerance,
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
    if (agreement[i] == Agreement::Ambiguous) ++report.ambiguous;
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
