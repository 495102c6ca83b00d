// Four float lanes in SSE2 (the x86-64 baseline), in the shape the width-
// generic kernels (sphere_lanes.h, triangle_lanes.h) are written against:
// each operation is one IEEE-exact instruction, and each comparison names
// its NaN rule (ordered "lt", unordered "nlt"), so a kernel written once
// rounds and decides alike at every width. lanes_avx2.h and lanes_avx512.h
// are the same interface at 8 and 16 lanes. No fused multiply-add here or
// there: the kernels must equal the scalar ones bit for bit.
#pragma once

#include "geometry/lane_op.h"

#include <emmintrin.h>

namespace hgrid::lanes_sse2 {

struct Lanes {
  static constexpr int kWidth = 4;
  using F = __m128;
  using M = __m128;  // all-ones lanes

  HGRID_LANE_OP F set1(float x) { return _mm_set1_ps(x); }
  HGRID_LANE_OP F zero() { return _mm_setzero_ps(); }
  HGRID_LANE_OP F load(const float* p) { return _mm_load_ps(p); }  // 16-byte aligned
  HGRID_LANE_OP void store(float* p, F x) { _mm_storeu_ps(p, x); }
  HGRID_LANE_OP F add(F a, F b) { return _mm_add_ps(a, b); }
  HGRID_LANE_OP F sub(F a, F b) { return _mm_sub_ps(a, b); }
  HGRID_LANE_OP F mul(F a, F b) { return _mm_mul_ps(a, b); }
  HGRID_LANE_OP F div(F a, F b) { return _mm_div_ps(a, b); }
  HGRID_LANE_OP F sqrt(F a) { return _mm_sqrt_ps(a); }
  HGRID_LANE_OP F signBits(F a) { return _mm_and_ps(a, _mm_set1_ps(-0.0f)); }
  HGRID_LANE_OP F abs(F a) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), a); }
  HGRID_LANE_OP F max(F a, F b) { return _mm_max_ps(a, b); }  // a > b ? a : b
  HGRID_LANE_OP F min(F a, F b) { return _mm_min_ps(a, b); }  // a < b ? a : b
  HGRID_LANE_OP F xorBits(F a, F b) { return _mm_xor_ps(a, b); }
  HGRID_LANE_OP F orBits(F a, F b) { return _mm_or_ps(a, b); }
  // Ordered comparisons are false on NaN; the "n" ones true.
  HGRID_LANE_OP M lt(F a, F b) { return _mm_cmplt_ps(a, b); }
  HGRID_LANE_OP M gt(F a, F b) { return _mm_cmpgt_ps(a, b); }
  HGRID_LANE_OP M eq(F a, F b) { return _mm_cmpeq_ps(a, b); }
  HGRID_LANE_OP M neq(F a, F b) { return _mm_cmpneq_ps(a, b); }
  HGRID_LANE_OP M nlt(F a, F b) { return _mm_cmpnlt_ps(a, b); }
  HGRID_LANE_OP M nle(F a, F b) { return _mm_cmpnle_ps(a, b); }
  HGRID_LANE_OP M nge(F a, F b) { return _mm_cmpnge_ps(a, b); }
  HGRID_LANE_OP M andMask(M a, M b) { return _mm_and_ps(a, b); }
  HGRID_LANE_OP M orMask(M a, M b) { return _mm_or_ps(a, b); }
  HGRID_LANE_OP M andNotMask(M a, M b) { return _mm_andnot_ps(a, b); }  // !a && b
  HGRID_LANE_OP F select(M m, F a, F b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); }  // m ? a : b
  HGRID_LANE_OP F zeroWhere(M m, F a) { return _mm_andnot_ps(m, a); }  // m ? +0 : a
  HGRID_LANE_OP int bits(M m) { return _mm_movemask_ps(m); }
  // The mask whose lane i is set when bit i of `bits` is.
  HGRID_LANE_OP M fromBits(int bits) {
    const __m128i lane = _mm_setr_epi32(1, 2, 4, 8);
    return _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(bits), lane), lane));
  }

  // Rows of four floats (16-byte aligned) to one register per column: lane
  // i of x is rows[i][0], and so on.
  HGRID_LANE_OP void transpose(const float* const rows[kWidth], F& x, F& y, F& z, F& w) {
    x = _mm_load_ps(rows[0]);
    y = _mm_load_ps(rows[1]);
    z = _mm_load_ps(rows[2]);
    w = _mm_load_ps(rows[3]);
    _MM_TRANSPOSE4_PS(x, y, z, w);
  }
};

}  // namespace hgrid::lanes_sse2
