// One object as the ray tests see it (scene_geometry.h keeps one per id, in
// step with its Shape): 48 bytes in three 16-byte rows, so a batch kernel
// (hot_batch.h) loads a sphere as one row, (centre, radius), and a
// triangle's vertices as the rows' first three floats, and transposes them
// into lanes.
#pragma once

#include <glm/vec3.hpp>

#include "geometry/shape_kind.h"

namespace hgrid {

struct alignas(16) HotShape {
  glm::vec3 p0{0.0f};  // sphere: centre; triangle: v0
  float radius = 0.0f;  // sphere only
  glm::vec3 p1{0.0f};  // triangle: v1
  ShapeKind kind = ShapeKind::Sphere;
  glm::vec3 p2{0.0f};  // triangle: v2

  const float* row(int i) const { return &p0.x + 4 * i; }
};
static_assert(sizeof(HotShape) == 48);

}  // namespace hgrid
