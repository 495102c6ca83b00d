// The floating-point mode our kernels are written for, set on the thread
// that runs them.
//
// Every kernel (the slab tests, the grids' DDA, the triangle and sphere
// tests and their SIMD lanes) is written and tested for IEEE arithmetic:
// round to nearest, denormals kept. Embree recommends flush-to-zero and
// denormals-are-zero (the FTZ and DAZ bits of MXCSR) and its scene builds
// run with them on oneTBB's worker threads, which keep them afterwards. A
// parallel_for of ours landing on such a worker then read a denormal as
// zero, and the same ray answered otherwise than on another thread
// (fuzz_edits found it: the reciprocal of a direction component of -1e38 is
// a denormal, read as 0 it made a box's slab empty and the BVH missed).
//
// So each task that traces or builds sets the mode it needs for its own
// duration and gives the thread back as it found it; nothing depends on
// which thread a task lands on, or on what ran there before.
#pragma once

#include <xmmintrin.h>

namespace hgrid {

class IeeeFloatScope {
 public:
  IeeeFloatScope() : m_saved(_mm_getcsr()) {
    // All exceptions masked, round to nearest, no FTZ, no DAZ; the sticky
    // exception flags (bits 0-5) are kept.
    constexpr unsigned kIeeeControl = 0x1f80u;
    constexpr unsigned kExceptionFlags = 0x3fu;
    _mm_setcsr(kIeeeControl | (m_saved & kExceptionFlags));
  }
  ~IeeeFloatScope() { _mm_setcsr(m_saved); }
  IeeeFloatScope(const IeeeFloatScope&) = delete;
  IeeeFloatScope& operator=(const IeeeFloatScope&) = delete;

 private:
  unsigned m_saved;
};

}  // namespace hgrid
