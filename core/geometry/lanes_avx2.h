// Eight float lanes in AVX2, the interface of lanes_sse2.h (read it first).
// Include this only where `#pragma GCC target("avx2")` is in force (the
// kernel tables of accel/kernels/tables_avx2.cpp): the baseline build has no AVX,
// and code from here runs only after the CPU check of accel/kernels/simd_path.h.
// No "fma" in the target: the compiler cannot contract a product and a sum.
#pragma once

#include "geometry/lane_op.h"

// GCC does not define __AVX2__ under the pragma in C++: the file says so itself.
#if !defined(HGRID_TARGET_AVX2)
#error "lanes_avx2.h needs #pragma GCC target(\"avx2\") (see the file comment)"
#endif

#include <immintrin.h>

namespace hgrid::lanes_avx2 {

struct Lanes {
  static constexpr int kWidth = 8;
  using F = __m256;
  using M = __m256;

  HGRID_LANE_OP F set1(float x) { return _mm256_set1_ps(x); }
  HGRID_LANE_OP F zero() { return _mm256_setzero_ps(); }
  HGRID_LANE_OP F load(const float* p) { return _mm256_load_ps(p); }  // 32-byte aligned
  HGRID_LANE_OP void store(float* p, F x) { _mm256_storeu_ps(p, x); }
  HGRID_LANE_OP F add(F a, F b) { return _mm256_add_ps(a, b); }
  HGRID_LANE_OP F sub(F a, F b) { return _mm256_sub_ps(a, b); }
  HGRID_LANE_OP F mul(F a, F b) { return _mm256_mul_ps(a, b); }
  HGRID_LANE_OP F div(F a, F b) { return _mm256_div_ps(a, b); }
  HGRID_LANE_OP F sqrt(F a) { return _mm256_sqrt_ps(a); }
  HGRID_LANE_OP F signBits(F a) { return _mm256_and_ps(a, _mm256_set1_ps(-0.0f)); }
  HGRID_LANE_OP F abs(F a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }
  HGRID_LANE_OP F max(F a, F b) { return _mm256_max_ps(a, b); }  // a > b ? a : b
  HGRID_LANE_OP F min(F a, F b) { return _mm256_min_ps(a, b); }  // a < b ? a : b
  HGRID_LANE_OP F xorBits(F a, F b) { return _mm256_xor_ps(a, b); }
  HGRID_LANE_OP F orBits(F a, F b) { return _mm256_or_ps(a, b); }
  // The predicates of the SSE2 comparisons: _CMP_LT_OS is CMPLTPS, _CMP_NLT_US is CMPNLTPS, ...
  HGRID_LANE_OP M lt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LT_OS); }
  HGRID_LANE_OP M gt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_GT_OS); }
  HGRID_LANE_OP M eq(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_EQ_OQ); }
  HGRID_LANE_OP M neq(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_NEQ_UQ); }
  HGRID_LANE_OP M nlt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_NLT_US); }
  HGRID_LANE_OP M nle(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_NLE_US); }
  HGRID_LANE_OP M nge(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_NGE_US); }
  HGRID_LANE_OP M andMask(M a, M b) { return _mm256_and_ps(a, b); }
  HGRID_LANE_OP M orMask(M a, M b) { return _mm256_or_ps(a, b); }
  HGRID_LANE_OP M andNotMask(M a, M b) { return _mm256_andnot_ps(a, b); }
  HGRID_LANE_OP F select(M m, F a, F b) { return _mm256_blendv_ps(b, a, m); }
  HGRID_LANE_OP F zeroWhere(M m, F a) { return _mm256_andnot_ps(m, a); }
  HGRID_LANE_OP int bits(M m) { return _mm256_movemask_ps(m); }
  HGRID_LANE_OP M fromBits(int bits) {
    const __m256i lane = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    return _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(bits), lane), lane));
  }

  // Rows i and i + 4 share a register, one per 128-bit half; the 4x4
  // transpose of each half then leaves lane i holding row i.
  HGRID_LANE_OP void transpose(const float* const rows[kWidth], F& x, F& y, F& z, F& w) {
    const F r0 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(rows[0])), _mm_load_ps(rows[4]), 1);
    const F r1 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(rows[1])), _mm_load_ps(rows[5]), 1);
    const F r2 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(rows[2])), _mm_load_ps(rows[6]), 1);
    const F r3 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(rows[3])), _mm_load_ps(rows[7]), 1);
    const F t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpacklo_ps(r2, r3);
    const F t2 = _mm256_unpackhi_ps(r0, r1), t3 = _mm256_unpackhi_ps(r2, r3);
    x = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(1, 0, 1, 0));
    y = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(3, 2, 3, 2));
    z = _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(1, 0, 1, 0));
    w = _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(3, 2, 3, 2));
  }
};

}  // namespace hgrid::lanes_avx2
