// Sphere and its ray intersection by the robust quadratic of Ray Tracing Gems
// ch. 7 (Haines et al., "Precision Improvements for Ray/Sphere
// Intersection"): the discriminant is formed from the perpendicular distance,
// and the two roots without cancellation, so tiny spheres far away and
// grazing rays stay accurate. Inputs whose squares would leave the float
// range (sphere_detail's window) are computed in double.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/ext/vector_double3.hpp>

#include "math/aabb.h"
#include "math/ray.h"

namespace hgrid {

struct Sphere {
  glm::vec3 center{0.0f};
  float radius = 1.0f;

  // Rounded outward: centre +- radius rounds to nearest, which far from the
  // origin (ulp > radius) would give a box inside the sphere it bounds. And
  // gamma(3) radius wider: the kernel rounds the origin's offset from the
  // centre, which can make a ray passing just outside the sphere tangent to
  // it and hit, and a slab test along an axis the ray runs parallel to is
  // exact, so the box must hold that hit (found by fuzz_edits: a ray two
  // denormals below a sphere touching the plane y = 0, and hit, since
  // -2.8e-45 - 7.8125 rounds to -7.8125). Along such an axis the offset is
  // all the kernel rounds there, and 2.5 ulps of the radius cover it.
  Aabb bounds() const {
    const float reach = std::fmin(radius + gamma(3) * radius, std::numeric_limits<float>::max());
    const glm::vec3 lo = center - glm::vec3(reach), hi = center + glm::vec3(reach);
    return {{nextFloatDown(lo.x), nextFloatDown(lo.y), nextFloatDown(lo.z)},
            {nextFloatUp(hi.x), nextFloatUp(hi.y), nextFloatUp(hi.z)}};
  }
  glm::vec3 normalAt(const glm::vec3& p) const;
};

// Throws InvalidGeometry for a NaN/Inf centre or a radius that is not > 0.
Sphere makeSphere(const glm::vec3& center, float radius);

namespace sphere_detail {

// The float kernel squares the direction, the radius and the origin's
// offset from the centre, and multiplies squares together: out of a window
// of magnitudes those leave the float range. A radius below 1e-19 squared
// to 0, and every ray near the centre's line "hit" it; |d| times the radius
// beyond 1.8e19 made the discriminant infinite and every ray missed
// (fuzz_edits found both). Within dot(d, d), r * r and dot(f, f) of at most
// 2^60 (and the first two at least 2^-60), every intermediate value stays a
// normal float (the bounds: |bHalf| <= 2^60, |k| <= 2^60, disc <= 2^121,
// q <= 2^62, roots <= 2^122). Outside, the same formulas run in double,
// where the squares and products of any float input are in range.
inline constexpr float kWindowLow = 0x1p-60f, kWindowHigh = 0x1p60f;

// NaN anywhere is outside too (and the double path answers a miss for it).
inline bool inFloatWindow(float a, float r2, float ff) {
  return a >= kWindowLow && a <= kWindowHigh && r2 >= kWindowLow && r2 <= kWindowHigh && ff <= kWindowHigh;
}

// The kernel of intersectSphere in T, from the float roots on.
template <class T>
bool nearestRoot(T a, T bHalf, T disc, T c, float tMin, float tMax, float& tHit) {
  if (disc < T(0)) return false;
  const T q = bHalf + std::copysign(std::sqrt(disc), bHalf);
  float t0 = float(c / q);
  float t1 = float(q / a);
  if (q == T(0)) t0 = t1 = 0.0f;  // origin at the centre's tangent point: c = 0 too
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tMin && t0 < tMax) {
    tHit = t0;
    return true;
  }
  if (t1 > tMin && t1 < tMax) {
    tHit = t1;
    return true;
  }
  return false;
}

// intersectSphere's formulas in double, for inputs outside the float window.
// Out of line: it is rare, and the SIMD kernels call it too.
[[gnu::noinline]] inline bool intersectSphereInDouble(const glm::vec3& center, float radius, const Ray& ray, float tMin, float tMax,
                                    float& tHit) {
  const glm::dvec3 d(ray.direction);
  const glm::dvec3 f = glm::dvec3(ray.origin) - glm::dvec3(center);
  const double a = glm::dot(d, d);
  const double bHalf = -glm::dot(f, d);
  const glm::dvec3 perp = f + (bHalf / a) * d;
  const double r2 = double(radius) * double(radius);
  return nearestRoot(a, bHalf, a * (r2 - glm::dot(perp, perp)), glm::dot(f, f) - r2, tMin, tMax, tHit);
}

}  // namespace sphere_detail

// Nearest root in (tMin, tMax), or false. Inline: the grids call it in their
// innermost loop, from the object's hot record (scene_geometry.h).
inline bool intersectSphere(const glm::vec3& center, float radius, const Ray& ray, float tMin, float tMax,
                            float& tHit) {
  const glm::vec3& d = ray.direction;
  const glm::vec3 f = ray.origin - center;
  const float a = glm::dot(d, d);
  const float r2 = radius * radius;
  const float ff = glm::dot(f, f);
  if (!sphere_detail::inFloatWindow(a, r2, ff))
    return sphere_detail::intersectSphereInDouble(center, radius, ray, tMin, tMax, tHit);
  const float bHalf = -glm::dot(f, d);  // -b/2
  // Discriminant / (4a) from the distance of the centre to the ray's line,
  // which avoids the cancellation in b*b - 4ac.
  const glm::vec3 perp = f + (bHalf / a) * d;
  const float disc = a * (r2 - glm::dot(perp, perp));
  return sphere_detail::nearestRoot(a, bHalf, disc, ff - r2, tMin, tMax, tHit);
}

inline bool intersectSphere(const Sphere& s, const Ray& ray, float tMin, float tMax, float& tHit) {
  return intersectSphere(s.center, s.radius, ray, tMin, tMax, tHit);
}

}  // namespace hgrid
