// The built-in scenes as full scene models (objects, materials, lights,
// camera, background, settings): the two test scenes of the paper's section 5
// (Reinhard, Smits, Hansen, EGWR 2000, Fig. 5), its expanding variant, and the
// Cornell box. `hgrid check` uses their geometry through buildGeometry(), the
// renderer and the studio the whole scene; there is no second generator.
//
// * `sphereflake` is Eric Haines' SPD "balls" database, reproduced exactly
//   from the parameters in ../shared/data/SOURCES.md: a root sphere of radius
//   0.5 at the origin growing along +Z; every sphere has 9 children of a third
//   of its radius that touch it, 6 on its equator and 3 at 54.7356° elevation,
//   in a frame whose +Z is the direction from its parent. `level` levels below
//   the root give sum_{n=0..level} 9^n spheres (level 4: 7,381), plus the
//   floor square at z = -0.5, corners (±12, ±12), as two triangles. SPD's
//   camera, three unattenuated point lights of intensity 1/sqrt(3), its two
//   materials and its sky blue background come with it.
// * `triangles` is the paper's 200 triangles over a ground plane. The paper
//   counts the plane as one object ("200 out of 201 objects were animated"),
//   so the plane is ONE large triangle at z = 0 whose inscribed circle has
//   radius 12 about the origin (vertices at radius 24, azimuths 90°, 210°,
//   330°). The 200 triangles are scattered, with a seed, over the box
//   [-4, 4] x [-4, 4] x [0.8, 3.2]: each a random orientation of a roughly
//   equilateral triangle of circumradius in [0.25, 0.6], its corners jittered
//   by up to 20% of that radius, so none reaches down to the plane. So, as in
//   Fig. 5, a cloud of small triangles floats over a plane two orders of
//   magnitude larger: the size difference the hierarchical grid is for.
// * `triangles-expanding` is the same cloud with a motion path per triangle
//   carrying it away from the centre of the ground plane (the origin) at
//   kExpandingSpeed, for the frame-rate-over-time experiment of Fig. 4
//   (right). As the paper's footnote 2 says, its ground plane is reduced in
//   size (inradius 6 instead of 12, still covering the cloud's footprint) so
//   that the logical box outgrows twice the physical one, and the rebuild
//   happens, after fewer frames.
// * `cornell` is the Cornell box from the published measurements
//   (http://www.graphics.cornell.edu/online/box/data.html, in millimetres):
//   white floor, ceiling and back wall, red left and green right wall, the
//   short and the tall block, the ceiling light as an area light plus an
//   emissive quad, and the published camera.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "scene/scene.h"

namespace hgrid {

inline constexpr int kMaxSphereflakeLevel = 6;  // 597,871 spheres
inline constexpr int kTrianglesSceneCount = 200;
inline constexpr float kExpandingSpeed = 1.0f;  // scene units per second

// Spheres first (parent before its children, depth first), then the two floor
// triangles. Throws std::invalid_argument for a level outside
// [0, kMaxSphereflakeLevel].
Scene makeSphereflakeScene(int level = 4);

// The ground plane first (object 0), then the 200 triangles, each with its
// centroid as its translation (the point it moves and turns about). The same
// seed gives the same scene on every platform (no std distributions).
Scene makeTrianglesScene(std::uint64_t seed = 1);

// makeTrianglesScene's triangles over the smaller ground plane, with one
// MotionPath per triangle: base = its translation, velocity = kExpandingSpeed
// along the unit vector from the origin to it. The plane does not move.
Scene makeExpandingTrianglesScene(std::uint64_t seed = 1);

Scene makeCornellScene();

// By name with an optional ":ARG": "sphereflake[:LEVEL]", "triangles[:SEED]",
// "triangles-expanding[:SEED]", "cornell". Throws std::invalid_argument naming
// the problem and the known scenes.
Scene makeBuiltinScene(std::string_view spec);

// "sphereflake[:LEVEL], triangles[:SEED], ...", for usage and error messages.
std::string builtinSceneList();

// Number of spheres of a sphereflake of the given level: sum_{n=0..level} 9^n.
std::size_t sphereflakeSphereCount(int level);

// The Phong exponent n whose highlight cos^n(angle) falls to one half at the
// given half-angle: n = ln(1/2) / ln(cos(halfAngle)). SPD gives highlights as
// such a half-angle (37° for the sphereflake, n = 3.08).
float phongExponentFromHalfAngle(float halfAngleDegrees);

}  // namespace hgrid
