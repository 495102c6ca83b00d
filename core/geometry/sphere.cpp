#include "geometry/sphere.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "geometry/input_check.h"

namespace hgrid {

Sphere makeSphere(const glm::vec3& center, float radius) {
  requireFinite(center, "sphere centre");
  requirePositiveFinite(radius, "sphere radius");
  return {center, radius};
}

glm::vec3 Sphere::normalAt(const glm::vec3& p) const { return (p - center) / radius; }

bool intersectSphere(const Sphere& s, const Ray& ray, float tMin, float tMax, float& tHit) {
  const glm::vec3& d = ray.direction;
  const glm::vec3 f = ray.origin - s.center;
  const float a = glm::dot(d, d);
  const float bHalf = -glm::dot(f, d);  // -b/2
  // Discriminant / (4a) from the distance of the centre to the ray's line,
  // which avoids the cancellation in b*b - 4ac.
  const glm::vec3 perp = f + (bHalf / a) * d;
  const float r2 = s.radius * s.radius;
  const float disc = a * (r2 - glm::dot(perp, perp));
  if (disc < 0.0f) return false;
  const float c = glm::dot(f, f) - r2;
  const float q = bHalf + std::copysign(std::sqrt(disc), bHalf);
  float t0 = c / q;
  float t1 = q / a;
  if (q == 0.0f) t0 = t1 = 0.0f;  // origin at the centre's tangent point: c = 0 too
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > tMin && t0 < tMax) { tHit = t0; return true; }
  if (t1 > tMin && t1 < tMax) { tHit = t1; return true; }
  return false;
}

}  // namespace hgrid
