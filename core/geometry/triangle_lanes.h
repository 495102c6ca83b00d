// One ray against one triangle per lane: the watertight test of triangle.h
// (Woop, Benthin, Wald, JCGT 2013) written once for any lane width (the Lanes
// types of lanes_sse2.h, lanes_avx2.h, lanes_avx512.h). Each lane performs
// the scalar test's float operations in the scalar test's order, with
// comparisons chosen to treat NaN as the scalar branches do (nle for "not
// <="), and the same IEEE division, so a lane's answer is bit for bit
// intersectTriangle's; the build keeps contraction off (-ffp-contract=off)
// and no target here includes FMA. A lane whose edge function is exactly 0
// needs the double-precision decision; it is reported in `fallback` and the
// caller runs the scalar test on it. The steps after the shear are shared
// with the lanes over rays of triangle_ray_packet.h.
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

// The steps after the shear, shared by the lanes over triangles below and
// the lanes over rays of triangle_ray_packet.h: the scaled barycentrics
// (2D edge functions) of sheared coordinates, and which lanes have an edge
// function exactly 0 (onEdge: the scalar test decides those in double).
template <class L>
struct TriangleLaneEdges {
  typename L::F U, V, W, det;
  typename L::M inside;  // no two edge functions of opposite signs, and det != 0
  typename L::M onEdge;
};

template <class L>
[[gnu::always_inline]] inline TriangleLaneEdges<L> triangleLaneEdges(typename L::F ax, typename L::F ay,
                                                                     typename L::F bx, typename L::F by,
                                                                     typename L::F cx, typename L::F cy) {
  using F = typename L::F;
  const F zero = L::zero();
  TriangleLaneEdges<L> e;
  e.U = L::sub(L::mul(cx, by), L::mul(cy, bx));
  e.V = L::sub(L::mul(ax, cy), L::mul(ay, cx));
  e.W = L::sub(L::mul(bx, ay), L::mul(by, ax));
  e.onEdge = L::orMask(L::orMask(L::eq(e.U, zero), L::eq(e.V, zero)), L::eq(e.W, zero));
  const auto anyNeg = L::orMask(L::orMask(L::lt(e.U, zero), L::lt(e.V, zero)), L::lt(e.W, zero));
  const auto anyPos = L::orMask(L::orMask(L::gt(e.U, zero), L::gt(e.V, zero)), L::gt(e.W, zero));
  e.det = L::add(L::add(e.U, e.V), e.W);
  e.inside = L::andNotMask(L::andMask(anyNeg, anyPos), L::neq(e.det, zero));
  return e;
}

// The hit distance of lanes `edges` found inside, from the vertices' kz
// components relative to the origin (unscaled), within (tMin, tMax) per
// lane: the scaled comparison before the division, then the quotient's.
template <class L>
struct TriangleLaneDistance {
  typename L::F t, invDet, signedT, absDet;
  typename L::M ok;
};

template <class L>
[[gnu::always_inline]] inline TriangleLaneDistance<L> triangleLaneDistance(const TriangleLaneEdges<L>& e,
                                                                           typename L::F aKz, typename L::F bKz,
                                                                           typename L::F cKz, typename L::F sz,
                                                                           typename L::F tMin, typename L::F tMax) {
  using F = typename L::F;
  TriangleLaneDistance<L> d;
  const F az = L::mul(sz, aKz), bz = L::mul(sz, bKz), cz = L::mul(sz, cKz);
  const F T = L::add(L::add(L::mul(e.U, az), L::mul(e.V, bz)), L::mul(e.W, cz));
  d.absDet = L::abs(e.det);
  d.signedT = L::xorBits(T, L::signBits(e.det));
  auto ok = L::andMask(e.inside, L::nle(d.signedT, L::mul(tMin, d.absDet)));
  ok = L::andMask(ok, L::nge(d.signedT, L::mul(tMax, d.absDet)));
  d.invDet = L::div(L::set1(1.0f), e.det);
  d.t = L::mul(T, d.invDet);
  d.ok = L::andMask(ok, L::andMask(L::gt(d.t, tMin), L::lt(d.t, tMax)));
  return d;
}

// v[vertex][axis]: the triangles' coordinates, one triangle per lane.
// lanes: the bit mask of lanes holding real triangles.
template <class L>
[[gnu::always_inline]] inline void intersectTriangleLanes(const typename L::F (&v)[3][3], const TriangleLanesRay<L>& r, float tMin, float tMax,
                            int lanes, TriangleLanesHits<L>& out) {
  using F = typename L::F;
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

  const TriangleLaneEdges<L> e = triangleLaneEdges<L>(ax, ay, bx, by, cx, cy);
  out.fallback = L::bits(e.onEdge) & lanes;
  const TriangleLaneDistance<L> d = triangleLaneDistance<L>(e, aKz, bKz, cKz, r.sz, L::set1(tMin), L::set1(tMax));
  out.hit = L::bits(d.ok) & lanes & ~out.fallback;
  if (out.hit == 0) return;
  L::store(out.t, d.t);
  L::store(out.u, L::mul(e.V, d.invDet));
  L::store(out.v, L::mul(e.W, d.invDet));
  L::store(out.signedT, d.signedT);
  L::store(out.absDet, d.absDet);
}

// Whether a lane that hit within (tMin, tMax) still hits within (tMin,
// tBest) for a tBest <= tMax, decided as the scalar test decides it.
template <class L>
bool triangleLaneHitBefore(const TriangleLanesHits<L>& h, int lane, float tBest) {
  return !(h.signedT[lane] >= tBest * h.absDet[lane]) && h.t[lane] < tBest;
}

}  // namespace hgrid
