// A packet's rays as the kernels over rays read them (ray_lanes.h): the
// components of up to 64 rays for spheres, and their watertight shear
// constants for triangles, each array padded to a multiple of 16 rays.
// Plain data, apart from the kernels, so that a file compiled for a wider
// instruction set can include this before its `#pragma GCC target`.
#pragma once

#include <cstdint>

#include <glm/geometric.hpp>

#include "math/ray.h"

namespace hgrid {

// The components of up to 64 rays, and each ray's dot(d, d).
struct SpherePacketRays {
  static constexpr int kCapacity = 64;
  alignas(64) float ox[kCapacity];
  alignas(64) float oy[kCapacity];
  alignas(64) float oz[kCapacity];
  alignas(64) float dx[kCapacity];
  alignas(64) float dy[kCapacity];
  alignas(64) float dz[kCapacity];
  alignas(64) float a[kCapacity];

  void set(int i, const Ray& ray) {
    setComponents(i, ray);
    a[i] = glm::dot(ray.direction, ray.direction);
  }
  // The components alone; a[i] is then the caller's to set.
  void setComponents(int i, const Ray& ray) {
    ox[i] = ray.origin.x;
    oy[i] = ray.origin.y;
    oz[i] = ray.origin.z;
    dx[i] = ray.direction.x;
    dy[i] = ray.direction.y;
    dz[i] = ray.direction.z;
  }
};

// The shear constants of up to 64 rays, components by ray, in groups of
// four consecutive rays.
struct TrianglePacketRays {
  static constexpr int kCapacity = 64;
  static constexpr int kMixedAxes = -1;
  alignas(64) float o[3][kCapacity];  // the origin's kx, ky, kz components
  alignas(64) float sx[kCapacity];
  alignas(64) float sy[kCapacity];
  alignas(64) float sz[kCapacity];
  alignas(64) std::int8_t axis[3][kCapacity];  // kx, ky, kz
  // Per group of four: kx | ky << 2 | kz << 4 when its rays share them, else kMixedAxes.
  std::int8_t groupAxes[kCapacity / 4];

  void set(int i, const TraceRay& ray) {
    const WatertightShear& s = ray.shear;
    const int k[3] = {s.kx, s.ky, s.kz};
    for (int j = 0; j < 3; ++j) {
      o[j][i] = ray.ray.origin[k[j]];
      axis[j][i] = std::int8_t(k[j]);
    }
    sx[i] = s.sx;
    sy[i] = s.sy;
    sz[i] = s.sz;
  }
  // After set() of rays 0 .. count - 1: the rays up to a multiple of 16
  // padded with copies of the last (so padding never mixes a group), and
  // each group's axes.
  void finish(int count) {
    for (int i = count; i % 16 != 0; ++i) copy(i, count - 1);
    for (int g = 0; 4 * g < count; ++g) {
      const int code = axesCode(4 * g);
      bool same = true;
      for (int i = 4 * g + 1; i < 4 * g + 4; ++i) same = same && axesCode(i) == code;
      groupAxes[g] = std::int8_t(same ? code : kMixedAxes);
    }
  }
  // The axes the `width` rays from `first` share, or kMixedAxes.
  int axesOf(int first, int width) const {
    const int code = groupAxes[first / 4];
    for (int g = first / 4 + 1; g < (first + width) / 4; ++g)
      if (groupAxes[g] != code) return kMixedAxes;
    return code;
  }

 private:
  int axesCode(int i) const { return axis[0][i] | axis[1][i] << 2 | axis[2][i] << 4; }
  void copy(int to, int from) {
    for (int j = 0; j < 3; ++j) {
      o[j][to] = o[j][from];
      axis[j][to] = axis[j][from];
    }
    sx[to] = sx[from];
    sy[to] = sy[from];
    sz[to] = sz[from];
  }
};

}  // namespace hgrid
