// The colour ramp of the `cost` render mode, a heat map of how much work the
// primary ray of each pixel cost (cells visited + objects tested). The ramp
// runs black -> blue -> cyan -> green -> yellow -> red -> white at t = 0,
// 0.2, 0.4, 0.6, 0.8, 0.9, 1, linear in between and clamped outside, so an
// empty region is black and the hottest pixels stand out in white. The
// renderer maps a cost c to t = c / scale, scale being a fixed number the
// user chose or, by default, the largest cost in the image.
#pragma once

#include <algorithm>
#include <array>

#include <glm/vec3.hpp>

namespace hgrid {

inline glm::vec3 heatRamp(float t) {
  struct Stop {
    float t;
    glm::vec3 colour;
  };
  static constexpr std::array<Stop, 7> kStops{{{0.0f, {0.0f, 0.0f, 0.0f}},
                                               {0.2f, {0.0f, 0.0f, 1.0f}},
                                               {0.4f, {0.0f, 1.0f, 1.0f}},
                                               {0.6f, {0.0f, 1.0f, 0.0f}},
                                               {0.8f, {1.0f, 1.0f, 0.0f}},
                                               {0.9f, {1.0f, 0.0f, 0.0f}},
                                               {1.0f, {1.0f, 1.0f, 1.0f}}}};
  if (!(t > 0.0f)) return kStops.front().colour;  // NaN too
  t = std::min(t, 1.0f);
  std::size_t i = 1;
  while (kStops[i].t < t) ++i;
  const Stop& a = kStops[i - 1];
  const Stop& b = kStops[i];
  const float f = (t - a.t) / (b.t - a.t);
  return a.colour + f * (b.colour - a.colour);
}

}  // namespace hgrid
