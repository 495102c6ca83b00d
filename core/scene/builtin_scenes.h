// The shapes and default cameras of the built-in scenes, the two test scenes
// of the paper's section 5 (Reinhard, Smits, Hansen, EGWR 2000, Fig. 5):
//
// * `sphereflake` is Eric Haines' SPD "balls" database, reproduced exactly
//   from the parameters in ../shared/data/SOURCES.md: a root sphere of radius
//   0.5 at the origin growing along +Z; every sphere has 9 children of a third
//   of its radius that touch it, 6 on its equator and 3 at 54.7356° elevation,
//   in a frame whose +Z is the direction from its parent. `level` levels below
//   the root give sum_{n=0..level} 9^n spheres (level 4: 7,381), plus the
//   floor square at z = -0.5, corners (±12, ±12), as two triangles.
// * `triangles` is the paper's 200 triangles over a ground plane. The paper
//   counts the plane as one object ("200 out of 201 objects were animated"),
//   so the plane is ONE large triangle at z = 0 whose inscribed circle has
//   radius 12 about the origin (it covers the disc |xy| <= 12; vertices at
//   radius 24, azimuths 90°, 210°, 330°). The 200 triangles are scattered, with
//   a seed, over the box [-4, 4] x [-4, 4] x [0.8, 3.2]: each is a random
//   orientation of a roughly equilateral triangle of circumradius in
//   [0.25, 0.6], its corners jittered by up to 20% of that radius, so none
//   reaches down to the plane. So, as in
//   Fig. 5, a cloud of small triangles floats over a plane that is two orders
//   of magnitude larger: the size difference the hierarchical grid is for.
//
// Plain data only: scene objects, materials and lights arrive with the scene
// model; `hgrid check` and the tests need just the geometry and a camera.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "accel/scene_geometry.h"

namespace hgrid {

// Where a scene is looked at from: a pinhole with a vertical field of view.
struct CameraPose {
  glm::vec3 from{0.0f, -5.0f, 0.0f};
  glm::vec3 at{0.0f};
  glm::vec3 up{0.0f, 0.0f, 1.0f};
  float fovDegrees = 45.0f;
};

struct BuiltinScene {
  std::string name;  // e.g. "sphereflake:4", "triangles:1"
  std::vector<Shape> shapes;
  CameraPose camera;
};

inline constexpr int kMaxSphereflakeLevel = 6;  // 597,871 spheres
inline constexpr int kTrianglesSceneCount = 200;

// Spheres first (parent before its children, depth first), then the floor.
// Throws std::invalid_argument for a level outside [0, kMaxSphereflakeLevel].
BuiltinScene makeSphereflake(int level = 4);

// The ground plane first (object 0), then the 200 triangles. The same seed
// gives the same scene on every platform (no std distributions involved).
BuiltinScene makeTrianglesScene(std::uint64_t seed = 1);

// By name with an optional ":ARG": "sphereflake[:LEVEL]", "triangles[:SEED]".
// Throws std::invalid_argument naming the problem and the known scenes.
BuiltinScene makeBuiltinScene(std::string_view spec);

// "sphereflake[:LEVEL], triangles[:SEED]", for usage and error messages.
std::string builtinSceneList();

// Number of spheres of a sphereflake of the given level: sum_{n=0..level} 9^n.
std::size_t sphereflakeSphereCount(int level);

}  // namespace hgrid
