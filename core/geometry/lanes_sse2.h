// Four float lanes in SSE2 (the x86-64 baseline), in the shape the width-
// generic kernels (sphere_lanes.h, triangle_lanes.h) are written against:
// each operation is one IEEE-exact instruction, and each comparison names
// its NaN rule (ordered "lt", unordered "nlt"), so a kernel written once
// rounds and decides alike at every width. lanes_avx2.h and lanes_avx512.h
// are the same interface at 8 and 16 lanes. No fused multiply-add here or
// there: the kernels must equal the scalar ones bit for bit.
#pragma once

#include <emmintrin.h>

namespace hgrid::lanes_sse2 {

struct Lanes {
  static constexpr int kWidth = 4;
  using F = __m128;
  using M = __m128;  // all-ones lanes

  static F set1(float x) { return _mm_set1_ps(x); }
  static F zero() { return _mm_setzero_ps(); }
  static F load(const float* p) { return _mm_load_ps(p); }  // 16-byte aligned
  static void store(float* p, F x) { _mm_storeu_ps(p, x); }
  static F add(F a, F b) { return _mm_add_ps(a, b); }
  static F sub(F a, F b) { return _mm_sub_ps(a, b); }
  static F mul(F a, F b) { return _mm_mul_ps(a, b); }
  static F div(F a, F b) { return _mm_div_ps(a, b); }
  static F sqrt(F a) { return _mm_sqrt_ps(a); }
  static F signBits(F a) { return _mm_and_ps(a, _mm_set1_ps(-0.0f)); }
  static F abs(F a) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), a); }
  static F xorBits(F a, F b) { return _mm_xor_ps(a, b); }
  static F orBits(F a, F b) { return _mm_or_ps(a, b); }
  // Ordered comparisons are false on NaN; the "n" ones true.
  static M lt(F a, F b) { return _mm_cmplt_ps(a, b); }
  static M gt(F a, F b) { return _mm_cmpgt_ps(a, b); }
  static M eq(F a, F b) { return _mm_cmpeq_ps(a, b); }
  static M neq(F a, F b) { return _mm_cmpneq_ps(a, b); }
  static M nlt(F a, F b) { return _mm_cmpnlt_ps(a, b); }
  static M nle(F a, F b) { return _mm_cmpnle_ps(a, b); }
  static M nge(F a, F b) { return _mm_cmpnge_ps(a, b); }
  static M andMask(M a, M b) { return _mm_and_ps(a, b); }
  static M orMask(M a, M b) { return _mm_or_ps(a, b); }
  static M andNotMask(M a, M b) { return _mm_andnot_ps(a, b); }  // !a && b
  static F select(M m, F a, F b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); }  // m ? a : b
  static F zeroWhere(M m, F a) { return _mm_andnot_ps(m, a); }  // m ? +0 : a
  static int bits(M m) { return _mm_movemask_ps(m); }

  // Rows of four floats (16-byte aligned) to one register per column: lane
  // i of x is rows[i][0], and so on.
  static void transpose(const float* const rows[kWidth], F& x, F& y, F& z, F& w) {
    x = _mm_load_ps(rows[0]);
    y = _mm_load_ps(rows[1]);
    z = _mm_load_ps(rows[2]);
    w = _mm_load_ps(rows[3]);
    _MM_TRANSPOSE4_PS(x, y, z, w);
  }
};

}  // namespace hgrid::lanes_sse2
