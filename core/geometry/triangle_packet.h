// Four triangles tested against one ray at once: the watertight test of
// triangle.h (Woop, Benthin, Wald, JCGT 2013) in SSE2, one triangle per lane,
// for the mesh BLAS's leaves (accel/mesh_blas.h). Each lane performs the
// scalar test's float operations in the scalar test's order, with comparisons
// chosen to treat NaN as the scalar branches do (cmpnle for "not <="), and
// the same IEEE division, so a lane's answer is bit for bit intersectTriangle's.
// That holds as long as neither side is contracted into FMA: x86-64's
// baseline has no FMA, and core/CMakeLists.txt builds the files that
// instantiate these kernels (and triangle.cpp) with -ffp-contract=off so a
// -march with FMA cannot change it either. A lane whose edge function is
// exactly 0 needs the double-precision decision; it is reported in
// `fallback` and the caller runs the scalar test on it.
//
// SSE2 is the x86-64 baseline, so no runtime dispatch is needed (see
// accel/wide_bvh_traversal.h).
#pragma once

#include <emmintrin.h>

#include <cstdint>

#include "geometry/triangle.h"
#include "math/ray.h"

#if !defined(__SSE2__)
#error "triangle_packet.h needs SSE2 (the x86-64 baseline)"
#endif

namespace hgrid {

// Coordinates as v[vertex][axis][lane]; unused lanes repeat a real triangle.
struct alignas(16) TrianglePacket {
  static constexpr int kLanes = 4;
  float v[3][3][kLanes];

  void set(int lane, const Triangle& t) {
    for (int a = 0; a < 3; ++a) {
      v[0][a][lane] = t.v0[a];
      v[1][a][lane] = t.v1[a];
      v[2][a][lane] = t.v2[a];
    }
  }
  Triangle get(int lane) const {
    return {{v[0][0][lane], v[0][1][lane], v[0][2][lane]},
            {v[1][0][lane], v[1][1][lane], v[1][2][lane]},
            {v[2][0][lane], v[2][1][lane], v[2][2][lane]}};
  }
};
static_assert(sizeof(TrianglePacket) == 144);

// The ray's origin and shear, broadcast once per ray.
struct PacketRay {
  __m128 origin[3];
  __m128 sx, sy, sz;
  int kx, ky, kz;

  explicit PacketRay(const TraceRay& r)
      : sx(_mm_set1_ps(r.shear.sx)),
        sy(_mm_set1_ps(r.shear.sy)),
        sz(_mm_set1_ps(r.shear.sz)),
        kx(r.shear.kx),
        ky(r.shear.ky),
        kz(r.shear.kz) {
    for (int a = 0; a < 3; ++a) origin[a] = _mm_set1_ps(r.ray.origin[a]);
  }
};

// Per lane: hit within (tMin, tMax) in `hit`, and what a caller needs to
// re-decide a hit against a smaller tMax exactly as the scalar test would:
// the scaled distance (signedT) and |det|.
struct PacketHits {
  alignas(16) float t[4], u[4], v[4], signedT[4], absDet[4];
  int hit = 0;       // lanes that hit (fallback lanes excluded)
  int fallback = 0;  // lanes with an edge function exactly 0: run the scalar test
};

// lanes: the bit mask of lanes holding real triangles.
inline void intersectTrianglePacket(const TrianglePacket& p, const PacketRay& r, float tMin, float tMax, int lanes,
                                    PacketHits& out) {
  const __m128 zero = _mm_setzero_ps();
  const __m128 signMask = _mm_castsi128_ps(_mm_set1_epi32(int(0x80000000u)));
  // Vertices relative to the origin, in the ray's permuted axes.
  const auto rel = [&](int vertex, int axis) { return _mm_sub_ps(_mm_load_ps(p.v[vertex][axis]), r.origin[axis]); };
  const __m128 aKz = rel(0, r.kz), bKz = rel(1, r.kz), cKz = rel(2, r.kz);
  // Shear into the ray's frame.
  const __m128 ax = _mm_sub_ps(rel(0, r.kx), _mm_mul_ps(r.sx, aKz));
  const __m128 ay = _mm_sub_ps(rel(0, r.ky), _mm_mul_ps(r.sy, aKz));
  const __m128 bx = _mm_sub_ps(rel(1, r.kx), _mm_mul_ps(r.sx, bKz));
  const __m128 by = _mm_sub_ps(rel(1, r.ky), _mm_mul_ps(r.sy, bKz));
  const __m128 cx = _mm_sub_ps(rel(2, r.kx), _mm_mul_ps(r.sx, cKz));
  const __m128 cy = _mm_sub_ps(rel(2, r.ky), _mm_mul_ps(r.sy, cKz));

  // Scaled barycentrics as 2D edge functions.
  const __m128 U = _mm_sub_ps(_mm_mul_ps(cx, by), _mm_mul_ps(cy, bx));
  const __m128 V = _mm_sub_ps(_mm_mul_ps(ax, cy), _mm_mul_ps(ay, cx));
  const __m128 W = _mm_sub_ps(_mm_mul_ps(bx, ay), _mm_mul_ps(by, ax));
  const __m128 onEdge = _mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(U, zero), _mm_cmpeq_ps(V, zero)), _mm_cmpeq_ps(W, zero));
  out.fallback = _mm_movemask_ps(onEdge) & lanes;

  const __m128 anyNeg = _mm_or_ps(_mm_or_ps(_mm_cmplt_ps(U, zero), _mm_cmplt_ps(V, zero)), _mm_cmplt_ps(W, zero));
  const __m128 anyPos = _mm_or_ps(_mm_or_ps(_mm_cmpgt_ps(U, zero), _mm_cmpgt_ps(V, zero)), _mm_cmpgt_ps(W, zero));
  const __m128 det = _mm_add_ps(_mm_add_ps(U, V), W);
  __m128 ok = _mm_andnot_ps(_mm_and_ps(anyNeg, anyPos), _mm_cmpneq_ps(det, zero));

  // Scaled hit distance, compared before the division.
  const __m128 az = _mm_mul_ps(r.sz, aKz), bz = _mm_mul_ps(r.sz, bKz), cz = _mm_mul_ps(r.sz, cKz);
  const __m128 T = _mm_add_ps(_mm_add_ps(_mm_mul_ps(U, az), _mm_mul_ps(V, bz)), _mm_mul_ps(W, cz));
  const __m128 absDet = _mm_andnot_ps(signMask, det);
  const __m128 signedT = _mm_xor_ps(T, _mm_and_ps(det, signMask));
  ok = _mm_and_ps(ok, _mm_cmpnle_ps(signedT, _mm_mul_ps(_mm_set1_ps(tMin), absDet)));
  ok = _mm_and_ps(ok, _mm_cmpnge_ps(signedT, _mm_mul_ps(_mm_set1_ps(tMax), absDet)));

  const __m128 invDet = _mm_div_ps(_mm_set1_ps(1.0f), det);
  const __m128 t = _mm_mul_ps(T, invDet);
  ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpgt_ps(t, _mm_set1_ps(tMin)), _mm_cmplt_ps(t, _mm_set1_ps(tMax))));
  out.hit = _mm_movemask_ps(ok) & lanes & ~out.fallback;
  if (out.hit == 0) return;
  _mm_store_ps(out.t, t);
  _mm_store_ps(out.u, _mm_mul_ps(V, invDet));
  _mm_store_ps(out.v, _mm_mul_ps(W, invDet));
  _mm_store_ps(out.signedT, signedT);
  _mm_store_ps(out.absDet, absDet);
}

// Whether a lane that hit within (tMin, tMax) still hits within (tMin,
// tBest) for a tBest <= tMax, decided as the scalar test decides it.
inline bool packetHitBefore(const PacketHits& h, int lane, float tBest) {
  return !(h.signedT[lane] >= tBest * h.absDet[lane]) && h.t[lane] < tBest;
}

}  // namespace hgrid
