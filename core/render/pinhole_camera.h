// The scene camera as a ray generator: a pinhole at `from` looking at `at`
// with a vertical field of view, image row 0 at the top. The renderer and
// `hgrid check`'s camera rays (check/ray_families.h cameraRays()) both
// generate their rays here, so the check fires the rays the renderer traces.
#pragma once

#include <cmath>
#include <numbers>
#include <optional>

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

  // The inverse of ray(): where a world point lands in the image (pixels from
  // the top-left corner) and its depth along the view axis; none for a point
  // on or behind the eye's plane.
  struct Projected {
    float x = 0.0f, y = 0.0f, depth = 0.0f;
  };
  std::optional<Projected> project(const glm::vec3& world) const {
    const glm::vec3 d = world - m_from;
    const float depth = glm::dot(d, m_forward);
    if (!(depth > 0.0f)) return std::nullopt;
    const float u = glm::dot(d, m_right) / (depth * m_halfWidth);
    const float v = glm::dot(d, m_up) / (depth * m_halfHeight);
    return Projected{0.5f * (u + 1.0f) * m_width, 0.5f * (1.0f - v) * m_height, depth};
  }

  // The world distance one pixel spans in the plane parallel to the image at
  // `depth`: what a drag in that plane moves an object by per pixel.
  float worldPerPixel(float depth) const { return 2.0f * m_halfHeight * depth / m_height; }

  const glm::vec3& eye() const { return m_from; }
  const glm::vec3& forward() const { return m_forward; }
  const glm::vec3& right() const { return m_right; }
  const glm::vec3& up() const { return m_up; }

 private:
  glm::vec3 m_from, m_forward{}, m_right{}, m_up{};
  float m_width, m_height, m_halfWidth = 0.0f, m_halfHeight = 0.0f;
};

}  // namespace hgrid
