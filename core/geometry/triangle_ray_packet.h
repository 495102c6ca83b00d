// One triangle against four rays at once in SSE2, for the grids' packets
// (wrapped_grid_packets.cpp): the transpose of triangle_packet.h, whose
// lanes are four triangles and one ray, as sphere_packet.h is the transpose
// of sphere_batch.h. Each lane computes what intersectTriangle (triangle.h)
// computes for its ray over its own (tMin, tMax), operation for operation,
// through the steps triangle_lanes.h shares with the triangle lanes; a lane
// with an edge function exactly 0 is reported in `fallback` for the scalar
// test's double-precision decision.
//
// The shear permutes each ray's axes by its dominant direction component
// (kz), and the rays of one packet share the direction's signs but not
// always kz. The rays' origins are kept already permuted; a group of four
// rays with the same permutation takes each vertex component once for all
// four lanes, any other gathers it lane by lane. Either way a lane reads the
// components its ray's scalar test reads. Mixed groups are rare (1-5 % of
// the bench's camera and shadow ray groups: a view crossing a diagonal), and
// gathering them measured level with sending their rays to the scalar test.
//
// The triangle is three rows of four floats, each row's first three a
// vertex: the layout of the grids' hot record (accel/kernels/hot_shape.h).
#pragma once

#include <cstdint>

#include <emmintrin.h>

#include "geometry/lanes_sse2.h"
#include "geometry/triangle_lanes.h"
#include "math/ray.h"

namespace hgrid {

// The shear constants of up to 64 rays, components by ray, in groups of
// four consecutive rays.
struct TrianglePacketRays {
  static constexpr int kCapacity = 64;
  static constexpr int kMixedAxes = -1;
  alignas(16) float o[3][kCapacity];  // the origin's kx, ky, kz components
  alignas(16) float sx[kCapacity];
  alignas(16) float sy[kCapacity];
  alignas(16) float sz[kCapacity];
  alignas(16) std::int8_t axis[3][kCapacity];  // kx, ky, kz
  // Per group: kx | ky << 2 | kz << 4 when its four rays share them, else kMixedAxes.
  std::int8_t groupAxes[kCapacity / 4];

  void set(int i, const TraceRay& ray) {
    const WatertightShear& s = ray.shear;
    const int k[3] = {s.kx, s.ky, s.kz};
    for (int j = 0; j < 3; ++j) {
      o[j][i] = ray.ray.origin[k[j]];
      axis[j][i] = std::int8_t(k[j]);
    }
    sx[i] = s.sx;
    sy[i] = s.sy;
    sz[i] = s.sz;
  }
  // After set() of rays 0 .. count - 1: the last group padded with copies of
  // its last ray (so padding never mixes a group), and each group's axes.
  void finish(int count) {
    for (int i = count; i % 4 != 0; ++i) copy(i, count - 1);
    for (int g = 0; 4 * g < count; ++g) {
      const int code = axesCode(4 * g);
      bool same = true;
      for (int i = 4 * g + 1; i < 4 * g + 4; ++i) same = same && axesCode(i) == code;
      groupAxes[g] = std::int8_t(same ? code : kMixedAxes);
    }
  }

 private:
  int axesCode(int i) const { return axis[0][i] | axis[1][i] << 2 | axis[2][i] << 4; }
  void copy(int to, int from) {
    for (int j = 0; j < 3; ++j) {
      o[j][to] = o[j][from];
      axis[j][to] = axis[j][from];
    }
    sx[to] = sx[from];
    sy[to] = sy[from];
    sz[to] = sz[from];
  }
};

// Per lane, for the lanes in `hit`: t and the barycentrics of v1 (u) and v2
// (v), as intersectTriangle's TriangleHit.
struct TriangleRayGroupHits {
  alignas(16) float t[4], u[4], v[4];
  int hit = 0;       // lanes that hit (fallback lanes excluded)
  int fallback = 0;  // lanes with an edge function exactly 0: run the scalar test
};

namespace triangle_ray_packet_detail {
// Component axis[i] of the vertex at `vertex`, lane i.
inline __m128 gather(const float* vertex, const std::int8_t* axis) {
  return _mm_setr_ps(vertex[axis[0]], vertex[axis[1]], vertex[axis[2]], vertex[axis[3]]);
}
}  // namespace triangle_ray_packet_detail

// Lane i: the triangle at `vertices` (three 16-byte rows) against ray
// first + i (first a multiple of 4) over (tMin[first + i], tMax[first + i]),
// arrays aligned as the rays' are. lanes: the bit mask of lanes wanted;
// the others are computed and not reported.
inline void intersectTriangleRayGroup(const TrianglePacketRays& rays, int first, const float* vertices,
                                      const float* tMin, const float* tMax, int lanes, TriangleRayGroupHits& out) {
  using L = lanes_sse2::Lanes;
  using F = L::F;
  // The vertices' components in each lane's permuted axes, relative to its
  // origin: rel[vertex][j] is (p - origin)[k_j], as the scalar test takes it.
  F rel[3][3];
  const int axes = rays.groupAxes[first / 4];
  for (int j = 0; j < 3; ++j) {
    const F origin = L::load(rays.o[j] + first);
    for (int p = 0; p < 3; ++p) {
      const float* vertex = vertices + 4 * p;
      const F component = axes != TrianglePacketRays::kMixedAxes
                              ? L::set1(vertex[axes >> (2 * j) & 3])
                              : triangle_ray_packet_detail::gather(vertex, rays.axis[j] + first);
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
