#include "geometry/triangle.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "geometry/input_check.h"

namespace hgrid {

Triangle makeTriangle(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2) {
  requireFinite(v0, "triangle vertex 0");
  requireFinite(v1, "triangle vertex 1");
  requireFinite(v2, "triangle vertex 2");
  return {v0, v1, v2};
}

glm::vec3 Triangle::geometricNormal() const { return glm::cross(v1 - v0, v2 - v0); }

}  // namespace hgrid
