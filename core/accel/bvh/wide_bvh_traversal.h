// Closest-hit and any-hit traversal of a WideBvh (wide_bvh.h): one SSE slab
// test over a node's four child boxes, hit children visited nearest entry
// first, and a closest hit that shrinks tMax so entries farther than the best
// hit so far are dropped when popped.
//
// SSE2 only, and no runtime dispatch: SSE2 is part of the x86-64 baseline
// (every x86-64 CPU has it, and the compiler already uses it for all scalar
// float code), so these kernels run on any machine the binary runs on. The
// 4-wide node matches a 128-bit register exactly; 8-wide AVX nodes would need
// a target check and a second layout.
//
// The slab test is the one of intersectSlabs (math/aabb.h) lane for lane,
// and decides every box the same way: the same subtraction and product per
// plane, the far distance widened by 2*gamma(3) (Ize, "Robust BVH Ray
// Traversal", JCGT 2013) with the same operations, and max/min in the operand
// order of the scalar ternaries (MAXPS/MINPS return the second operand on a
// tie or NaN, as `a > b ? a : b` does). The scalar test swaps near and far
// per axis; here the ray's direction signs pick the near plane once, which is
// the same pair because (lo - o) * inv <= (hi - o) * inv exactly when inv > 0
// (rounding is monotone). An axis whose planes' t would overflow
// (isNegligibleDirection) is a test of the origin against the slab widened by
// the ray's reach along it in the scalar code; rays with such an axis take a
// second instantiation that does the same, so the common kernel has no
// branch for it. Counting is a template parameter too: a
// traversal without counters does no counting work.
//
// Counters: cellsVisited counts wide nodes visited plus leaves entered,
// objectsTested counts primitive tests.
#pragma once

#include <emmintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "accel/bvh/bvh_tree.h"
#include "accel/traversal_counters.h"
#include "accel/bvh/wide_bvh.h"
#include "math/ray.h"

#if !defined(__SSE2__)
#error "wide_bvh_traversal.h needs SSE2 (the x86-64 baseline)"
#endif

namespace hgrid {

// The per-ray constants of the 4-wide slab test, broadcast once per ray.
struct WideRay {
  __m128 origin[3];
  __m128 invDirection[3];
  int nearPlane[3], farPlane[3];
  float direction[3];
  bool parallel[3];
  bool anyParallel = false;

  explicit WideRay(const TraceRay& r) {
    for (int a = 0; a < 3; ++a) {
      origin[a] = _mm_set1_ps(r.ray.origin[a]);
      invDirection[a] = _mm_set1_ps(r.invDirection[a]);
      const bool positive = r.invDirection[a] >= 0.0f;
      nearPlane[a] = positive ? a : 3 + a;
      farPlane[a] = positive ? 3 + a : a;
      direction[a] = r.ray.direction[a];
      parallel[a] = isNegligibleDirection(direction[a]);
      anyParallel = anyParallel || parallel[a];
    }
  }
};

// Bit i set when the ray enters child i within [tMin, tMax]; tEntry holds
// each child's entry distance (max of tMin and the near planes).
template <bool kParallel>
inline int intersectChildren(const WideBvhNode& node, const WideRay& r, __m128 tMin, __m128 tMax, __m128& tEntry) {
  const __m128 widen = _mm_set1_ps(2.0f * gamma(3));
  const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  __m128 t0 = tMin, t1 = tMax;
  __m128 inside = _mm_castsi128_ps(_mm_set1_epi32(-1));
  for (int a = 0; a < 3; ++a) {
    if constexpr (kParallel) {
      if (r.parallel[a]) {
        // Within the ray's reach of the slab, as intersectSlabs decides it
        // (tMin and tMax are broadcasts; "not greater" keeps its NaN rule).
        const float tSpan = std::max(std::fabs(_mm_cvtss_f32(tMin)), std::fabs(_mm_cvtss_f32(tMax)));
        const __m128 reach = _mm_set1_ps(negligibleDirectionReach(r.direction[a], tSpan));
        const __m128 below = _mm_sub_ps(_mm_load_ps(node.planes[a]), r.origin[a]);
        const __m128 above = _mm_sub_ps(r.origin[a], _mm_load_ps(node.planes[3 + a]));
        inside = _mm_and_ps(inside, _mm_and_ps(_mm_cmpngt_ps(below, reach), _mm_cmpngt_ps(above, reach)));
        continue;
      }
    }
    const __m128 tNear =
        _mm_mul_ps(_mm_sub_ps(_mm_load_ps(node.planes[r.nearPlane[a]]), r.origin[a]), r.invDirection[a]);
    __m128 tFar = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(node.planes[r.farPlane[a]]), r.origin[a]), r.invDirection[a]);
    tFar = _mm_add_ps(tFar, _mm_mul_ps(_mm_and_ps(tFar, absMask), widen));
    t0 = _mm_max_ps(tNear, t0);
    t1 = _mm_min_ps(tFar, t1);
  }
  tEntry = t0;
  const int mask = _mm_movemask_ps(_mm_and_ps(_mm_cmple_ps(t0, t1), inside));
  return mask & ((1 << node.childCount) - 1);
}

namespace wide_bvh_detail {

// A child waiting on the stack: an inner node (count 0) or a leaf's
// primitive run, with the distance at which the ray enters its box.
struct Entry {
  std::uint32_t index;
  std::uint32_t count;
  float t;
};

// Each node visited leaves at most three siblings on the stack, and the
// collapsed tree is no deeper than the binary one.
inline constexpr int kStackSize = 3 * BvhTree::kMaxDepth + 1;

template <bool kCount, bool kParallel, class PrimTest>
bool closestHit(const WideBvh& bvh, const WideRay& ray, float tMin, float tMax, PrimTest& test,
                TraversalCounters* counters) {
  const WideBvhNode* nodes = bvh.nodes().data();
  const __m128 tMinV = _mm_set1_ps(tMin);
  Entry stack[kStackSize];
  int top = 0;
  Entry cur{0, 0, tMin};
  bool hit = false;
  for (;;) {
    if (cur.count == 0) {
      const WideBvhNode& node = nodes[cur.index];
      if constexpr (kCount) ++counters->cellsVisited;
      __m128 tEntry;
      int mask = intersectChildren<kParallel>(node, ray, tMinV, _mm_set1_ps(tMax), tEntry);
      if (mask != 0) {
        alignas(16) float t[4];
        _mm_store_ps(t, tEntry);
        // Insertion sort of at most four: nearest entry first, lane order on ties.
        Entry hits[4];
        int n = 0;
        while (mask != 0) {
          const int i = std::countr_zero(unsigned(mask));
          mask &= mask - 1;
          const Entry e{node.child[i], node.count[i], t[i]};
          int j = n++;
          for (; j > 0 && hits[j - 1].t > e.t; --j) hits[j] = hits[j - 1];
          hits[j] = e;
        }
        for (int k = n - 1; k >= 1; --k) stack[top++] = hits[k];
        cur = hits[0];
        continue;
      }
    } else {
      if constexpr (kCount) {
        ++counters->cellsVisited;
        counters->objectsTested += cur.count;
      }
      if (test(cur.index, cur.count, tMax)) hit = true;
    }
    // Pop the next entry that can still hold a closer hit: one entered past
    // the best hit is a box the scalar test would now reject too.
    do {
      if (top == 0) return hit;
      cur = stack[--top];
    } while (cur.t > tMax);
  }
}

template <bool kCount, bool kParallel, class PrimTest>
bool anyHit(const WideBvh& bvh, const WideRay& ray, float tMin, float tMax, PrimTest& test,
            TraversalCounters* counters) {
  const WideBvhNode* nodes = bvh.nodes().data();
  const __m128 tMinV = _mm_set1_ps(tMin), tMaxV = _mm_set1_ps(tMax);
  Entry stack[kStackSize];
  int top = 0;
  stack[top++] = {0, 0, tMin};
  while (top > 0) {
    const Entry cur = stack[--top];
    if (cur.count == 0) {
      const WideBvhNode& node = nodes[cur.index];
      if constexpr (kCount) ++counters->cellsVisited;
      __m128 tEntry;
      int mask = intersectChildren<kParallel>(node, ray, tMinV, tMaxV, tEntry);
      while (mask != 0) {
        const int i = std::countr_zero(unsigned(mask));
        mask &= mask - 1;
        stack[top++] = {node.child[i], node.count[i], 0.0f};
      }
      continue;
    }
    if constexpr (kCount) {
      ++counters->cellsVisited;
      counters->objectsTested += cur.count;
    }
    if (test(cur.index, cur.count)) return true;
  }
  return false;
}

}  // namespace wide_bvh_detail

// test(first, count, tMax&) -> bool: intersect a leaf's primitives (first is
// the leaf's child reference, see WideBvh::relocateLeaves), shrinking tMax on
// a hit. Returns whether anything was hit. With the ray broadcast already,
// for a caller that walks many BVHs with one ray (a grid's bricks).
template <class PrimTest>
bool wideClosestHit(const WideBvh& bvh, const WideRay& wide, float tMin, float tMax, PrimTest&& test,
                    TraversalCounters* counters = nullptr) {
  namespace detail = wide_bvh_detail;
  if (bvh.empty()) return false;
  return dispatchCounting(counters, [&]<bool kCount>() {
    return wide.anyParallel ? detail::closestHit<kCount, true>(bvh, wide, tMin, tMax, test, counters)
                            : detail::closestHit<kCount, false>(bvh, wide, tMin, tMax, test, counters);
  });
}

// test(first, count) -> bool: any hit of a leaf's primitives within (tMin, tMax).
// With the ray broadcast already.
template <class PrimTest>
bool wideAnyHit(const WideBvh& bvh, const WideRay& wide, float tMin, float tMax, PrimTest&& test,
                TraversalCounters* counters = nullptr) {
  namespace detail = wide_bvh_detail;
  if (bvh.empty()) return false;
  return dispatchCounting(counters, [&]<bool kCount>() {
    return wide.anyParallel ? detail::anyHit<kCount, true>(bvh, wide, tMin, tMax, test, counters)
                            : detail::anyHit<kCount, false>(bvh, wide, tMin, tMax, test, counters);
  });
}

// The same two, the ray broadcast here (not for an empty tree).
template <class PrimTest>
bool wideClosestHit(const WideBvh& bvh, const TraceRay& ray, float tMin, float tMax, PrimTest&& test,
                    TraversalCounters* counters = nullptr) {
  return !bvh.empty() && wideClosestHit(bvh, WideRay(ray), tMin, tMax, test, counters);
}

template <class PrimTest>
bool wideAnyHit(const WideBvh& bvh, const TraceRay& ray, float tMin, float tMax, PrimTest&& test,
                TraversalCounters* counters = nullptr) {
  return !bvh.empty() && wideAnyHit(bvh, WideRay(ray), tMin, tMax, test, counters);
}

}  // namespace hgrid
