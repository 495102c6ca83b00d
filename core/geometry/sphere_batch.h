// Four sphere tests at once in SSE: the same ray against four spheres, each
// lane computing exactly what intersectSphere (sphere.h) computes for its
// sphere, operation for operation and in the same order, so every lane's
// answer is bit for bit the scalar one (the tests compare lane by lane).
// SSE2 is part of every x86-64 CPU, so this needs no run-time choice of
// instruction set; the build keeps floating-point contraction off, so no
// compiler turns a lane's multiply and add into a fused one the scalar path
// does not have.
//
// The spheres come as (centre, radius) quadruples, 16 bytes each: the first
// 16 bytes of a HotShape (scene_geometry.h), loaded and transposed into one
// register per component.
#pragma once

#include <cstdint>

#include <emmintrin.h>
#include <glm/vec3.hpp>
#include <glm/geometric.hpp>

#include "math/ray.h"

namespace hgrid {

// The ray's components, broadcast once per ray.
struct SphereBatchRay {
  __m128 ox, oy, oz, dx, dy, dz, a;

  explicit SphereBatchRay(const Ray& ray)
      : ox(_mm_set1_ps(ray.origin.x)),
        oy(_mm_set1_ps(ray.origin.y)),
        oz(_mm_set1_ps(ray.origin.z)),
        dx(_mm_set1_ps(ray.direction.x)),
        dy(_mm_set1_ps(ray.direction.y)),
        dz(_mm_set1_ps(ray.direction.z)),
        a(_mm_set1_ps(glm::dot(ray.direction, ray.direction))) {}
};

// x*x' + y*y' + z*z', summed left to right as glm::dot does.
inline __m128 dot3(__m128 x, __m128 y, __m128 z, __m128 x2, __m128 y2, __m128 z2) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x2), _mm_mul_ps(y, y2)), _mm_mul_ps(z, z2));
}

// Lane i: the nearest root of sphere i in (tMin, tMax), as intersectSphere
// gives it. Returns a 4-bit mask of the lanes that hit; t[i] is set for those.
inline int intersectSpheres4(const SphereBatchRay& ray, const float* const spheres[4], float tMin, float tMax,
                             float t[4]) {
  __m128 cx = _mm_load_ps(spheres[0]), cy = _mm_load_ps(spheres[1]), cz = _mm_load_ps(spheres[2]),
         r = _mm_load_ps(spheres[3]);
  _MM_TRANSPOSE4_PS(cx, cy, cz, r);
  const __m128 signBit = _mm_set1_ps(-0.0f);
  const __m128 fx = _mm_sub_ps(ray.ox, cx), fy = _mm_sub_ps(ray.oy, cy), fz = _mm_sub_ps(ray.oz, cz);
  const __m128 bHalf = _mm_xor_ps(dot3(fx, fy, fz, ray.dx, ray.dy, ray.dz), signBit);  // -b/2
  const __m128 k = _mm_div_ps(bHalf, ray.a);
  const __m128 px = _mm_add_ps(fx, _mm_mul_ps(k, ray.dx)), py = _mm_add_ps(fy, _mm_mul_ps(k, ray.dy)),
               pz = _mm_add_ps(fz, _mm_mul_ps(k, ray.dz));
  const __m128 r2 = _mm_mul_ps(r, r);
  const __m128 disc = _mm_mul_ps(ray.a, _mm_sub_ps(r2, dot3(px, py, pz, px, py, pz)));
  const __m128 reaches = _mm_cmpnlt_ps(disc, _mm_setzero_ps());  // !(disc < 0), as the scalar test
  if (_mm_movemask_ps(reaches) == 0) return 0;
  const __m128 c = _mm_sub_ps(dot3(fx, fy, fz, fx, fy, fz), r2);
  const __m128 q =
      _mm_add_ps(bHalf, _mm_or_ps(_mm_andnot_ps(signBit, _mm_sqrt_ps(disc)), _mm_and_ps(bHalf, signBit)));  // copysign
  const __m128 qZero = _mm_cmpeq_ps(q, _mm_setzero_ps());
  const __m128 t0 = _mm_andnot_ps(qZero, _mm_div_ps(c, q));
  const __m128 t1 = _mm_andnot_ps(qZero, _mm_div_ps(q, ray.a));
  // if (t0 > t1) swap, as a select, so signed zeros and order match.
  const __m128 swap = _mm_cmpgt_ps(t0, t1);
  const __m128 lo = _mm_or_ps(_mm_and_ps(swap, t1), _mm_andnot_ps(swap, t0));
  const __m128 hi = _mm_or_ps(_mm_and_ps(swap, t0), _mm_andnot_ps(swap, t1));
  const __m128 vMin = _mm_set1_ps(tMin), vMax = _mm_set1_ps(tMax);
  const __m128 loIn = _mm_and_ps(_mm_cmpgt_ps(lo, vMin), _mm_cmplt_ps(lo, vMax));
  const __m128 hiIn = _mm_and_ps(_mm_cmpgt_ps(hi, vMin), _mm_cmplt_ps(hi, vMax));
  const __m128 hit = _mm_and_ps(reaches, _mm_or_ps(loIn, hiIn));
  _mm_storeu_ps(t, _mm_or_ps(_mm_and_ps(loIn, lo), _mm_andnot_ps(loIn, hi)));
  return _mm_movemask_ps(hit);
}

}  // namespace hgrid
