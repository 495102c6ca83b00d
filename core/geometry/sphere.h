// Sphere and its ray intersection by the robust quadratic of Ray Tracing Gems
// ch. 7 (Haines et al., "Precision Improvements for Ray/Sphere
// Intersection"): the discriminant is formed from the perpendicular distance,
// and the two roots without cancellation, so tiny spheres far away and
// grazing rays stay accurate.
#pragma once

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

// Nearest root in (tMin, tMax), or false.
bool intersectSphere(const Sphere& s, const Ray& ray, float tMin, float tMax, float& tHit);

}  // namespace hgrid
