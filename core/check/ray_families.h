// The rays `hgrid check` and the tests fire: random rays, camera rays, and the
// hard-case families that break naive traversal (rays in grid planes, through
// voxel edges and corners, zero / negative-zero / denormal direction
// components, origins on cell boundaries and inside objects, rays at shared
// triangle edges and vertices, grazing rays at spheres). The grid planes are
// the dyadic subdivisions of the scene bounds, which is where the grids put
// their cell boundaries.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "accel/scene_geometry.h"
#include "math/aabb.h"
#include "math/ray.h"
#include "scene/scene.h"

namespace hgrid {

// Half aimed at points inside the bounds, half in random directions, with
// origins in and around the bounds.
std::vector<Ray> randomRays(const Aabb& sceneBounds, std::size_t count, std::uint64_t seed);

// One primary ray per pixel centre of the camera, row by row from the top
// left: the rays the renderer traces (render/pinhole_camera.h).
std::vector<Ray> cameraRays(const Camera& camera, int width, int height);

// Every hard-case family, deterministic for a seed; a few thousand rays.
std::vector<Ray> hardCaseRays(const SceneGeometry& geometry, std::uint64_t seed);

}  // namespace hgrid
