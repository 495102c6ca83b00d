// Float helpers for robust ray tracing: error bounds (pbrt's gamma), stepping
// to neighbouring floats, reciprocals that stay finite for 0, -0 and
// denormals, and the ulp-based ray origin offset of Ray Tracing Gems ch. 6.
// These are what keep the grids' 3D-DDA and the slab tests conservative.
#pragma once

#include <algorithm>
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

// A direction component so small (0, -0, denormal, or up to 1 / FLT_MAX)
// that its reciprocal overflows float: the float slab tests cannot compute
// its planes' t and test the origin against the slab widened by the ray's
// reach instead (negligibleDirectionReach), and the grids' packet walk
// leaves such a ray to the single-ray walk, which steps in double.
inline bool isNegligibleDirection(float x) {
  return std::fabs(x) <= 1.0f / std::numeric_limits<float>::max();
}

// How far along its axis a ray with a negligible component x moves while
// |t| <= tSpan: |x| min(tSpan, FLT_MAX), as no hit is farther than the
// largest float (0 for a component of 0, infinite span or not). A slab test
// keeps the ray when the origin is within this reach of the slab: the ray
// reaches a plane at distance D exactly when D <= that product, and
// rounding is monotone, so comparing the rounded D with the rounded product
// never drops a slab the ray reaches, even when both are denormal (a ray
// started a few denormals off a plane it moves towards).
inline float negligibleDirectionReach(float x, float tSpan) {
  return std::fabs(x) * std::min(tSpan, std::numeric_limits<float>::max());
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
