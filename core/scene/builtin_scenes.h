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
// * `sphereflake-animated[:MOVING]` is the animated sphereflake of section 5
//   (Fig. 5 and 6: "9 or 81 spheres moving"): the level-4 sphereflake with a
//   MotionPath for each of its 9 level-1 spheres (the root's children, radius
//   1/6) or its 81 level-2 spheres (radius 1/18). Each oscillates along its
//   offset from its parent with an amplitude of its own diameter, so at
//   opposite swings it is clear of where it was and changes grid cells; the
//   frequency of moving sphere k is 0.35 + 0.3 frac(k phi) Hz (phi the golden
//   ratio, so neighbours differ), and odd k swing inward first. Nothing else
//   moves; the spheres below a moving one stay where they are.
// * `triangles-animated[:SEED]` is the triangles scene with a MotionPath for
//   each of its 200 triangles, the ground plane still ("200 out of 201
//   objects were animated"): an oscillation along a random direction, of
//   amplitude in [0.75, 1] (more than any triangle's circumradius, 0.72) and
//   frequency in [0.25, 0.5] Hz, both drawn from the seed. Where a direction
//   would swing a triangle down to within kAnimatedClearance of the plane its
//   vertical part is cut to fit and the horizontal part grows to keep the
//   amplitude.
//   Every motion of both scenes has phase 0 and base = the object's
//   translation: positionAt(0) is then base + 0 exactly (sin(0) = 0), where a
//   base of translation - amplitude sin(phase) would round in float. So the
//   motions start together at t = 0 and drift apart by their frequencies.
// * `cornell` is the Cornell box from the published measurements
//   (http://www.graphics.cornell.edu/online/box/data.html, in millimetres):
//   white floor, ceiling and back wall, red left and green right wall, the
//   short and the tall block, the ceiling light as an area light plus an
//   emissive quad, and the published camera.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace hgrid {

inline constexpr int kMaxSphereflakeLevel = 6;  // 597,871 spheres
inline constexpr int kTrianglesSceneCount = 200;
inline constexpr float kExpandingSpeed = 1.0f;  // scene units per second
inline constexpr float kAnimatedClearance = 0.05f;  // triangles-animated: lowest swing over z = 0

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

// makeSphereflakeScene(4) with one MotionPath per moving sphere, in sphere
// order: the 9 level-1 or the 81 level-2 spheres. Throws
// std::invalid_argument for any other `moving`.
Scene makeAnimatedSphereflakeScene(int moving = 81);

// makeTrianglesScene(seed) with one MotionPath per triangle (objects 1..200),
// in object order; the ground plane does not move and no triangle reaches
// below z = kAnimatedClearance.
Scene makeAnimatedTrianglesScene(std::uint64_t seed = 1);

Scene makeCornellScene();

// A built-in scene's name and the name of the argument it takes after a
// colon ("LEVEL", "SEED", "MOVING"), empty when it takes none.
struct BuiltinSceneName {
  std::string_view name;
  std::string_view argument;
};

// Every built-in scene, the one list of them: sphereflake[:LEVEL] (default
// 4), triangles[:SEED], triangles-expanding[:SEED] and
// triangles-animated[:SEED] (default seed 1), sphereflake-animated[:MOVING]
// (9 or 81, default 81), cornell.
const std::vector<BuiltinSceneName>& builtinSceneNames();

// By name with an optional ":ARG", as builtinSceneNames() lists them. Throws
// std::invalid_argument naming the problem and the known scenes.
Scene makeBuiltinScene(std::string_view spec);

// "sphereflake[:LEVEL], triangles[:SEED], ...", for usage and error messages.
std::string builtinSceneList();

// The specs a menu offers, in the order of builtinSceneNames(): each scene
// with its default argument, and after the sphereflake its level 3 (820
// spheres, quick to build and render).
std::vector<std::string> builtinSceneSpecs();

// Number of spheres of a sphereflake of the given level: sum_{n=0..level} 9^n.
std::size_t sphereflakeSphereCount(int level);

// The Phong exponent n whose highlight cos^n(angle) falls to one half at the
// given half-angle: n = ln(1/2) / ln(cos(halfAngle)). SPD gives highlights as
// such a half-angle (37° for the sphereflake, n = 3.08).
float phongExponentFromHalfAngle(float halfAngleDegrees);

}  // namespace hgrid
