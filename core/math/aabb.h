// Axis-aligned bounding box and the conservative slab test. The slab test
// widens its far distance by 2*gamma(3) (Ize, "Robust BVH Ray Traversal",
// JCGT 2013) so a ray that touches a box is never reported as missing it.
#pragma once

#include <algorithm>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "math/float_util.h"
#include "math/ray.h"

namespace hgrid {

struct Aabb {
  glm::vec3 lo{kInfinity};
  glm::vec3 hi{-kInfinity};

  bool isEmpty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  glm::vec3 extent() const { return isEmpty() ? glm::vec3(0.0f) : hi - lo; }
  // Halves first: lo + hi overflows for boxes near the float range (the same
  // value otherwise, halving being exact).
  glm::vec3 center() const { return 0.5f * lo + 0.5f * hi; }
  float diagonal() const { return glm::length(extent()); }
  int longestAxis() const;

  void extend(const glm::vec3& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
  void extend(const Aabb& b) { lo = glm::min(lo, b.lo); hi = glm::max(hi, b.hi); }

  bool contains(const glm::vec3& p) const {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
  bool contains(const Aabb& b) const { return contains(b.lo) && contains(b.hi); }
  bool overlaps(const Aabb& b) const {
    return lo.x <= b.hi.x && b.lo.x <= hi.x && lo.y <= b.hi.y && b.lo.y <= hi.y && lo.z <= b.hi.z &&
           b.lo.z <= hi.z;
  }
  float surfaceArea() const {
    const glm::vec3 e = extent();
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
  // The box grown on every side by a margin, for conservative cell insertion.
  Aabb padded(float margin) const { return {lo - glm::vec3(margin), hi + glm::vec3(margin)}; }
};

// Parametric interval [t0, t1] of the ray inside the box, clipped to
// [tMin, tMax]; false when empty. Conservative: see the header comment.
bool intersectSlabs(const Aabb& box, const TraceRay& r, float tMin, float tMax, float& t0, float& t1);

inline Aabb unionOf(const Aabb& a, const Aabb& b) {
  Aabb u = a;
  u.extend(b);
  return u;
}

}  // namespace hgrid
