#include "check/hit_check.h"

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

#include "base/float_environment.h"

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

// Does the ray hit this object (on its own), and where?
bool ownHit(const SceneGeometry& geometry, GeometryId id, const Ray& ray, float& t) {
  if (!geometry.alive(id)) return false;
  Hit h;
  if (!geometry.intersect(id, TraceRay(ray), ray.tMin, ray.tMax, h)) return false;
  t = h.t;
  return true;
}

// A genuine tie: our kernels hit both objects, at distances equal to within
// the same-kernel tolerance.
bool isTie(const SceneGeometry& geometry, const Ray& ray, GeometryId a, GeometryId b) {
  float ta, tb;
  return ownHit(geometry, a, ray, ta) && ownHit(geometry, b, ray, tb) &&
         closeEnough(ray, ta, tb, kBruteTolerance);
}

// Our kernels' answer with every live object tested: the referee when two
// different kernels disagree.
Answer ownBruteForceAnswer(const SceneGeometry& geometry, const Ray& ray) {
  const TraceRay traceRay(ray);
  ClosestHitSearch<> search(geometry, traceRay, nullptr);
  for (GeometryId id : geometry.liveIds()) search.test(id);
  return {search.found(), search.hit()};
}

// The same-kernel rule: both miss, or the same object (or a genuine tie) at
// the same distance.
Agreement sameKernelAgreement(const SceneGeometry& geometry, const Ray& ray, const Answer& expected,
                              const Answer& actual, Tolerance tolerance) {
  if (!expected.hit && !actual.hit) return Agreement::Same;
  if (expected.hit != actual.hit || !closeEnough(ray, actual.data.t, expected.data.t, tolerance))
    return Agreement::Mismatch;
  if (actual.data.object == expected.data.object) return Agreement::Same;
  return isTie(geometry, ray, expected.data.object, actual.data.object) ? Agreement::Tie : Agreement::Mismatch;
}

// The band, in barycentric or relative-radius units, within which two
// correct float kernels may decide a hit differently: a fixed part, plus the
// rounding of coordinates of this magnitude measured against the shape's size.
float ambiguityBand(float coordinateMagnitude, float shapeSize) {
  constexpr float kRoundingUlps = 8.0f * std::numeric_limits<float>::epsilon();
  return kEdgeBand + kRoundingUlps * coordinateMagnitude / std::max(shapeSize, 1e-30f);
}

// An origin this close to a surface, relative to the coordinates involved,
// is on it: which side it starts on is a rounding.
constexpr float kOriginUlps = 16.0f * std::numeric_limits<float>::epsilon();

bool ambiguousTriangleHit(const Hit& h, const Triangle& tri, const Ray& ray) {
  const glm::vec3 n = tri.geometricNormal();
  const float nl = glm::length(n), dl = glm::length(ray.direction);
  // Seen edge-on, the whole triangle is a decision boundary.
  if (!(nl > 0.0f) || std::fabs(glm::dot(n, ray.direction)) <= kEdgeBand * nl * dl) return true;
  // Started on the triangle's plane: the only hit it can have is there, and
  // a kernel may take it or refuse it as within its rounding (ours refuses a
  // t below its error bound, which grows as the ray grazes the plane).
  const float planeDistance = std::fabs(glm::dot(n, ray.origin - tri.v0)) / nl;
  const float magnitude = maxAbs(ray.origin) + std::max({maxAbs(tri.v0), maxAbs(tri.v1), maxAbs(tri.v2)});
  if (planeDistance <= kOriginUlps * magnitude) return true;
  const float longestEdge = std::max(
      {glm::length(tri.v1 - tri.v0), glm::length(tri.v2 - tri.v1), glm::length(tri.v0 - tri.v2)});
  const float altitude = nl / longestEdge;
  const float band = ambiguityBand(maxAbs(ray.origin) + maxAbs(ray.at(h.t)), altitude);
  return std::min({h.u, h.v, 1.0f - h.u - h.v}) <= band;
}

// Is this hit decided by a rounding, so that another correct kernel may differ?
bool atDecisionBoundary(const SceneGeometry& geometry, const Ray& ray, const Answer& a) {
  if (!a.hit) return false;
  const Hit& h = a.data;
  // An origin on a surface: the hit is within a few ulps of the origin.
  if (std::fabs(h.t) * glm::length(ray.direction) <= kOriginUlps * (maxAbs(ray.origin) + 1.0f)) return true;
  if (!geometry.alive(h.object)) return false;
  const Shape& shape = geometry.shape(h.object);
  if (const auto* s = std::get_if<Sphere>(&shape)) {
    const glm::vec3 f = ray.origin - s->center;
    const glm::vec3& d = ray.direction;
    const glm::vec3 perp = f - (glm::dot(f, d) / glm::dot(d, d)) * d;
    const float band = ambiguityBand(maxAbs(s->center) + maxAbs(ray.origin), s->radius);
    return glm::length(perp) >= s->radius * (1.0f - band);
  }
  if (const auto* tri = std::get_if<Triangle>(&shape)) return ambiguousTriangleHit(h, *tri, ray);
  const auto& inst = std::get<MeshInstance>(shape);
  const MeshAsset& mesh = inst.blas->mesh();
  if (h.primitive >= mesh.triangleCount()) return false;
  // Barycentrics are affine invariant, and the rounding that matters is that
  // of world coordinates: judge the instance's triangle in world space.
  const Triangle local = mesh.triangle(h.primitive);
  const auto toWorld = [&](const glm::vec3& p) { return glm::vec3(inst.objectToWorld * glm::vec4(p, 1.0f)); };
  return ambiguousTriangleHit(h, Triangle{toWorld(local.v0), toWorld(local.v1), toWorld(local.v2)}, ray);
}
}  // namespace

Agreement compareAnswers(const SceneGeometry& geometry, const Ray& ray, const Answer& expected,
                         const Answer& actual, Tolerance tolerance) {
  const Agreement agreement = sameKernelAgreement(geometry, ray, expected, actual, tolerance);
  if (agreement != Agreement::Mismatch || tolerance.sameKernels()) return agreement;
  // Different kernels. Excused only when a hit of either side is decided by
  // a rounding...
  const bool atBoundary =
      atDecisionBoundary(geometry, ray, expected) || atDecisionBoundary(geometry, ray, actual);
  if (!atBoundary) return Agreement::Mismatch;
  // ...and when our own kernels, testing every object, give exactly the
  // answer of the side that uses them: a traversal error of ours is never
  // excused.
  const Answer& ours = tolerance.foreign == ForeignKernels::Oracle ? actual : expected;
  const Answer referee = ownBruteForceAnswer(geometry, ray);
  return sameKernelAgreement(geometry, ray, referee, ours, kBruteTolerance) != Agreement::Mismatch
             ? Agreement::Ambiguous
             : Agreement::Mismatch;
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

Tolerance toleranceBetween(AccelKind oracle, AccelKind checked) {
  if (oracle == AccelKind::Embree) return checked == AccelKind::Embree ? kBruteTolerance : kEmbreeOracleTolerance;
  return checked == AccelKind::Embree ? kEmbreeTolerance : kBruteTolerance;
}

std::vector<Answer> closestHits(const Accelerator& accel, std::span<const Ray> rays) {
  std::vector<Answer> answers(rays.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& range) {
    const IeeeFloatScope ieee;  // base/float_environment.h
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
                                bool checkOcclusion, std::optional<RayCoherence> batches) {
  if (expectedAnswers.size() != rays.size())
    throw std::invalid_argument("checkAgainstAnswers: " + std::to_string(expectedAnswers.size()) +
                                " answers for " + std::to_string(rays.size()) + " rays");
  std::vector<Agreement> agreement(rays.size());
  std::vector<std::uint8_t> occlusionWrong(rays.size(), 0);
  std::vector<Answer> actualAnswers(rays.size());
  std::vector<Hit> batchHits(batches ? rays.size() : 0);
  std::vector<std::uint8_t> batchBlocked(batches ? rays.size() : 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256), [&](const auto& range) {
    const IeeeFloatScope ieee;  // base/float_environment.h
    if (batches) {
      const std::size_t first = range.begin(), n = range.size();
      actual.intersectBatch(rays.subspan(first, n), std::span(batchHits).subspan(first, n), *batches);
      if (checkOcclusion)
        actual.occludedBatch(rays.subspan(first, n), std::span(batchBlocked).subspan(first, n), *batches);
    }
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      actualAnswers[i] = batches ? Answer{batchHits[i].valid(), batchHits[i]} : closestHit(actual, rays[i]);
      agreement[i] = compareAnswers(geometry, rays[i], expectedAnswers[i], actualAnswers[i], tolerance);
      // Any-hit is compared where the closest hits agree (ties included);
      // an ambiguous ray has no single right answer to compare with.
      if (checkOcclusion && (agreement[i] == Agreement::Same || agreement[i] == Agreement::Tie))
        occlusionWrong[i] = (batches ? bool(batchBlocked[i]) : actual.occluded(rays[i])) != expectedAnswers[i].hit;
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
