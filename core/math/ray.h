// A ray with its parametric interval, and the per-ray constants the traversal
// kernels share (safe reciprocal direction, watertight-triangle shear), so
// they are computed once per ray rather than once per cell or object.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>

#include <glm/vec3.hpp>

#include "math/float_util.h"

namespace hgrid {

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, 1.0f};
  float tMin = 0.0f;
  float tMax = kInfinity;

  glm::vec3 at(float t) const { return origin + t * direction; }
};

// Woop, Benthin, Wald (JCGT 2013): permute so the dominant direction axis is
// z, then shear the ray onto +z. Precomputed once per ray.
struct WatertightShear {
  int kx = 0, ky = 1, kz = 2;
  float sx = 0.0f, sy = 0.0f, sz = 1.0f;
};

// Inline, as every ray of a packet makes one.
inline WatertightShear makeWatertightShear(const glm::vec3& d) {
  WatertightShear s;
  const glm::vec3 a(std::fabs(d.x), std::fabs(d.y), std::fabs(d.z));
  s.kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  s.kx = s.kz == 2 ? 0 : s.kz + 1;
  s.ky = s.kx == 2 ? 0 : s.kx + 1;
  // Swap kx and ky to keep the winding when the dominant component is negative.
  if (d[s.kz] < 0.0f) std::swap(s.kx, s.ky);
  s.sx = d[s.kx] / d[s.kz];
  s.sy = d[s.ky] / d[s.kz];
  s.sz = 1.0f / d[s.kz];
  return s;
}

// A ray ready for traversal: the ray plus everything derived from it.
struct TraceRay {
  Ray ray;
  glm::vec3 invDirection{0.0f};
  WatertightShear shear;

  explicit TraceRay(const Ray& r)
      : ray(r), invDirection(safeReciprocal(r.direction)), shear(makeWatertightShear(r.direction)) {}
};

}  // namespace hgrid
