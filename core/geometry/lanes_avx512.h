// Sixteen float lanes in AVX-512F, the interface of lanes_sse2.h (read it
// first), with comparisons into mask registers. Include this only where
// `#pragma GCC target("avx512f")` is in force (accel/kernels/tables_avx512.cpp),
// whose code runs only after the CPU check of accel/kernels/simd_path.h. AVX-512F
// alone: the bit operations go through the integer unit, since the float
// ones (and, xor) are AVX-512DQ.
#pragma once

#include "geometry/lane_op.h"

// GCC does not define __AVX512F__ under the pragma in C++: the file says so itself.
#if !defined(HGRID_TARGET_AVX512)
#error "lanes_avx512.h needs #pragma GCC target(\"avx512f\") (see the file comment)"
#endif

#include <immintrin.h>

namespace hgrid::lanes_avx512 {

struct Lanes {
  static constexpr int kWidth = 16;
  using F = __m512;
  using M = __mmask16;

  HGRID_LANE_OP F set1(float x) { return _mm512_set1_ps(x); }
  HGRID_LANE_OP F zero() { return _mm512_setzero_ps(); }
  HGRID_LANE_OP F load(const float* p) { return _mm512_load_ps(p); }  // 64-byte aligned
  HGRID_LANE_OP void store(float* p, F x) { _mm512_storeu_ps(p, x); }
  HGRID_LANE_OP F add(F a, F b) { return _mm512_add_ps(a, b); }
  HGRID_LANE_OP F sub(F a, F b) { return _mm512_sub_ps(a, b); }
  HGRID_LANE_OP F mul(F a, F b) { return _mm512_mul_ps(a, b); }
  HGRID_LANE_OP F div(F a, F b) { return _mm512_div_ps(a, b); }
  HGRID_LANE_OP F sqrt(F a) { return _mm512_sqrt_ps(a); }
  HGRID_LANE_OP F signBits(F a) { return bitAnd(a, _mm512_set1_epi32(int(0x80000000u))); }
  HGRID_LANE_OP F abs(F a) { return bitAnd(a, _mm512_set1_epi32(0x7fffffff)); }
  HGRID_LANE_OP F max(F a, F b) { return _mm512_max_ps(a, b); }  // a > b ? a : b
  HGRID_LANE_OP F min(F a, F b) { return _mm512_min_ps(a, b); }  // a < b ? a : b
  HGRID_LANE_OP F xorBits(F a, F b) {
    return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a), _mm512_castps_si512(b)));
  }
  HGRID_LANE_OP F orBits(F a, F b) {
    return _mm512_castsi512_ps(_mm512_or_si512(_mm512_castps_si512(a), _mm512_castps_si512(b)));
  }
  HGRID_LANE_OP M lt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OS); }
  HGRID_LANE_OP M gt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OS); }
  HGRID_LANE_OP M eq(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_EQ_OQ); }
  HGRID_LANE_OP M neq(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_NEQ_UQ); }
  HGRID_LANE_OP M nlt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_NLT_US); }
  HGRID_LANE_OP M nle(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_NLE_US); }
  HGRID_LANE_OP M nge(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_NGE_US); }
  HGRID_LANE_OP M andMask(M a, M b) { return M(a & b); }
  HGRID_LANE_OP M orMask(M a, M b) { return M(a | b); }
  HGRID_LANE_OP M andNotMask(M a, M b) { return M(~a & b); }
  HGRID_LANE_OP F select(M m, F a, F b) { return _mm512_mask_blend_ps(m, b, a); }
  HGRID_LANE_OP F zeroWhere(M m, F a) { return _mm512_maskz_mov_ps(M(~m), a); }
  HGRID_LANE_OP int bits(M m) { return int(m); }
  HGRID_LANE_OP M fromBits(int bits) { return M(bits); }

  // Rows i, i + 4, i + 8 and i + 12 share a register, one per 128-bit
  // block; the 4x4 transpose of each block then leaves lane i holding row i.
  HGRID_LANE_OP void transpose(const float* const rows[kWidth], F& x, F& y, F& z, F& w) {
    F r[4];
    for (int i = 0; i < 4; ++i) {
      r[i] = _mm512_castps128_ps512(_mm_load_ps(rows[i]));
      r[i] = _mm512_insertf32x4(r[i], _mm_load_ps(rows[i + 4]), 1);
      r[i] = _mm512_insertf32x4(r[i], _mm_load_ps(rows[i + 8]), 2);
      r[i] = _mm512_insertf32x4(r[i], _mm_load_ps(rows[i + 12]), 3);
    }
    const F r0 = r[0], r1 = r[1], r2 = r[2], r3 = r[3];
    const F t0 = _mm512_unpacklo_ps(r0, r1), t1 = _mm512_unpacklo_ps(r2, r3);
    const F t2 = _mm512_unpackhi_ps(r0, r1), t3 = _mm512_unpackhi_ps(r2, r3);
    x = _mm512_shuffle_ps(t0, t1, _MM_SHUFFLE(1, 0, 1, 0));
    y = _mm512_shuffle_ps(t0, t1, _MM_SHUFFLE(3, 2, 3, 2));
    z = _mm512_shuffle_ps(t2, t3, _MM_SHUFFLE(1, 0, 1, 0));
    w = _mm512_shuffle_ps(t2, t3, _MM_SHUFFLE(3, 2, 3, 2));
  }

 private:
  HGRID_LANE_OP F bitAnd(F a, __m512i b) { return _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(a), b)); }
};

}  // namespace hgrid::lanes_avx512
