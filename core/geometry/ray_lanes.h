// One sphere or one triangle against one ray per lane, written once for any
// lane width (the Lanes types of lanes_sse2.h, lanes_avx2.h,
// lanes_avx512.h): the transpose of sphere_lanes.h and triangle_lanes.h,
// whose lanes are objects and one ray. The rays are a packet's, kept as
// components (SpherePacketRays, TrianglePacketRays); the grids' packets
// take them at 4, 8 or 16 lanes (accel/kernels/packet_objects.h).
// Each lane performs intersectSphere's or intersectTriangle's float
// operations in their order, so every lane's answer is bit for bit the
// scalar one.
//
// Only templates here, always inlined, and no include of a Lanes header (see
// sphere_lanes.h).
#pragma once

#include "geometry/packet_rays.h"
#include "geometry/sphere.h"
#include "geometry/sphere_lanes.h"
#include "geometry/triangle_lanes.h"
#include "math/ray.h"

namespace hgrid {

// The lanes of `lanes` by intersectSphere's double path, one by one (rare:
// only rays or spheres outside sphere.h's float window get here).
template <class L>
[[gnu::always_inline]] inline int sphereRayLanesInDouble(const float* sphere, const SpherePacketRays& rays, int first,
                                                         const float* tMin, const float* tMax, int lanes, float* t) {
  const glm::vec3 center(sphere[0], sphere[1], sphere[2]);
  int hits = 0;
  for (int i = 0; i < L::kWidth; ++i) {
    if (!(lanes >> i & 1)) continue;
    const int r = first + i;
    const Ray ray{{rays.ox[r], rays.oy[r], rays.oz[r]}, {rays.dx[r], rays.dy[r], rays.dz[r]}};
    if (sphere_detail::intersectSphereInDouble(center, sphere[3], ray, tMin[r], tMax[r], t[i])) hits |= 1 << i;
  }
  return hits;
}

// Lane i: the nearest root of the sphere (centre, radius: 16 bytes, as a
// HotShape starts) along ray first + i (first a multiple of the width) in
// (tMin[first + i], tMax[first + i]), as intersectSphere gives it; arrays
// aligned as the rays' are. Returns the bit mask of the lanes of `lanes`
// that hit; t[i] is set for those (t holds L::kWidth floats).
template <class L>
[[gnu::always_inline]] inline int intersectSphereRayLanes(const SpherePacketRays& rays, int first, const float* sphere,
                                                          const float* tMin, const float* tMax, int lanes, float* t) {
  using F = typename L::F;
  using M = typename L::M;
  const F cx = L::set1(sphere[0]), cy = L::set1(sphere[1]), cz = L::set1(sphere[2]), r = L::set1(sphere[3]);
  const F ox = L::load(rays.ox + first), oy = L::load(rays.oy + first), oz = L::load(rays.oz + first);
  const F dx = L::load(rays.dx + first), dy = L::load(rays.dy + first), dz = L::load(rays.dz + first);
  const F a = L::load(rays.a + first);
  const F signBit = L::set1(-0.0f);
  const F fx = L::sub(ox, cx), fy = L::sub(oy, cy), fz = L::sub(oz, cz);
  const F r2 = L::mul(r, r);
  const F ff = dot3Lanes<L>(fx, fy, fz, fx, fy, fz);
  // Lanes outside the float window (sphere.h, sphere_detail) take the double path.
  const F low = L::set1(sphere_detail::kWindowLow), high = L::set1(sphere_detail::kWindowHigh);
  const int outside = L::bits(L::orMask(L::orMask(L::orMask(L::nge(a, low), L::nle(a, high)),
                                                  L::orMask(L::nge(r2, low), L::nle(r2, high))),
                                        L::nle(ff, high))) &
                      lanes;
  const F bHalf = L::xorBits(dot3Lanes<L>(fx, fy, fz, dx, dy, dz), signBit);  // -b/2
  const F k = L::div(bHalf, a);
  const F px = L::add(fx, L::mul(k, dx)), py = L::add(fy, L::mul(k, dy)), pz = L::add(fz, L::mul(k, dz));
  const F disc = L::mul(a, L::sub(r2, dot3Lanes<L>(px, py, pz, px, py, pz)));
  const M reaches = L::nlt(disc, L::zero());  // !(disc < 0), as the scalar test
  if (((L::bits(reaches) & lanes) | outside) == 0) return 0;
  const F c = L::sub(ff, r2);
  const F q = L::add(bHalf, L::orBits(L::abs(L::sqrt(disc)), L::signBits(bHalf)));  // copysign
  const M qZero = L::eq(q, L::zero());
  const F t0 = L::zeroWhere(qZero, L::div(c, q));
  const F t1 = L::zeroWhere(qZero, L::div(q, a));
  // if (t0 > t1) swap, as a select, so signed zeros and order match.
  const M swap = L::gt(t0, t1);
  const F lo = L::select(swap, t1, t0);
  const F hi = L::select(swap, t0, t1);
  const F vMin = L::load(tMin + first), vMax = L::load(tMax + first);
  const M loIn = L::andMask(L::gt(lo, vMin), L::lt(lo, vMax));
  const M hiIn = L::andMask(L::gt(hi, vMin), L::lt(hi, vMax));
  const int hit = L::bits(L::andMask(reaches, L::orMask(loIn, hiIn))) & lanes;
  L::store(t, L::select(loIn, lo, hi));
  if (outside == 0) return hit;
  return (hit & ~outside) | sphereRayLanesInDouble<L>(sphere, rays, first, tMin, tMax, outside, t);
}

// Per lane, for the lanes in `hit`: t and the barycentrics of v1 (u) and v2
// (v), as intersectTriangle's TriangleHit.
template <class L>
struct TriangleRayLanesHits {
  alignas(64) float t[L::kWidth], u[L::kWidth], v[L::kWidth];
  int hit = 0;       // lanes that hit (fallback lanes excluded)
  int fallback = 0;  // lanes with an edge function exactly 0: run the scalar test
};

// Lane i: the triangle at `vertices` (three 16-byte rows, each a vertex)
// against ray first + i (first a multiple of the width) over
// (tMin[first + i], tMax[first + i]), arrays aligned as the rays' are.
// lanes: the bit mask of lanes wanted; the others are computed and not
// reported.
//
// The shear permutes each ray's axes by its dominant direction component
// (kz), and the rays of one packet share the direction's signs but not
// always kz. The rays' origins are kept already permuted; lanes whose rays
// share the permutation take each vertex component once for all, any others
// gather it lane by lane. Either way a lane reads the components its ray's
// scalar test reads.
template <class L>
[[gnu::always_inline]] inline void intersectTriangleRayLanes(const TrianglePacketRays& rays, int first,
                                                             const float* vertices, const float* tMin,
                                                             const float* tMax, int lanes,
                                                             TriangleRayLanesHits<L>& out) {
  using F = typename L::F;
  // The vertices' components in each lane's permuted axes, relative to its
  // origin: rel[vertex][j] is (p - origin)[k_j], as the scalar test takes it.
  F rel[3][3];
  const int axes = rays.axesOf(first, L::kWidth);
  for (int j = 0; j < 3; ++j) {
    const F origin = L::load(rays.o[j] + first);
    for (int p = 0; p < 3; ++p) {
      const float* vertex = vertices + 4 * p;
      F component;
      if (axes != TrianglePacketRays::kMixedAxes) {
        component = L::set1(vertex[axes >> (2 * j) & 3]);
      } else {
        alignas(64) float gathered[L::kWidth];
        for (int i = 0; i < L::kWidth; ++i) gathered[i] = vertex[rays.axis[j][first + i]];
        component = L::load(gathered);
      }
      rel[p][j] = L::sub(component, origin);
    }
  }
  // Shear into each ray's frame.
  const F sx = L::load(rays.sx + first), sy = L::load(rays.sy + first);
  TriangleLaneShear<L> s;
  s.aKz = rel[0][2];
  s.bKz = rel[1][2];
  s.cKz = rel[2][2];
  s.ax = L::sub(rel[0][0], L::mul(sx, s.aKz));
  s.ay = L::sub(rel[0][1], L::mul(sy, s.aKz));
  s.bx = L::sub(rel[1][0], L::mul(sx, s.bKz));
  s.by = L::sub(rel[1][1], L::mul(sy, s.bKz));
  s.cx = L::sub(rel[2][0], L::mul(sx, s.cKz));
  s.cy = L::sub(rel[2][1], L::mul(sy, s.cKz));

  const TriangleLaneEdges<L> e = triangleLaneEdges<L>(s);
  out.fallback = L::bits(e.onEdge) & lanes;
  // Most triangles of a cell miss the rays: skip the distance then.
  if ((L::bits(e.inside) & lanes & ~out.fallback) == 0) {
    out.hit = 0;
    return;
  }
  const F sz = L::load(rays.sz + first);
  const TriangleLaneDistance<L> d = triangleLaneDistance<L>(e, s, sz, L::load(tMin + first), L::load(tMax + first));
  out.hit = L::bits(d.ok) & lanes & ~out.fallback;
  if (out.hit == 0) return;
  out.hit &= triangleLanesClearOfError<L>(e, s, sx, sy, sz, d);
  if (out.hit == 0) return;
  L::store(out.t, d.t);
  L::store(out.u, L::mul(e.V, d.invDet));
  L::store(out.v, L::mul(e.W, d.invDet));
}

}  // namespace hgrid
