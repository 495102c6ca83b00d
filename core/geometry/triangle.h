// Triangle and the watertight ray/triangle test of Woop, Benthin and Wald
// (JCGT 2013): vertices are sheared into the ray's frame and tested with 2D
// edge functions, falling back to double precision when an edge function is
// exactly zero, so a ray through a shared edge or vertex of a closed mesh
// never slips through.
#pragma once

#include <glm/vec3.hpp>

#include "math/aabb.h"
#include "math/float_util.h"
#include "math/ray.h"

namespace hgrid {

struct Triangle {
  glm::vec3 v0{0.0f}, v1{0.0f}, v2{0.0f};

  // Two ulps wider than the vertices on every side: the watertight test
  // decides in sheared, rounded coordinates and can report a hit a fraction
  // of an ulp outside the exact triangle (a ray starting on its edge and
  // leaving), and every box test over these bounds must still let it through.
  Aabb bounds() const {
    Aabb b;
    b.extend(v0);
    b.extend(v1);
    b.extend(v2);
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = nextFloatDown(nextFloatDown(b.lo[a]));
      b.hi[a] = nextFloatUp(nextFloatUp(b.hi[a]));
    }
    return b;
  }
  glm::vec3 geometricNormal() const;  // unnormalised (v1-v0) x (v2-v0)
};

// Throws InvalidGeometry for a NaN/Inf vertex. Degenerate triangles are
// legal input; they are never hit.
Triangle makeTriangle(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2);

struct TriangleHit {
  float t = 0.0f, u = 0.0f, v = 0.0f;
};

// Hit in (tMin, tMax), both faces, with barycentrics of v1 (u) and v2 (v).
bool intersectTriangle(const glm::vec3& v0, const glm::vec3& v1, const glm::vec3& v2, const TraceRay& ray,
                       float tMin, float tMax, TriangleHit& hit);

inline bool intersectTriangle(const Triangle& tri, const TraceRay& ray, float tMin, float tMax, TriangleHit& hit) {
  return intersectTriangle(tri.v0, tri.v1, tri.v2, ray, tMin, tMax, hit);
}

}  // namespace hgrid
