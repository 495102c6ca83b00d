// One sphere against four rays at once in SSE, for the grids' packets
// (wrapped_grid_packets.cpp): the transpose of sphere_batch.h, whose lanes
// are four spheres and one ray. Each lane computes exactly what
// intersectSphere (sphere.h) computes for its ray, operation for operation
// and in the same order, so every lane's answer is bit for bit the scalar
// one (the tests compare lane by lane); the build keeps floating-point
// contraction off, so no multiply and add is fused in one and not the other.
//
// The rays of a packet are kept as arrays of components (SpherePacketRays);
// a call takes four consecutive rays, or gathers any four by index, each
// with its own (tMin, tMax) interval.
#pragma once

#include <cstdint>

#include <emmintrin.h>
#include <glm/geometric.hpp>

#include "geometry/sphere.h"
#include "math/ray.h"

namespace hgrid {

// The components of up to 64 rays, and each ray's dot(d, d).
struct SpherePacketRays {
  static constexpr int kCapacity = 64;
  alignas(16) float ox[kCapacity];
  alignas(16) float oy[kCapacity];
  alignas(16) float oz[kCapacity];
  alignas(16) float dx[kCapacity];
  alignas(16) float dy[kCapacity];
  alignas(16) float dz[kCapacity];
  alignas(16) float a[kCapacity];

  void set(int i, const Ray& ray) {
    ox[i] = ray.origin.x;
    oy[i] = ray.origin.y;
    oz[i] = ray.origin.z;
    dx[i] = ray.direction.x;
    dy[i] = ray.direction.y;
    dz[i] = ray.direction.z;
    a[i] = glm::dot(ray.direction, ray.direction);
  }
};

namespace sphere_packet_detail {
inline __m128 gather(const float* v, const int lanes[4]) {
  return _mm_setr_ps(v[lanes[0]], v[lanes[1]], v[lanes[2]], v[lanes[3]]);
}
// x*x' + y*y' + z*z', summed left to right as glm::dot does.
inline __m128 laneDot3(__m128 x, __m128 y, __m128 z, __m128 x2, __m128 y2, __m128 z2) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x2), _mm_mul_ps(y, y2)), _mm_mul_ps(z, z2));
}
}  // namespace sphere_packet_detail

namespace sphere_packet_detail {
// The lanes in `lanes` by intersectSphere's double path, one by one (rare:
// only rays or spheres outside sphere.h's float window get here).
inline int inDouble(const float* sphere, __m128 ox, __m128 oy, __m128 oz, __m128 dx, __m128 dy, __m128 dz,
                    __m128 vMin, __m128 vMax, int lanes, float t[4]) {
  alignas(16) float o[3][4], d[3][4], tMin[4], tMax[4];
  _mm_store_ps(o[0], ox);
  _mm_store_ps(o[1], oy);
  _mm_store_ps(o[2], oz);
  _mm_store_ps(d[0], dx);
  _mm_store_ps(d[1], dy);
  _mm_store_ps(d[2], dz);
  _mm_store_ps(tMin, vMin);
  _mm_store_ps(tMax, vMax);
  const glm::vec3 center(sphere[0], sphere[1], sphere[2]);
  int hits = 0;
  for (int i = 0; i < 4; ++i) {
    if (!(lanes >> i & 1)) continue;
    const Ray ray{{o[0][i], o[1][i], o[2][i]}, {d[0][i], d[1][i], d[2][i]}};
    if (sphere_detail::intersectSphereInDouble(center, sphere[3], ray, tMin[i], tMax[i], t[i])) hits |= 1 << i;
  }
  return hits;
}

// The kernel on four rays given as registers; see intersectSphereRays4.
inline int intersect4(const float* sphere, __m128 ox, __m128 oy, __m128 oz, __m128 dx, __m128 dy, __m128 dz,
                      __m128 a, __m128 vMin, __m128 vMax, float t[4]) {
  const __m128 s = _mm_load_ps(sphere);
  const __m128 cx = _mm_shuffle_ps(s, s, _MM_SHUFFLE(0, 0, 0, 0)), cy = _mm_shuffle_ps(s, s, _MM_SHUFFLE(1, 1, 1, 1)),
               cz = _mm_shuffle_ps(s, s, _MM_SHUFFLE(2, 2, 2, 2)), r = _mm_shuffle_ps(s, s, _MM_SHUFFLE(3, 3, 3, 3));
  const __m128 signBit = _mm_set1_ps(-0.0f);
  const __m128 fx = _mm_sub_ps(ox, cx), fy = _mm_sub_ps(oy, cy), fz = _mm_sub_ps(oz, cz);
  const __m128 r2 = _mm_mul_ps(r, r);
  const __m128 ff = laneDot3(fx, fy, fz, fx, fy, fz);
  // Lanes outside the float window (sphere.h, sphere_detail) take the double path.
  const __m128 low = _mm_set1_ps(sphere_detail::kWindowLow), high = _mm_set1_ps(sphere_detail::kWindowHigh);
  const int outside = _mm_movemask_ps(
      _mm_or_ps(_mm_or_ps(_mm_or_ps(_mm_cmpnge_ps(a, low), _mm_cmpnle_ps(a, high)),
                          _mm_or_ps(_mm_cmpnge_ps(r2, low), _mm_cmpnle_ps(r2, high))),
                _mm_cmpnle_ps(ff, high)));
  const __m128 bHalf = _mm_xor_ps(laneDot3(fx, fy, fz, dx, dy, dz), signBit);  // -b/2
  const __m128 k = _mm_div_ps(bHalf, a);
  const __m128 px = _mm_add_ps(fx, _mm_mul_ps(k, dx)), py = _mm_add_ps(fy, _mm_mul_ps(k, dy)),
               pz = _mm_add_ps(fz, _mm_mul_ps(k, dz));
  const __m128 disc = _mm_mul_ps(a, _mm_sub_ps(r2, laneDot3(px, py, pz, px, py, pz)));
  const __m128 reaches = _mm_cmpnlt_ps(disc, _mm_setzero_ps());  // !(disc < 0), as the scalar test
  if ((_mm_movemask_ps(reaches) | outside) == 0) return 0;
  const __m128 c = _mm_sub_ps(ff, r2);
  const __m128 q =
      _mm_add_ps(bHalf, _mm_or_ps(_mm_andnot_ps(signBit, _mm_sqrt_ps(disc)), _mm_and_ps(bHalf, signBit)));  // copysign
  const __m128 qZero = _mm_cmpeq_ps(q, _mm_setzero_ps());
  const __m128 t0 = _mm_andnot_ps(qZero, _mm_div_ps(c, q));
  const __m128 t1 = _mm_andnot_ps(qZero, _mm_div_ps(q, a));
  // if (t0 > t1) swap, as a select, so signed zeros and order match.
  const __m128 swap = _mm_cmpgt_ps(t0, t1);
  const __m128 lo = _mm_or_ps(_mm_and_ps(swap, t1), _mm_andnot_ps(swap, t0));
  const __m128 hi = _mm_or_ps(_mm_and_ps(swap, t0), _mm_andnot_ps(swap, t1));
  const __m128 loIn = _mm_and_ps(_mm_cmpgt_ps(lo, vMin), _mm_cmplt_ps(lo, vMax));
  const __m128 hiIn = _mm_and_ps(_mm_cmpgt_ps(hi, vMin), _mm_cmplt_ps(hi, vMax));
  const __m128 hit = _mm_and_ps(reaches, _mm_or_ps(loIn, hiIn));
  _mm_storeu_ps(t, _mm_or_ps(_mm_and_ps(loIn, lo), _mm_andnot_ps(loIn, hi)));
  if (outside == 0) return _mm_movemask_ps(hit);
  return (_mm_movemask_ps(hit) & ~outside) | inDouble(sphere, ox, oy, oz, dx, dy, dz, vMin, vMax, outside, t);
}
}  // namespace sphere_packet_detail

// Lane i: the nearest root of the sphere (centre, radius: 16 bytes, aligned,
// as a HotShape starts) along ray lanes[i] in (tMin[i], tMax[i]), as
// intersectSphere gives it. Returns a 4-bit mask of the lanes that hit; t[i]
// is set for those.
inline int intersectSphereRays4(const SpherePacketRays& rays, const int lanes[4], const float* sphere,
                                const float tMin[4], const float tMax[4], float t[4]) {
  using namespace sphere_packet_detail;
  return intersect4(sphere, gather(rays.ox, lanes), gather(rays.oy, lanes), gather(rays.oz, lanes),
                    gather(rays.dx, lanes), gather(rays.dy, lanes), gather(rays.dz, lanes), gather(rays.a, lanes),
                    _mm_loadu_ps(tMin), _mm_loadu_ps(tMax), t);
}

// The same for the four rays first .. first + 3 (first a multiple of 4),
// each over (tMin[first + i], tMax[first + i]) of arrays aligned as the
// rays' are: no gathering, for packets whose rays come four by four.
inline int intersectSphereRayGroup(const SpherePacketRays& rays, int first, const float* sphere, const float* tMin,
                                   const float* tMax, float t[4]) {
  using namespace sphere_packet_detail;
  return intersect4(sphere, _mm_load_ps(rays.ox + first), _mm_load_ps(rays.oy + first), _mm_load_ps(rays.oz + first),
                    _mm_load_ps(rays.dx + first), _mm_load_ps(rays.dy + first), _mm_load_ps(rays.dz + first),
                    _mm_load_ps(rays.a + first), _mm_load_ps(tMin + first), _mm_load_ps(tMax + first), t);
}

}  // namespace hgrid
