#include "camera_navigation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace hgrid::studio {

namespace {
constexpr float kDollyPerStep = 0.85f;  // distance kept per wheel step
constexpr float kMinDistance = 1e-4f;
constexpr float kPoleMargin = 0.02f;  // radians kept from the up vector
}  // namespace

Camera orbit(const Camera& camera, float yaw, float pitch) {
  const glm::vec3 up = glm::normalize(camera.up);
  glm::vec3 offset = camera.from - camera.at;
  const float distance = glm::length(offset);
  // The angle between the view offset and up, kept inside (margin, pi - margin).
  const float polar = std::acos(std::clamp(glm::dot(offset / distance, up), -1.0f, 1.0f));
  const float newPolar = std::clamp(polar - pitch, kPoleMargin, std::numbers::pi_v<float> - kPoleMargin);
  const glm::vec3 right = glm::normalize(glm::cross(camera.at - camera.from, up));
  offset = glm::angleAxis(polar - newPolar, right) * offset;
  offset = glm::angleAxis(-yaw, up) * offset;
  Camera moved = camera;
  moved.from = camera.at + offset;
  return moved;
}

Camera pan(const Camera& camera, float dx, float dy, int height) {
  const glm::vec3 forward = camera.at - camera.from;
  const float distance = glm::length(forward);
  const glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
  const glm::vec3 up = glm::cross(right, forward / distance);
  const float perPixel =
      2.0f * distance * std::tan(0.5f * camera.fovDegrees * std::numbers::pi_v<float> / 180.0f) / float(height);
  const glm::vec3 shift = (-dx * right + dy * up) * perPixel;
  Camera moved = camera;
  moved.from += shift;
  moved.at += shift;
  return moved;
}

Camera dolly(const Camera& camera, float steps) {
  const glm::vec3 offset = camera.from - camera.at;
  const float distance = std::max(glm::length(offset) * std::pow(kDollyPerStep, steps), kMinDistance);
  Camera moved = camera;
  moved.from = camera.at + glm::normalize(offset) * distance;
  return moved;
}

Camera frameBox(const Camera& camera, const Aabb& box) {
  if (box.isEmpty()) return camera;
  const glm::vec3 centre = box.center();
  const float radius = std::max(0.5f * glm::length(box.extent()), kMinDistance);
  const float halfFov = 0.5f * camera.fovDegrees * std::numbers::pi_v<float> / 180.0f;
  const float distance = radius / std::sin(halfFov);
  Camera framed = camera;
  framed.at = centre;
  framed.from = centre + glm::normalize(camera.from - camera.at) * distance;
  return framed;
}

}  // namespace hgrid::studio
