// One ray against one triangle per lane: the watertight test of triangle.h
// (Woop, Benthin, Wald, JCGT 2013) written once for any lane width (the Lanes
// types of lanes_sse2.h, lanes_avx2.h, lanes_avx512.h). Each lane performs
// the scalar test's float operations in the scalar test's order, with
// comparisons chosen to treat NaN as the scalar branches do (nle for "not
// <="), and the same IEEE division, so a lane's answer is bit for bit
// intersectTriangle's; the build keeps contraction off (-ffp-contract=off)
// and no target here includes FMA. A lane whose edge function is exactly 0
// needs the double-precision decision; it is reported in `fallback` and the
// caller runs the scalar test on it.
//
// Only templates here, and no include of a Lanes header (see sphere_lanes.h).
#pragma once

#include "math/ray.h"

namespace hgrid {

// The ray's origin and shear, broadcast once per ray.
template <class L>
struct TriangleLanesRay {
  typename L::F origin[3];
  typename L::F sx, sy, sz;
  int kx, ky, kz;

  explicit TriangleLanesRay(const TraceRay& r)
      : sx(L::set1(r.shear.sx)),
        sy(L::set1(r.shear.sy)),
        sz(L::set1(r.shear.sz)),
        kx(r.shear.kx),
        ky(r.shear.ky),
        kz(r.shear.kz) {
    for (int a = 0; a < 3; ++a) origin[a] = L::set1(r.ray.origin[a]);
  }
};

// Per lane: hit within (tMin, tMax) in `hit`, and what a caller needs to
// re-decide a hit against a smaller tMax exactly as the scalar test would:
// the scaled distance (signedT) and |det|.
template <class L>
struct TriangleLanesHits {
  alignas(64) float t[L::kWidth], u[L::kWidth], v[L::kWidth], signedT[L::kWidth], absDet[L::kWidth];
  int hit = 0;       // lanes that hit (fallback lanes excluded)
  int fallback = 0;  // lanes with an edge function exactly 0: run the scalar test
};

// v[vertex][axis]: the triangles' coordinates, one triangle per lane.
// lanes: the bit mask of lanes holding real triangles.
template <class L>
[[gnu::always_inline]] inline void intersectTriangleLanes(const typename L::F (&v)[3][3], const TriangleLanesRay<L>& r, float tMin, float tMax,
                            int lanes, TriangleLanesHits<L>& out) {
  using F = typename L::F;
  using M = typename L::M;
  const F zero = L::zero();
  // Vertices relative to the origin, in the ray's permuted axes.
  const auto rel = [&](int vertex, int axis) { return L::sub(v[vertex][axis], r.origin[axis]); };
  const F aKz = rel(0, r.kz), bKz = rel(1, r.kz), cKz = rel(2, r.kz);
  // Shear into the ray's frame.
  const F ax = L::sub(rel(0, r.kx), L::mul(r.sx, aKz));
  const F ay = L::sub(rel(0, r.ky), L::mul(r.sy, aKz));
  const F bx = L::sub(rel(1, r.kx), L::mul(r.sx, bKz));
  const F by = L::sub(rel(1, r.ky), L::mul(r.sy, bKz));
  const F cx = L::sub(rel(2, r.kx), L::mul(r.sx, cKz));
  const F cy = L::sub(rel(2, r.ky), L::mul(r.sy, cKz));

  // Scaled barycentrics as 2D edge functions.
  const F U = L::sub(L::mul(cx, by), L::mul(cy, bx));
  const F V = L::sub(L::mul(ax, cy), L::mul(ay, cx));
  const F W = L::sub(L::mul(bx, ay), L::mul(by, ax));
  const M onEdge = L::orMask(L::orMask(L::eq(U, zero), L::eq(V, zero)), L::eq(W, zero));
  out.fallback = L::bits(onEdge) & lanes;

  const M anyNeg = L::orMask(L::orMask(L::lt(U, zero), L::lt(V, zero)), L::lt(W, zero));
  const M anyPos = L::orMask(L::orMask(L::gt(U, zero), L::gt(V, zero)), L::gt(W, zero));
  const F det = L::add(L::add(U, V), W);
  M ok = L::andNotMask(L::andMask(anyNeg, anyPos), L::neq(det, zero));

  // Scaled hit distance, compared before the division.
  const F az = L::mul(r.sz, aKz), bz = L::mul(r.sz, bKz), cz = L::mul(r.sz, cKz);
  const F T = L::add(L::add(L::mul(U, az), L::mul(V, bz)), L::mul(W, cz));
  const F absDet = L::abs(det);
  const F signedT = L::xorBits(T, L::signBits(det));
  ok = L::andMask(ok, L::nle(signedT, L::mul(L::set1(tMin), absDet)));
  ok = L::andMask(ok, L::nge(signedT, L::mul(L::set1(tMax), absDet)));

  const F invDet = L::div(L::set1(1.0f), det);
  const F t = L::mul(T, invDet);
  ok = L::andMask(ok, L::andMask(L::gt(t, L::set1(tMin)), L::lt(t, L::set1(tMax))));
  out.hit = L::bits(ok) & lanes & ~out.fallback;
  if (out.hit == 0) return;
  L::store(out.t, t);
  L::store(out.u, L::mul(V, invDet));
  L::store(out.v, L::mul(W, invDet));
  L::store(out.signedT, signedT);
  L::store(out.absDet, absDet);
}

// Whether a lane that hit within (tMin, tMax) still hits within (tMin,
// tBest) for a tBest <= tMax, decided as the scalar test decides it.
template <class L>
bool triangleLaneHitBefore(const TriangleLanesHits<L>& h, int lane, float tBest) {
  return !(h.signedT[lane] >= tBest * h.absDet[lane]) && h.t[lane] < tBest;
}

}  // namespace hgrid
