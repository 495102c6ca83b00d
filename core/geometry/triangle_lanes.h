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
// with the lanes over rays of ray_lanes.h.
//
// Only templates here, and no include of a Lanes header (see sphere_lanes.h).
#pragma once

#include "math/float_util.h"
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

// The vertices relative to the ray's origin, sheared into its frame: x and
// y per vertex, and the unscaled kz components the distance is taken from.
template <class L>
struct TriangleLaneShear {
  typename L::F ax, ay, bx, by, cx, cy;
  typename L::F aKz, bKz, cKz;
};

// The steps after the shear, shared by the lanes over triangles below and
// the lanes over rays of ray_lanes.h: the scaled barycentrics
// (2D edge functions) of sheared coordinates, and which lanes have an edge
// function exactly 0 (onEdge: the scalar test decides those in double).
template <class L>
struct TriangleLaneEdges {
  typename L::F U, V, W, det;
  typename L::M inside;  // no two edge functions of opposite signs, and det != 0
  typename L::M onEdge;
};

template <class L>
[[gnu::always_inline]] inline TriangleLaneEdges<L> triangleLaneEdges(const TriangleLaneShear<L>& s) {
  using F = typename L::F;
  const F zero = L::zero();
  TriangleLaneEdges<L> e;
  e.U = L::sub(L::mul(s.cx, s.by), L::mul(s.cy, s.bx));
  e.V = L::sub(L::mul(s.ax, s.cy), L::mul(s.ay, s.cx));
  e.W = L::sub(L::mul(s.bx, s.ay), L::mul(s.by, s.ax));
  e.onEdge = L::orMask(L::orMask(L::eq(e.U, zero), L::eq(e.V, zero)), L::eq(e.W, zero));
  const auto anyNeg = L::orMask(L::orMask(L::lt(e.U, zero), L::lt(e.V, zero)), L::lt(e.W, zero));
  const auto anyPos = L::orMask(L::orMask(L::gt(e.U, zero), L::gt(e.V, zero)), L::gt(e.W, zero));
  e.det = L::add(L::add(e.U, e.V), e.W);
  e.inside = L::andNotMask(L::andMask(anyNeg, anyPos), L::neq(e.det, zero));
  return e;
}

// The hit distance of lanes `edges` found inside, within (tMin, tMax) per
// lane: the scaled comparison before the division, then the quotient's.
template <class L>
struct TriangleLaneDistance {
  typename L::F t, invDet, signedT, absDet;
  typename L::M ok;
};

template <class L>
[[gnu::always_inline]] inline TriangleLaneDistance<L> triangleLaneDistance(const TriangleLaneEdges<L>& e,
                                                                           const TriangleLaneShear<L>& s,
                                                                           typename L::F sz, typename L::F tMin,
                                                                           typename L::F tMax) {
  using F = typename L::F;
  TriangleLaneDistance<L> d;
  const F az = L::mul(sz, s.aKz), bz = L::mul(sz, s.bKz), cz = L::mul(sz, s.cKz);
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

// maxMagnitude (triangle.h) per lane.
template <class L>
[[gnu::always_inline]] inline typename L::F maxMagnitudeLanes(typename L::F a, typename L::F b, typename L::F c) {
  return L::max(L::max(L::abs(a), L::abs(b)), L::abs(c));
}

// The lanes whose t is farther than its own rounding error
// (triangleDistanceError, triangle.h), which the scalar test requires of a
// hit. Asked only once some lane is ok: most tests miss before this.
template <class L>
[[gnu::always_inline]] inline int triangleLanesClearOfError(const TriangleLaneEdges<L>& e,
                                                           const TriangleLaneShear<L>& s, typename L::F sx,
                                                           typename L::F sy, typename L::F sz,
                                                           const TriangleLaneDistance<L>& d) {
  using F = typename L::F;
  const F maxX = maxMagnitudeLanes<L>(s.ax, s.bx, s.cx);
  const F maxY = maxMagnitudeLanes<L>(s.ay, s.by, s.cy);
  const F maxKz = maxMagnitudeLanes<L>(s.aKz, s.bKz, s.cKz);
  const F shearX = L::mul(L::abs(sx), maxKz), shearY = L::mul(L::abs(sy), maxKz);
  const F maxZ = maxMagnitudeLanes<L>(L::mul(sz, s.aKz), L::mul(sz, s.bKz), L::mul(sz, s.cKz));
  const F maxE = maxMagnitudeLanes<L>(e.U, e.V, e.W);
  const F absInvDet = L::abs(d.invDet);
  // triangleDistanceError, operation for operation.
  const F deltaX = L::mul(L::set1(gamma(5)), L::add(maxX, shearX));
  const F deltaY = L::mul(L::set1(gamma(5)), L::add(maxY, shearY));
  const F deltaE = L::mul(L::set1(2.0f), L::add(L::add(L::mul(L::mul(L::set1(gamma(2)), maxX), maxY),
                                                       L::mul(deltaY, maxX)),
                                                L::mul(deltaX, maxY)));
  const F error = L::mul(L::set1(3.0f), L::add(L::mul(L::mul(maxE, absInvDet), L::mul(L::set1(2.0f * gamma(3)), maxZ)),
                                               L::mul(L::mul(deltaE, absInvDet), maxZ)));
  return L::bits(L::nle(d.t, error));
}

// v[vertex][axis]: the triangles' coordinates, one triangle per lane.
// lanes: the bit mask of lanes holding real triangles.
template <class L>
[[gnu::always_inline]] inline void intersectTriangleLanes(const typename L::F (&v)[3][3], const TriangleLanesRay<L>& r, float tMin, float tMax,
                            int lanes, TriangleLanesHits<L>& out) {
  // Vertices relative to the origin, in the ray's permuted axes.
  const auto rel = [&](int vertex, int axis) { return L::sub(v[vertex][axis], r.origin[axis]); };
  TriangleLaneShear<L> s;
  s.aKz = rel(0, r.kz);
  s.bKz = rel(1, r.kz);
  s.cKz = rel(2, r.kz);
  // Shear into the ray's frame.
  s.ax = L::sub(rel(0, r.kx), L::mul(r.sx, s.aKz));
  s.ay = L::sub(rel(0, r.ky), L::mul(r.sy, s.aKz));
  s.bx = L::sub(rel(1, r.kx), L::mul(r.sx, s.bKz));
  s.by = L::sub(rel(1, r.ky), L::mul(r.sy, s.bKz));
  s.cx = L::sub(rel(2, r.kx), L::mul(r.sx, s.cKz));
  s.cy = L::sub(rel(2, r.ky), L::mul(r.sy, s.cKz));

  const TriangleLaneEdges<L> e = triangleLaneEdges<L>(s);
  out.fallback = L::bits(e.onEdge) & lanes;
  const TriangleLaneDistance<L> d = triangleLaneDistance<L>(e, s, r.sz, L::set1(tMin), L::set1(tMax));
  out.hit = L::bits(d.ok) & lanes & ~out.fallback;
  if (out.hit == 0) return;
  out.hit &= triangleLanesClearOfError<L>(e, s, r.sx, r.sy, r.sz, d);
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
