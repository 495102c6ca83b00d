// Float helpers for robust ray tracing: error bounds (pbrt's gamma), stepping
// to neighbouring floats, reciprocals that stay finite for 0, -0 and
// denormals, and the ulp-based ray origin offset of Ray Tracing Gems ch. 6.
// These are what keep the grids' 3D-DDA and the slab tests conservative.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/vec3.hpp>

namespace hgrid {

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
inline constexpr float kMachineEpsilon = std::numeric_limits<float>::epsilon() * 0.5f;

// Bound on the relative error of n chained float operations (pbrt 3.9.1).
constexpr float gamma(int n) {
  return (float(n) * kMachineEpsilon) / (1.0f - float(n) * kMachineEpsilon);
}

inline float nextFloatUp(float v) {
  if (std::isinf(v) && v > 0.0f) return v;
  if (v == -0.0f) v = 0.0f;
  auto bits = std::bit_cast<std::uint32_t>(v);
  bits = v >= 0.0f ? bits + 1 : bits - 1;
  return std::bit_cast<float>(bits);
}

inline float nextFloatDown(float v) {
  if (std::isinf(v) && v < 0.0f) return v;
  if (v == 0.0f) v = -0.0f;
  auto bits = std::bit_cast<std::uint32_t>(v);
  bits = v > 0.0f ? bits - 1 : bits + 1;
  return std::bit_cast<float>(bits);
}

// 1/x, but finite: a zero, negative zero or denormal component becomes
// +-FLT_MAX, keeping its sign, so slab products never turn into 0 * inf = NaN.
inline float safeReciprocal(float x) {
  if (std::fabs(x) <= 1.0f / std::numeric_limits<float>::max()) return std::copysign(std::numeric_limits<float>::max(), x);
  return 1.0f / x;
}

// A direction component so small that crossing any cell along it takes more
// than FLT_MAX in t: traversal never steps along such an axis.
inline bool isNegligibleDirection(float x) {
  return std::fabs(x) <= 1.0f / std::numeric_limits<float>::max();
}

inline glm::vec3 safeReciprocal(const glm::vec3& v) {
  return {safeReciprocal(v.x), safeReciprocal(v.y), safeReciprocal(v.z)};
}

inline bool isFinite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Ray Tracing Gems ch. 6 ("A Fast and Robust Method for Avoiding
// Self-Intersection"): move p off a surface along its geometric normal n by a
// number of ulps that scales with |p|, with a fixed offset near the origin.
inline glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& n) {
  constexpr float kOrigin = 1.0f / 32.0f;
  constexpr float kFloatScale = 1.0f / 65536.0f;
  constexpr float kIntScale = 256.0f;
  glm::vec3 out;
  for (int a = 0; a < 3; ++a) {
    const int ulps = int(kIntScale * n[a]);
    const auto bits = std::bit_cast<std::int32_t>(p[a]);
    const float stepped = std::bit_cast<float>(bits + (p[a] < 0.0f ? -ulps : ulps));
    out[a] = std::fabs(p[a]) < kOrigin ? p[a] + kFloatScale * n[a] : stepped;
  }
  return out;
}

}  // namespace hgrid
