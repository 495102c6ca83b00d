#include "math/aabb.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace hgrid {

int Aabb::longestAxis() const {
  const glm::vec3 e = extent();
  if (e.x >= e.y && e.x >= e.z) return 0;
  return e.y >= e.z ? 1 : 2;
}

bool intersectSlabs(const Aabb& box, const TraceRay& r, float tMin, float tMax, float& t0, float& t1) {
  constexpr float kWiden = 2.0f * gamma(3);
  const float tFrom = tMin, tTo = tMax;  // the interval asked about, before the axes narrow it
  for (int a = 0; a < 3; ++a) {
    const float o = r.ray.origin[a];
    if (isNegligibleDirection(r.ray.direction[a])) {
      // Its planes' t overflow: keep the ray within its reach of the slab.
      const float reach =
          negligibleDirectionReach(r.ray.direction[a], std::max(std::fabs(tFrom), std::fabs(tTo)));
      if (box.lo[a] - o > reach || o - box.hi[a] > reach) return false;
      continue;
    }
    float tNear = (box.lo[a] - o) * r.invDirection[a];
    float tFar = (box.hi[a] - o) * r.invDirection[a];
    if (tNear > tFar) std::swap(tNear, tFar);
    tFar += std::fabs(tFar) * kWiden;
    tMin = tNear > tMin ? tNear : tMin;
    tMax = tFar < tMax ? tFar : tMax;
    if (tMin > tMax) return false;
  }
  t0 = tMin;
  t1 = tMax;
  return true;
}

}  // namespace hgrid
