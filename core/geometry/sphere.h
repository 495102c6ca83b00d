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

  Aabb bounds() const { return {center - glm::vec3(radius), center + glm::vec3(radius)}; }
  glm::vec3 normalAt(const glm::vec3& p) const;
};

// Throws InvalidGeometry for a NaN/Inf centre or a radius that is not > 0.
Sphere makeSphere(const glm::vec3& center, float radius);

// Nearest root in (tMin, tMax), or false.
bool intersectSphere(const Sphere& s, const Ray& ray, float tMin, float tMax, float& tHit);

}  // namespace hgrid
