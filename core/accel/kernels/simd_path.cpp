#include "accel/kernels/simd_path.h"

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

namespace hgrid {

namespace {

constexpr int kUnset = -1;
std::atomic<int> g_path{kUnset};
std::atomic<bool> g_fromEnvironment{false};
std::mutex g_initMutex;

// The path without HGRID_SIMD: the widest the CPU has. On the AMD EPYC
// (Zen 4) this was measured on, the wide paths are level with SSE2 on the
// built-in scenes, not faster (performance.md): a grid cell's batch
// rarely fills 8 or 16 lanes, gathering hot records into lanes costs about
// what the wider test saves, and Zen 4 runs a 512-bit operation as two
// 256-bit halves.
SimdPath widestAvailable() {
  SimdPath widest = SimdPath::Scalar;
  for (SimdPath p : kAllSimdPaths)
    if (cpuHasSimdPath(p)) widest = p;
  return widest;
}

std::string allNames() {
  std::string names;
  for (SimdPath p : kAllSimdPaths) names += (names.empty() ? "" : "|") + std::string(simdPathName(p));
  return names;
}

void requireCpuHas(SimdPath path, std::string_view source) {
  if (cpuHasSimdPath(path)) return;
  std::string have;
  for (SimdPath p : availableSimdPaths()) have += (have.empty() ? "" : ", ") + std::string(simdPathName(p));
  throw std::invalid_argument(std::string(source) + ": this CPU cannot run the " + std::string(simdPathName(path)) +
                              " kernels (it has: " + have + ")");
}

// HGRID_SIMD's choice, or the widest path; throws for a bad value.
SimdPath initialPath() {
  const char* env = std::getenv("HGRID_SIMD");
  if (env == nullptr || *env == '\0') return widestAvailable();
  const std::optional<SimdPath> path = parseSimdPath(env);
  if (!path)
    throw std::invalid_argument("HGRID_SIMD: unknown value '" + std::string(env) + "' (expected " + allNames() + ")");
  requireCpuHas(*path, "HGRID_SIMD=" + std::string(env));
  g_fromEnvironment = true;
  return *path;
}

}  // namespace

std::string_view simdPathName(SimdPath path) {
  switch (path) {
    case SimdPath::Scalar: return "scalar";
    case SimdPath::Sse2: return "sse2";
    case SimdPath::Avx2: return "avx2";
    case SimdPath::Avx512: return "avx512";
  }
  return "unknown";
}

int simdPathWidth(SimdPath path) {
  switch (path) {
    case SimdPath::Scalar: return 1;
    case SimdPath::Sse2: return 4;
    case SimdPath::Avx2: return 8;
    case SimdPath::Avx512: return 16;
  }
  return 1;
}

std::optional<SimdPath> parseSimdPath(std::string_view name) {
  for (SimdPath p : kAllSimdPaths)
    if (simdPathName(p) == name) return p;
  return std::nullopt;
}

bool cpuHasSimdPath(SimdPath path) {
#if defined(__x86_64__)
  // libgcc's check includes the operating system's support (XGETBV) for
  // the AVX and AVX-512 register state.
  switch (path) {
    case SimdPath::Scalar:
    case SimdPath::Sse2: return true;
    case SimdPath::Avx2: return __builtin_cpu_supports("avx2");
    case SimdPath::Avx512: return __builtin_cpu_supports("avx512f");
  }
  return false;
#else
  return path == SimdPath::Scalar;
#endif
}

std::vector<SimdPath> availableSimdPaths() {
  std::vector<SimdPath> paths;
  for (SimdPath p : kAllSimdPaths)
    if (cpuHasSimdPath(p)) paths.push_back(p);
  return paths;
}

SimdPath activeSimdPath() {
  int path = g_path.load(std::memory_order_acquire);
  if (path == kUnset) {
    const std::lock_guard lock(g_initMutex);
    path = g_path.load(std::memory_order_relaxed);
    if (path == kUnset) {
      path = int(initialPath());  // throws, leaving it unset, for a bad HGRID_SIMD
      g_path.store(path, std::memory_order_release);
    }
  }
  return SimdPath(path);
}

void setSimdPath(SimdPath path) {
  requireCpuHas(path, "SIMD path");
  const std::lock_guard lock(g_initMutex);
  g_fromEnvironment = false;
  g_path.store(int(path), std::memory_order_release);
}

std::string describeActiveSimdPath() {
  const SimdPath path = activeSimdPath();
  const int width = simdPathWidth(path);
  return std::string(simdPathName(path)) + " (" + std::to_string(width) + (width == 1 ? " lane, " : " lanes, ") +
         (g_fromEnvironment ? "forced by HGRID_SIMD" : path == widestAvailable() ? "widest on this CPU" : "set") +
         ")";
}

}  // namespace hgrid
