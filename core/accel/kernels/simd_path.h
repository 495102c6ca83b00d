// Which instruction set the batch kernels (accel/kernels/hot_batch.h) run with,
// chosen once at start-up: the widest the CPU has, or the one the
// environment variable HGRID_SIMD names (scalar, sse2, avx2, avx512), which
// is refused with a clear error when the value is unknown or the CPU lacks
// it. The build itself stays baseline x86-64 (SSE2): only the files of the
// AVX2 and AVX-512 kernels are compiled for those sets, and they are called
// only when the CPU check (cpuHasSimdPath) says so.
//
// Tests switch paths with setSimdPath while no ray is being traced; the
// choice is one atomic pointer, read once per query.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hgrid {

enum class SimdPath { Scalar, Sse2, Avx2, Avx512 };

inline constexpr SimdPath kAllSimdPaths[] = {SimdPath::Scalar, SimdPath::Sse2, SimdPath::Avx2, SimdPath::Avx512};

std::string_view simdPathName(SimdPath path);  // "scalar", "sse2", "avx2", "avx512"
int simdPathWidth(SimdPath path);               // lanes per kernel call: 1, 4, 8, 16
std::optional<SimdPath> parseSimdPath(std::string_view name);

// Whether this CPU (and its operating system, which must save the wider
// registers) can run the path.
bool cpuHasSimdPath(SimdPath path);
// The paths this CPU can run, narrowest first.
std::vector<SimdPath> availableSimdPaths();

// The path in use: HGRID_SIMD's on the first call, else the widest the CPU
// has. Throws std::invalid_argument naming the bad value or the missing
// instruction set (the command line calls it at start-up to report that).
SimdPath activeSimdPath();
// Throws std::invalid_argument when the CPU lacks the path.
void setSimdPath(SimdPath path);

// "avx2 (8 lanes, forced by HGRID_SIMD)" or "avx512 (16 lanes, widest on this CPU)".
std::string describeActiveSimdPath();

// Of a family of kernel tables, one per path, the one of `path`.
template <class Table>
const Table& tableOf(SimdPath path, const Table& scalar, const Table& sse2, const Table& avx2, const Table& avx512) {
  switch (path) {
    case SimdPath::Scalar: return scalar;
    case SimdPath::Sse2: return sse2;
    case SimdPath::Avx2: return avx2;
    case SimdPath::Avx512: return avx512;
  }
  return scalar;
}

}  // namespace hgrid
