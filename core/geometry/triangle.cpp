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

bool intersectTriangle(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2, const TraceRay& tr,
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
  return hit.t > tMin && hit.t < tMax;
}

}  // namespace hgrid
