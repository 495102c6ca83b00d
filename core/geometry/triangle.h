// Triangle and the watertight ray/triangle test of Woop, Benthin and Wald
// (JCGT 2013): vertices are sheared into the ray's frame and tested with 2D
// edge functions, falling back to double precision when an edge function is
// exactly zero, so a ray through a shared edge or vertex of a closed mesh
// never slips through. A hit no farther than the rounding error of its own
// distance is refused (pbrt's conservative t, below).
#pragma once

#include <cmath>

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

// Pharr, Jakob and Humphreys, Physically Based Rendering (3rd ed., 3.9.6):
// a conservative bound on the rounding error of the hit distance t = T / det
// the watertight test computes, from the largest magnitudes of the sheared
// x and y coordinates, of the shear terms Sx z and Sy z (shearX, shearY:
// |Sx| and |Sy| times the largest unscaled kz), of the kz coordinates
// scaled by 1 / d[kz] (maxZ, in units of t) and of the edge functions. A
// computed t at or below it may belong to a point behind the origin: a ray
// started within rounding of the triangle's plane (a few denormals above a
// floor at z = 0, next to vertices of magnitude 5) and moving away from it
// comes out hitting at t = 3e-7.
//
// Two changes to pbrt's form. It bounds the shear terms by the scaled z,
// which holds for the unit directions it traces but not for others: a
// direction of length 1e-5 (a ray in the space of a mesh instance scaled by
// 1e5) made the bound 1e5 times too large and refused hits at t = 1e4, and
// one of length 1e38 (a ray from 1e38 away) refused every hit. And its
// product 3 (2 gamma(3) maxE maxZ + deltaE maxZ) |1/det| is regrouped so
// that no factor overflows before 1/det scales it down: maxE |1/det| <= 1,
// since |det| = |U| + |V| + |W| for a hit. The lane kernels
// (triangle_lanes.h) compute it with the same operations in the same order.
inline float triangleDistanceError(float maxX, float maxY, float shearX, float shearY, float maxZ, float maxE,
                                   float absInvDet) {
  const float deltaX = gamma(5) * (maxX + shearX);
  const float deltaY = gamma(5) * (maxY + shearY);
  const float deltaE = 2.0f * ((gamma(2) * maxX * maxY + deltaY * maxX) + deltaX * maxY);
  return 3.0f * (maxE * absInvDet * (2.0f * gamma(3) * maxZ) + deltaE * absInvDet * maxZ);
}

// The largest magnitude of three values (a > b ? a : b, as MAXPS).
inline float maxMagnitude(float a, float b, float c) {
  const float ab = std::fabs(a) > std::fabs(b) ? std::fabs(a) : std::fabs(b);
  return ab > std::fabs(c) ? ab : std::fabs(c);
}

// Hit in (tMin, tMax), both faces, with barycentrics of v1 (u) and v2 (v).
// Inline: the grids and the mesh BVH call it in their innermost loops.
inline bool intersectTriangle(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2, const TraceRay& tr,
                              float tMin, float tMax, TriangleHit& hit) {
  const WatertightShear& s = tr.shear;
  const glm::vec3 a = p0 - tr.ray.origin;
  const glm::vec3 b = p1 - tr.ray.origin;
  const glm::vec3 c = p2 - tr.ray.origin;

  // Shear and scale the vertices into the ray's frame.
  const float ax = a[s.kx] - s.sx * a[s.kz];
  const float ay = a[s.ky] - s.sy * a[s.kz];
  const float bx = b[s.kx] - s.sx * b[s.kz];
  const float by = b[s.ky] - s.sy * b[s.kz];
  const float cx = c[s.kx] - s.sx * c[s.kz];
  const float cy = c[s.ky] - s.sy * c[s.kz];

  // Scaled barycentrics as 2D edge functions.
  float U = cx * by - cy * bx;
  float V = ax * cy - ay * cx;
  float W = bx * ay - by * ax;

  // On an edge in float: decide it in double so neighbours agree.
  if (U == 0.0f || V == 0.0f || W == 0.0f) {
    U = float(double(cx) * double(by) - double(cy) * double(bx));
    V = float(double(ax) * double(cy) - double(ay) * double(cx));
    W = float(double(bx) * double(ay) - double(by) * double(ax));
  }
  if ((U < 0.0f || V < 0.0f || W < 0.0f) && (U > 0.0f || V > 0.0f || W > 0.0f)) return false;

  const float det = U + V + W;
  if (det == 0.0f) return false;

  // Scaled hit distance, compared before the division.
  const float az = s.sz * a[s.kz];
  const float bz = s.sz * b[s.kz];
  const float cz = s.sz * c[s.kz];
  const float T = U * az + V * bz + W * cz;
  const float tScaledMin = tMin * std::fabs(det);
  const float tScaledMax = tMax * std::fabs(det);
  const float signedT = det < 0.0f ? -T : T;
  if (signedT <= tScaledMin || signedT >= tScaledMax) return false;

  const float invDet = 1.0f / det;
  hit.t = T * invDet;
  hit.u = V * invDet;
  hit.v = W * invDet;
  // The scaled comparison can pass by rounding while the quotient falls just
  // outside; keep the interval exact.
  if (!(hit.t > tMin && hit.t < tMax)) return false;
  const float maxKz = maxMagnitude(a[s.kz], b[s.kz], c[s.kz]);
  const float error = triangleDistanceError(maxMagnitude(ax, bx, cx), maxMagnitude(ay, by, cy), std::fabs(s.sx) * maxKz,
                                            std::fabs(s.sy) * maxKz, maxMagnitude(az, bz, cz), maxMagnitude(U, V, W),
                                            std::fabs(invDet));
  return !(hit.t <= error);
}

inline bool intersectTriangle(const Triangle& tri, const TraceRay& ray, float tMin, float tMax, TriangleHit& hit) {
  return intersectTriangle(tri.v0, tri.v1, tri.v2, ray, tMin, tMax, hit);
}

}  // namespace hgrid
