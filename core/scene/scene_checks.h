// The rules a scene's values keep, in one place: the project loader
// (io/project_file.cpp) and every edit (scene_edit.h) check by these, so a
// scene that can be edited can be saved and loaded again, and the worker
// never renders a value the document refused. Each check throws
// std::invalid_argument (InvalidGeometry for a non-finite value) with a
// message naming the field; the loader puts the JSON path in front.
#pragma once

#include <string_view>

#include <glm/gtc/quaternion.hpp>

#include "scene/scene.h"

namespace hgrid {

// Field of view in degrees: inside (kMinFovDegrees, kMaxFovDegrees), both excluded.
inline constexpr float kMinFovDegrees = 0.0f;
inline constexpr float kMaxFovDegrees = 180.0f;
inline constexpr float kMaxPhongExponent = 1e6f;      // in [0, this]
inline constexpr float kUnitQuaternionTolerance = 1e-3f;  // |length - 1| of a rotation
inline constexpr int kMaxAccelResolution = 65536;     // in [0 (automatic), this]
inline constexpr int kMaxAccelLevels = 32;            // in [0 (from the resolution), this]
inline constexpr float kMinRebuildThreshold = 1.0f;   // in [this, kMaxRebuildThreshold]
inline constexpr float kMaxRebuildThreshold = 1e6f;
inline constexpr bool isValidBranching(int branching) { return branching == 2 || branching == 4; }
inline constexpr int kMinCellsPerAxis = 2;            // hgrid homing: [this (the paper's rule), kMaxCellsPerAxis]
inline constexpr int kMaxCellsPerAxis = 4;

// A camera an image can be made with: finite, the eye away from its target,
// up neither zero nor along the view, the field of view inside (0, 180).
void checkCamera(const Camera& camera);
// Finite parameters, the Phong exponent in [0, kMaxPhongExponent].
void checkMaterial(const Material& material);
// Finite and of unit length (within kUnitQuaternionTolerance); `what` names it.
void checkRotation(const glm::quat& rotation, std::string_view what);
// Resolution, levels, branching and rebuild threshold in their ranges, a
// known Embree mode.
void checkAccelSettings(const AccelSettings& settings);
// A known structure and checkAccelSettings.
void checkSceneSettings(const SceneSettings& settings);

}  // namespace hgrid
