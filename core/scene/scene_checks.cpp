#include "scene/scene_checks.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "geometry/input_check.h"

namespace hgrid {

namespace {

// A length the pinhole camera can divide by (glm::length overflows to
// infinity for components past about 1e19).
bool usableLength(float length) { return length > 0.0f && length <= std::numeric_limits<float>::max(); }

// The shortest text that reads back as the same float.
std::string show(float v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}
std::string show(int v) { return std::to_string(v); }

template <class Value>
[[noreturn]] void outside(std::string_view what, Value value, Value lo, Value hi, bool open = false) {
  throw std::invalid_argument(std::string(what) + " " + show(value) + " is outside " + (open ? "(" : "[") + show(lo) +
                              ", " + show(hi) + (open ? ")" : "]"));
}

}  // namespace

void checkCamera(const Camera& camera) {
  requireFinite(camera.from, "camera 'from'");
  requireFinite(camera.at, "camera 'at'");
  requireFinite(camera.up, "camera 'up'");
  requireFinite(camera.fovDegrees, "camera field of view");
  if (camera.from == camera.at) throw std::invalid_argument("camera 'from' and 'at' are the same point");
  const glm::vec3 view = camera.at - camera.from;
  const float distance = glm::length(view);
  if (!usableLength(distance))
    throw std::invalid_argument("camera 'from' and 'at' are too near or too far apart for a view direction");
  // The sine of the angle between up and the view, whatever their lengths.
  const float upLength = glm::length(camera.up);
  if (!usableLength(upLength) || !(glm::length(glm::cross(view / distance, camera.up / upLength)) > 1e-6f))
    throw std::invalid_argument("camera 'up' is zero or parallel to the view direction");
  if (!(camera.fovDegrees > kMinFovDegrees && camera.fovDegrees < kMaxFovDegrees))
    outside("camera field of view (degrees)", camera.fovDegrees, kMinFovDegrees, kMaxFovDegrees, true);
}

void checkMaterial(const Material& material) {
  const std::string label = "material '" + material.name + "' ";
  requireFinite(material.baseColor, label + "baseColor");
  requireFinite(material.ambient, label + "ambient");
  requireFinite(material.diffuse, label + "diffuse");
  requireFinite(material.specular, label + "specular");
  requireFinite(material.mirror, label + "mirror");
  requireFinite(material.emission, label + "emission");
  if (!(material.phongExponent >= 0.0f && material.phongExponent <= kMaxPhongExponent))
    outside(label + "phongExponent", material.phongExponent, 0.0f, kMaxPhongExponent);
}

void checkRotation(const glm::quat& rotation, std::string_view what) {
  requireFinite(glm::vec3(rotation.x, rotation.y, rotation.z), std::string(what) + " [x, y, z]");
  requireFinite(rotation.w, std::string(what) + " w");
  const float length = glm::length(rotation);
  if (!(std::fabs(length - 1.0f) <= kUnitQuaternionTolerance))
    throw std::invalid_argument(std::string(what) + " is not a unit quaternion [w, x, y, z] (length " + show(length) +
                                ")");
}

void checkAccelSettings(const AccelSettings& settings) {
  if (!(settings.resolution >= 0 && settings.resolution <= kMaxAccelResolution))
    outside("resolution", settings.resolution, 0, kMaxAccelResolution);
  if (!(settings.levels >= 0 && settings.levels <= kMaxAccelLevels))
    outside("levels", settings.levels, 0, kMaxAccelLevels);
  if (!isValidBranching(settings.branching))
    throw std::invalid_argument("branching must be 2 or 4, got " + std::to_string(settings.branching));
  if (!(settings.cellsPerAxis >= kMinCellsPerAxis && settings.cellsPerAxis <= kMaxCellsPerAxis))
    outside("cellsPerAxis", settings.cellsPerAxis, kMinCellsPerAxis, kMaxCellsPerAxis);
  if (!(settings.rebuildThreshold >= kMinRebuildThreshold && settings.rebuildThreshold <= kMaxRebuildThreshold))
    outside("rebuildThreshold", settings.rebuildThreshold, kMinRebuildThreshold, kMaxRebuildThreshold);
  switch (settings.embreeMode) {
    case EmbreeMode::Rebuild:
    case EmbreeMode::Refit:
    case EmbreeMode::Instanced: break;
    default: throw std::invalid_argument("unknown Embree mode " + std::to_string(int(settings.embreeMode)));
  }
  switch (settings.embreeBuild) {
    case EmbreeBuild::Dynamic:
    case EmbreeBuild::StaticMedium:
    case EmbreeBuild::StaticHigh: break;
    default: throw std::invalid_argument("unknown Embree build " + std::to_string(int(settings.embreeBuild)));
  }
  switch (settings.embreeRays) {
    case EmbreeRays::Single:
    case EmbreeRays::Stream: return;
  }
  throw std::invalid_argument("unknown Embree ray calls " + std::to_string(int(settings.embreeRays)));
}

void checkSceneSettings(const SceneSettings& settings) {
  switch (settings.accel) {
    case AccelKind::Brute:
    case AccelKind::Grid:
    case AccelKind::InteractiveGrid:
    case AccelKind::HierarchicalGrid:
    case AccelKind::Bvh:
    case AccelKind::Embree: return checkAccelSettings(settings.accelSettings);
  }
  throw std::invalid_argument("unknown structure " + std::to_string(int(settings.accel)));
}

}  // namespace hgrid
