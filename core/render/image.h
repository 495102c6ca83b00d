// A linear floating-point RGB image, row-major with row 0 at the top: what
// the renderer produces and what image_io writes (PNG, PFM) and reads (PFM).
#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

namespace hgrid {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> pixels;  // width * height

  Image() = default;
  Image(int w, int h, glm::vec3 fill = glm::vec3(0.0f))
      : width(w), height(h), pixels(std::size_t(w) * std::size_t(h), fill) {}

  glm::vec3& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const glm::vec3& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

}  // namespace hgrid
