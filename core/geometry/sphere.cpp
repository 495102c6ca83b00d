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

}  // namespace hgrid
