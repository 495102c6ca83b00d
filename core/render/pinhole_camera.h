// The scene camera as a ray generator: a pinhole at `from` looking at `at`
// with a vertical field of view, image row 0 at the top. The same convention
// as accel/ray_families.h cameraRays(), so `hgrid check` fires the rays the
// renderer traces.
#pragma once

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "math/ray.h"
#include "scene/scene.h"

namespace hgrid {

class PinholeCamera {
 public:
  PinholeCamera(const Camera& camera, int width, int height)
      : m_from(camera.from), m_width(float(width)), m_height(float(height)) {
    m_forward = glm::normalize(camera.at - camera.from);
    m_right = glm::normalize(glm::cross(m_forward, camera.up));
    m_up = glm::cross(m_right, m_forward);
    m_halfHeight = std::tan(0.5f * camera.fovDegrees * std::numbers::pi_v<float> / 180.0f);
    m_halfWidth = m_halfHeight * m_width / m_height;
  }

  // The ray through image position (px, py), in pixels from the top-left
  // corner: (x + 0.5, y + 0.5) is the centre of pixel (x, y).
  Ray ray(float px, float py) const {
    const float u = (2.0f * px / m_width - 1.0f) * m_halfWidth;
    const float v = (1.0f - 2.0f * py / m_height) * m_halfHeight;
    return {m_from, glm::normalize(m_forward + u * m_right + v * m_up)};
  }

 private:
  glm::vec3 m_from, m_forward{}, m_right{}, m_up{};
  float m_width, m_height, m_halfWidth = 0.0f, m_halfHeight = 0.0f;
};

}  // namespace hgrid
