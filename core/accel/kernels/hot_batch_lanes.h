// The batch kernels of hot_batch.h for one lane width L (geometry/lanes_*.h):
// objects gathered from their hot records by id, transposed into lanes, a
// chunk tested at once, and the lanes that hit taken in order
// against the best so far, as one scalar test after another would take them.
// A triangle lane whose edge function is exactly 0 gets the scalar test.
//
// Only templates, included by each tables_<isa>.cpp after its
// `#pragma GCC target`, so every instantiation is compiled for that
// instruction set and inlines the lane operations; the files include
// everything else (the standard library, glm, the scalar kernels) before
// the pragma, so nothing with external linkage is compiled for a set the
// CPU may lack.
#pragma once

#include <algorithm>
#include <bit>

#include "accel/kernels/hot_batch.h"
#include "geometry/sphere_lanes.h"
#include "geometry/triangle_lanes.h"

namespace hgrid::hot_batch_detail {

// Every function here is a template on the lane types, which differ per
// file (see kernelsFor), so no two files' instantiations share a name.

// The lanes of a chunk that hold objects, `left` of them still to test.
template <class L>
int chunkMask(int left) {
  return left >= L::kWidth ? int((1u << L::kWidth) - 1u) : (1 << left) - 1;
}

// Row `row` of each object of the chunk starting at `first`, the last object
// repeated into lanes past n (masked out).
template <class L>
[[gnu::always_inline]] inline void gatherRows(const HotShape* hot, const GeometryId* ids, int first, int n, int row, typename L::F& x,
                typename L::F& y, typename L::F& z, typename L::F& w) {
  const float* rows[L::kWidth];
  for (int i = 0; i < L::kWidth; ++i) rows[i] = hot[ids[std::min(first + i, n - 1)]].row(row);
  L::transpose(rows, x, y, z, w);
}

// Every sphere of the chunk at `first`: the bit mask of the lanes that hit
// in (tMin, tMax), with their distances in t.
template <class L>
[[gnu::always_inline]] inline int sphereChunk(const HotShape* hot, const GeometryId* ids, int first, int n, const SphereLanesRay<L>& ray,
                float tMin, float tMax, float* t) {
  typename L::F cx, cy, cz, r;
  gatherRows<L>(hot, ids, first, n, 0, cx, cy, cz, r);
  return intersectSphereLanes<L>(ray, cx, cy, cz, r, tMin, tMax, t) & chunkMask<L>(n - first);
}

template <class L>
[[gnu::always_inline]] inline void triangleChunk(const HotShape* hot, const GeometryId* ids, int first, int n, const TriangleLanesRay<L>& ray,
                   float tMin, float tMax, TriangleLanesHits<L>& hits) {
  typename L::F v[3][3], unused;
  for (int k = 0; k < 3; ++k) gatherRows<L>(hot, ids, first, n, k, v[k][0], v[k][1], v[k][2], unused);
  intersectTriangleLanes<L>(v, ray, tMin, tMax, chunkMask<L>(n - first), hits);
}

template <class L>
bool scalarTriangle(const HotShape& h, const TraceRay& ray, float tMin, float tMax, TriangleHit& hit) {
  return intersectTriangle(h.p0, h.p1, h.p2, ray, tMin, tMax, hit);
}

// Calls chunk.template operator()<L>(first) over [first, n) in chunks of the
// lane types Ls, widest first: a chunk of a type while it fills more than
// half of it, the narrower types for the rest (a batch of three spheres
// costs a 4-lane test, not a 16-lane one). Stops when a call returns true.
template <class L, class... Narrower, class Chunk>
[[gnu::always_inline]] inline bool forEachChunk(int first, int n, Chunk& chunk) {
  for (; first < n; first += L::kWidth) {
    if constexpr (sizeof...(Narrower) > 0)
      if (n - first <= L::kWidth / 2) return forEachChunk<Narrower...>(first, n, chunk);
    if (chunk.template operator()<L>(first)) return true;
  }
  return false;
}

template <class... Ls>
int closestSphere(const HotShape* hot, const GeometryId* ids, int n, const Ray& ray, float tMin, float& best) {
  int winner = -1;
  auto chunk = [&]<class L>(int first) {
    alignas(64) float t[L::kWidth];
    for (int todo = sphereChunk<L>(hot, ids, first, n, SphereLanesRay<L>(ray), tMin, best, t); todo != 0;
         todo &= todo - 1) {
      const int lane = std::countr_zero(unsigned(todo));
      if (t[lane] < best) {
        best = t[lane];
        winner = first + lane;
      }
    }
    return false;
  };
  forEachChunk<Ls...>(0, n, chunk);
  return winner;
}

template <class... Ls>
bool anySphere(const HotShape* hot, const GeometryId* ids, int n, const Ray& ray, float tMin, float tMax) {
  auto chunk = [&]<class L>(int first) {
    alignas(64) float t[L::kWidth];
    return sphereChunk<L>(hot, ids, first, n, SphereLanesRay<L>(ray), tMin, tMax, t) != 0;
  };
  return forEachChunk<Ls...>(0, n, chunk);
}

template <class... Ls>
int closestTriangle(const HotShape* hot, const GeometryId* ids, int n, const TraceRay& ray, float tMin, float& best,
                    TriangleHit& hit) {
  int winner = -1;
  auto chunk = [&]<class L>(int first) {
    TriangleLanesHits<L> h;
    triangleChunk<L>(hot, ids, first, n, TriangleLanesRay<L>(ray), tMin, best, h);
    // Lanes in order, each against the best hit so far.
    for (int todo = h.hit | h.fallback; todo != 0; todo &= todo - 1) {
      const int lane = std::countr_zero(unsigned(todo));
      TriangleHit th;
      if ((h.fallback >> lane) & 1) {
        if (!scalarTriangle<L>(hot[ids[first + lane]], ray, tMin, best, th)) continue;
      } else {
        if (!triangleLaneHitBefore(h, lane, best)) continue;
        th = {h.t[lane], h.u[lane], h.v[lane]};
      }
      best = th.t;
      hit = th;
      winner = first + lane;
    }
    return false;
  };
  forEachChunk<Ls...>(0, n, chunk);
  return winner;
}

template <class... Ls>
bool anyTriangle(const HotShape* hot, const GeometryId* ids, int n, const TraceRay& ray, float tMin, float tMax) {
  auto chunk = [&]<class L>(int first) {
    TriangleLanesHits<L> h;
    triangleChunk<L>(hot, ids, first, n, TriangleLanesRay<L>(ray), tMin, tMax, h);
    if (h.hit != 0) return true;
    for (int todo = h.fallback; todo != 0; todo &= todo - 1) {
      TriangleHit th;
      if (scalarTriangle<L>(hot[ids[first + std::countr_zero(unsigned(todo))]], ray, tMin, tMax, th)) return true;
    }
    return false;
  };
  return forEachChunk<Ls...>(0, n, chunk);
}

// The table of a path whose lane types are Ls, widest first. Each
// tables_<isa>.cpp passes types of its own (empty structs deriving from
// the Lanes of lanes_*.h, in an unnamed namespace), so every instantiation
// is local to the file that compiled it for its instruction set.
template <class... Ls>
constexpr HotBatchKernels kernelsFor(SimdPath path) {
  return {path, closestSphere<Ls...>, closestTriangle<Ls...>, anySphere<Ls...>, anyTriangle<Ls...>};
}

}  // namespace hgrid::hot_batch_detail
