#include "frame_image.h"

#include <algorithm>
#include <array>
#include <cstdint>

#include "io/image_io.h"

namespace hgrid::studio {

namespace {

// linearToSrgb8 sampled finely enough that every 8-bit output is reached:
// the curve's steepest part (near 0) needs about 1/3300 steps.
constexpr int kTableSize = 16384;

const std::array<std::uint8_t, kTableSize + 1>& srgbTable() {
  static const auto table = [] {
    std::array<std::uint8_t, kTableSize + 1> t{};
    for (int i = 0; i <= kTableSize; ++i) t[std::size_t(i)] = linearToSrgb8(float(i) / kTableSize);
    return t;
  }();
  return table;
}

std::uint8_t encode(float linear) {
  if (!(linear > 0.0f)) return 0;  // NaN too
  return srgbTable()[std::size_t(std::min(linear, 1.0f) * kTableSize + 0.5f)];
}

}  // namespace

QImage toQImage(const Image& image) {
  QImage out(image.width, image.height, QImage::Format_RGB32);
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<QRgb*>(out.scanLine(y));
    for (int x = 0; x < image.width; ++x) {
      const glm::vec3& p = image.at(x, y);
      row[x] = qRgb(encode(p.x), encode(p.y), encode(p.z));
    }
  }
  return out;
}

}  // namespace hgrid::studio
