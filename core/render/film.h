// The accumulation buffer of progressive rendering: per pixel, the sum of
// the samples traced so far and their count. The mean is the pixel's
// estimate; the count is also the index of the pixel's next sample, which
// keeps the random sequence of a pixel independent of the tile order.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "render/image.h"

namespace hgrid {

class Film {
 public:
  Film() = default;
  Film(int width, int height) { resize(width, height); }

  void resize(int width, int height);
  void clear();  // every pixel back to zero samples

  int width() const { return m_width; }
  int height() const { return m_height; }
  std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(m_width) + std::size_t(x); }

  void add(std::size_t pixel, const glm::vec3& value) {
    m_sum[pixel] += value;
    ++m_count[pixel];
  }
  std::uint32_t samples(std::size_t pixel) const { return m_count[pixel]; }
  glm::vec3 mean(std::size_t pixel) const {
    return m_count[pixel] ? m_sum[pixel] / float(m_count[pixel]) : glm::vec3(0.0f);
  }

  Image resolve() const;  // the mean of every pixel
  void resolveInto(Image& out) const;  // the same into out, its storage reused

 private:
  int m_width = 0, m_height = 0;
  std::vector<glm::vec3> m_sum;
  std::vector<std::uint32_t> m_count;
};

}  // namespace hgrid
