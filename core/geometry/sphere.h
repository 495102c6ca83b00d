// Sphere and its ray intersection by the robust quadratic of Ray Tracing Gems
// ch. 7 (Haines et al., "Precision Improvements for Ray/Sphere
// Intersection"): the discriminant is formed from the perpendicular distance,
// and the two roots without cancellation, so tiny spheres far away and
// grazing rays stay accurate.
#pragma once

#include <cmath>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "math/aabb.h"
#include "math/ray.h"

namespace hgrid {

struct Sphere {
  glm::vec3 center{0.0f};
  float radius = 1.0f;

  // Rounded outward: centre +- radius rounds to nearest, which far from the
  // origin (ulp > radius) would give a box inside the sphere it bounds.
  Aabb bounds() const {
    const glm::vec3 lo = center - glm::vec3(radius), hi = center + glm::vec3(radius);
    return {{nextFloatDown(lo.x), nextFloatDown(lo.y), nextFloatDown(lo.z)},
            {nextFloatUp(hi.x), nextFloatUp(hi.y), nextFloatUp(hi.z)}};
  }
  glm::vec3 normalAt(const glm::vec3& p) const;
};

// Throws InvalidGeometry for a NaN/Inf centre or a radius that is not > 0.
Sphere makeSphere(const glm::vec3& center, float radius);

// Nearest root in (tMin, tMax), or false. Inline: the grids call it in their
// innermost loop, from the object's hot record (scene_geometry.h).
inline bool intersectSphere(const glm::vec3& center, float radius, const Ray& ray, float tMin, float tMax,
                            float& tHit) {
  const glm::vec3& d = ray.direction;
  const glm::vec3 f = ray.origin - center;
  const float a = glm::dot(d, d);
  const float bHalf = -glm::dot(f, d);  // -b/2
  // Discriminant / (4a) from the distance of the centre to the ray's line,
  // which avoids the cancellation in b*b - 4ac.
  const glm::vec3 perp = f + (bHalf / a) * d;
  const float r2 = radius * radius;
  const float disc = a * (r2 - glm::dot(perp, perp));
  if (disc < 0.0f) return false;
  const float c = glm::dot(f, f) - r2;
  const float q = bHalf + std::copysign(std::sqrt(disc), bHalf);
  float t0 = c / q;
  float t1 = q / a;
  if (q == 0.0f) t0 = t1 = 0.0f;  // origin at the centre's tangent point: c = 0 too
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

inline bool intersectSphere(const Sphere& s, const Ray& ray, float tMin, float tMax, float& tHit) {
  return intersectSphere(s.center, s.radius, ray, tMin, tMax, tHit);
}

}  // namespace hgrid
