#include "render/film.h"

#include <algorithm>

namespace hgrid {

void Film::resize(int width, int height) {
  m_width = width;
  m_height = height;
  m_sum.assign(std::size_t(width) * std::size_t(height), glm::vec3(0.0f));
  m_count.assign(m_sum.size(), 0);
}

void Film::clear() {
  std::fill(m_sum.begin(), m_sum.end(), glm::vec3(0.0f));
  std::fill(m_count.begin(), m_count.end(), 0u);
}

Image Film::resolve() const {
  Image image;
  resolveInto(image);
  return image;
}

void Film::resolveInto(Image& out) const {
  out.width = m_width;
  out.height = m_height;
  out.pixels.resize(m_sum.size());
  for (std::size_t i = 0; i < m_sum.size(); ++i) out.pixels[i] = mean(i);
}

}  // namespace hgrid
