#include "scene/builtin_scenes.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "scene/scene_shapes.h"

namespace hgrid {

namespace {

constexpr double kPi = std::numbers::pi;

double radians(double degrees) { return degrees * kPi / 180.0; }

// The 9 child directions in the parent's frame (local +Z = growth direction),
// from SOURCES.md: 6 on the equator every 60° from 15°, and 3 at elevation
// asin(sqrt(2/3)) = 54.7356° at azimuths 45°, 165°, 285°. Computed, not typed
// in, so they carry full double precision.
std::array<glm::dvec3, 9> sphereflakeChildDirections() {
  std::array<glm::dvec3, 9> dirs;
  for (int k = 0; k < 6; ++k) {
    const double a = radians(15.0 + 60.0 * k);
    dirs[k] = {std::cos(a), std::sin(a), 0.0};
  }
  const double z = std::sqrt(2.0 / 3.0), h = std::sqrt(1.0 / 3.0);
  for (int k = 0; k < 3; ++k) {
    const double a = radians(45.0 + 120.0 * k);
    dirs[6 + k] = {h * std::cos(a), h * std::sin(a), z};
  }
  return dirs;
}

// Rotate v by the rotation that takes +Z onto the unit vector dir, the way
// SPD's balls.c does: about Z x dir by acos(Z . dir), identity when dir is
// (nearly) +Z and a half turn about Y when it is (nearly) -Z.
glm::dvec3 rotateFromZ(const glm::dvec3& dir, const glm::dvec3& v) {
  if (dir.z >= 0.9999) return v;
  if (dir.z <= -0.9999) return {-v.x, v.y, -v.z};
  const glm::dvec3 axis = glm::normalize(glm::dvec3(-dir.y, dir.x, 0.0));  // Z x dir
  const double c = dir.z, s = std::sqrt(1.0 - c * c);
  // Rodrigues' formula.
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0 - c);
}

// Appends the sphere and, depth first, its descendants: a sphere object is
// radius 1 at its translation, scaled uniformly by its radius.
void growSphereflake(const glm::dvec3& center, double radius, const glm::dvec3& dir, int levelsLeft,
                     const std::array<glm::dvec3, 9>& childDirs, std::uint32_t material, Scene& scene) {
  SceneObject sphere;
  sphere.name = "sphere " + std::to_string(scene.objects.size());
  sphere.kind = ShapeKind::Sphere;
  sphere.transform.translation = glm::vec3(center);
  sphere.transform.scale = glm::vec3(float(radius));
  sphere.material = material;
  scene.add(std::move(sphere));
  if (levelsLeft == 0) return;
  // Each child touches its parent: centre distance r_p + r_p / 3.
  const double childDistance = radius * (1.0 + 1.0 / 3.0);
  for (const glm::dvec3& local : childDirs) {
    const glm::dvec3 world = rotateFromZ(dir, local);
    growSphereflake(center + world * childDistance, radius / 3.0, world, levelsLeft - 1, childDirs, material, scene);
  }
}

// A triangle object whose local vertices are relative to `origin`, its
// translation: the point an editor moves, turns and scales it about. With
// origin 0 the vertices are stored, and come out of buildGeometry, exactly.
SceneObject triangleObject(std::string name, const std::array<glm::vec3, 3>& world, std::uint32_t material,
                           const glm::vec3& origin = glm::vec3(0.0f)) {
  SceneObject o;
  o.name = std::move(name);
  o.kind = ShapeKind::Triangle;
  o.transform.translation = origin;
  for (int k = 0; k < 3; ++k) o.vertices[k] = world[k] - origin;
  o.material = material;
  return o;
}

// The quad a, b, c, d (in order around it) as the triangles abc and acd.
void addQuad(Scene& scene, const std::string& name, const std::array<glm::vec3, 4>& q, std::uint32_t material) {
  scene.add(triangleObject(name + " 0", {q[0], q[1], q[2]}, material));
  scene.add(triangleObject(name + " 1", {q[0], q[2], q[3]}, material));
}

Material makeMaterial(std::string name, const glm::vec3& color, float ambient, float diffuse) {
  Material m;
  m.name = std::move(name);
  m.baseColor = color;
  m.ambient = ambient;
  m.diffuse = diffuse;
  return m;
}

// A portable uniform [0, 1) from the top 53 bits: std distributions differ
// between standard libraries, and the scene must not.
class UnitRandom {
 public:
  explicit UnitRandom(std::uint64_t seed) : m_engine(seed) {}
  double operator()() { return double(m_engine() >> 11) * 0x1.0p-53; }
  double operator()(double lo, double hi) { return lo + (hi - lo) * (*this)(); }

 private:
  std::mt19937_64 m_engine;
};

struct RandomTriangle {
  std::array<glm::vec3, 3> corners;
  glm::vec3 centroid;
};

// A uniformly distributed unit vector: z uniform in [-1, 1], then an azimuth.
glm::dvec3 randomUnitVector(UnitRandom& rnd) {
  const double z = rnd(-1.0, 1.0), phi = rnd(0.0, 2.0 * kPi), r = std::sqrt(1.0 - z * z);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

RandomTriangle randomTriangle(UnitRandom& rnd) {
  const glm::dvec3 centroid{rnd(-4.0, 4.0), rnd(-4.0, 4.0), rnd(0.8, 3.2)};
  const double radius = rnd(0.25, 0.6);
  // A uniformly distributed normal, then an orthonormal basis of its plane.
  const glm::dvec3 normal = randomUnitVector(rnd);
  const glm::dvec3 helper = std::fabs(normal.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(normal, helper));
  const glm::dvec3 e2 = glm::cross(normal, e1);
  // Equilateral corners at a random spin, each jittered in the plane.
  const double spin = rnd(0.0, 2.0 * kPi);
  std::array<glm::vec3, 3> v;
  for (int k = 0; k < 3; ++k) {
    const double a = spin + 2.0 * kPi * k / 3.0;
    const double r = radius * rnd(0.8, 1.2), da = rnd(-0.2, 0.2);
    v[k] = glm::vec3(centroid + r * (std::cos(a + da) * e1 + std::sin(a + da) * e2));
  }
  return {v, glm::vec3(centroid)};
}

[[noreturn]] void badSpec(std::string_view spec, std::string_view why) {
  throw std::invalid_argument("builtin scene '" + std::string(spec) + "': " + std::string(why) +
                              " (known: " + builtinSceneList() + ")");
}

template <typename Int>
Int parseArgument(std::string_view spec, std::string_view arg) {
  Int value{};
  const auto [end, err] = std::from_chars(arg.data(), arg.data() + arg.size(), value);
  if (err != std::errc() || end != arg.data() + arg.size() || arg.empty())
    badSpec(spec, std::string("'").append(arg).append("' is not a non-negative integer"));
  return value;
}

}  // namespace

std::size_t sphereflakeSphereCount(int level) {
  std::size_t count = 0, power = 1;
  for (int n = 0; n <= level; ++n, power *= 9) count += power;
  return count;
}

float phongExponentFromHalfAngle(float halfAngleDegrees) {
  return float(std::log(0.5) / std::log(std::cos(radians(halfAngleDegrees))));
}

Scene makeSphereflakeScene(int level) {
  if (level < 0 || level > kMaxSphereflakeLevel)
    throw std::invalid_argument("sphereflake level " + std::to_string(level) + " is outside [0, " +
                                std::to_string(kMaxSphereflakeLevel) + "]");
  Scene scene;
  scene.name = "sphereflake:" + std::to_string(level);
  // SPD balls.c: the floor is matte; the spheres are half diffuse, half mirror,
  // with a highlight of strength 0.5 and half-angle 37°.
  Material floor = makeMaterial("spd floor", {1.0f, 0.75f, 0.33f}, 0.2f, 0.8f);
  Material ball = makeMaterial("spd sphere", {1.0f, 0.9f, 0.7f}, 0.0f, 0.5f);
  ball.specular = 0.5f;
  ball.mirror = 0.5f;
  ball.phongExponent = phongExponentFromHalfAngle(37.0f);
  scene.materials = {floor, ball};
  scene.objects.reserve(sphereflakeSphereCount(level) + 2);
  growSphereflake(glm::dvec3(0.0), 0.5, glm::dvec3(0, 0, 1), level, sphereflakeChildDirections(), 1, scene);
  // The floor square at z = -0.5 (the root's lowest point), split on a diagonal.
  addQuad(scene, "floor", {{{-12, -12, -0.5f}, {12, -12, -0.5f}, {12, 12, -0.5f}, {-12, 12, -0.5f}}}, 0);
  // Three lights of intensity 1/sqrt(3) each, unattenuated as in NFF.
  const float intensity = float(1.0 / std::sqrt(3.0));
  for (const glm::vec3& p : {glm::vec3(4, 3, 2), glm::vec3(1, -4, 4), glm::vec3(-3, 1, 5)})
    scene.pointLights.push_back({p, glm::vec3(intensity), false});
  scene.camera = {{2.1f, 1.3f, 1.7f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 45.0f};
  scene.background = {0.078f, 0.361f, 0.753f};
  scene.settings.accel = AccelKind::HierarchicalGrid;
  return scene;
}

namespace {

// The triangles scene over a ground triangle of the given inradius; the
// cloud does not depend on it, so both variants share their triangles.
Scene trianglesOverGround(std::uint64_t seed, double groundInradius) {
  Scene scene;
  scene.materials = {makeMaterial("ground", {0.75f, 0.75f, 0.72f}, 0.1f, 0.8f),
                     makeMaterial("triangle", {0.85f, 0.35f, 0.2f}, 0.1f, 0.7f)};
  scene.materials[1].specular = 0.3f;
  scene.materials[1].phongExponent = 32.0f;
  scene.objects.reserve(kTrianglesSceneCount + 1);
  // The ground plane: one equilateral triangle about the origin (circumradius
  // is twice the inradius).
  std::array<glm::vec3, 3> ground;
  for (int k = 0; k < 3; ++k) {
    const double a = radians(90.0 + 120.0 * k);
    ground[k] = glm::vec3(float(2.0 * groundInradius * std::cos(a)), float(2.0 * groundInradius * std::sin(a)), 0.0f);
  }
  scene.add(triangleObject("ground", ground, 0));
  UnitRandom rnd(seed);
  for (int i = 0; i < kTrianglesSceneCount; ++i) {
    const RandomTriangle t = randomTriangle(rnd);
    scene.add(triangleObject("triangle " + std::to_string(i), t.corners, 1, t.centroid));
  }
  // A key light high over one corner, a dimmer fill from the other side.
  scene.pointLights = {{{6.0f, -4.0f, 12.0f}, glm::vec3(160.0f), true}, {{-8.0f, 6.0f, 8.0f}, glm::vec3(50.0f), true}};
  scene.camera = {{7.0f, -9.0f, 5.5f}, {0.0f, 0.0f, 1.2f}, {0.0f, 0.0f, 1.0f}, 45.0f};
  scene.background = {0.25f, 0.3f, 0.4f};
  scene.settings.accel = AccelKind::HierarchicalGrid;
  return scene;
}

}  // namespace

Scene makeTrianglesScene(std::uint64_t seed) {
  Scene scene = trianglesOverGround(seed, 12.0);
  scene.name = "triangles:" + std::to_string(seed);
  return scene;
}

Scene makeExpandingTrianglesScene(std::uint64_t seed) {
  Scene scene = trianglesOverGround(seed, 6.0);
  scene.name = "triangles-expanding:" + std::to_string(seed);
  // Away from the origin, the centre of the ground plane under the cloud:
  // every direction points up and out, so no triangle passes through the plane.
  for (const SceneObject& o : scene.objects) {
    if (o.name == "ground") continue;
    MotionPath path;
    path.object = o.id;
    path.base = o.transform.translation;
    path.velocity = kExpandingSpeed * glm::normalize(o.transform.translation);
    scene.motions.push_back(path);
  }
  return scene;
}

namespace {

// An oscillation about the object's translation with phase 0: positionAt(0)
// is the translation exactly, as sin(0) = 0 (see the header).
MotionPath oscillation(const SceneObject& object, const glm::dvec3& amplitude, double frequency) {
  MotionPath path;
  path.object = object.id;
  path.base = object.transform.translation;
  path.amplitude = glm::vec3(amplitude);
  path.frequency = float(frequency);
  return path;
}

// The (parent, sphere) object indices of every sphere `depth` levels below
// the root of a sphereflake of the given level, in sphere order: the depth
// first order puts child k of sphere s at s + 1 + k * (its subtree's size).
std::vector<std::array<std::size_t, 2>> sphereflakeNodesAtDepth(int level, int depth) {
  std::vector<std::array<std::size_t, 2>> nodes{{0, 0}};
  for (int d = 0; d < depth; ++d) {
    const std::size_t subtree = sphereflakeSphereCount(level - d - 1);
    std::vector<std::array<std::size_t, 2>> children;
    children.reserve(nodes.size() * 9);
    for (const auto& node : nodes)
      for (std::size_t k = 0; k < 9; ++k) children.push_back({node[1], node[1] + 1 + k * subtree});
    nodes = std::move(children);
  }
  return nodes;
}

}  // namespace

Scene makeAnimatedSphereflakeScene(int moving) {
  if (moving != 9 && moving != 81)
    throw std::invalid_argument("animated sphereflake: " + std::to_string(moving) +
                                " moving spheres, expected 9 (level 1) or 81 (level 2)");
  const int level = 4;
  Scene scene = makeSphereflakeScene(level);
  scene.name = "sphereflake-animated:" + std::to_string(moving);
  const double goldenFraction = (std::sqrt(5.0) - 1.0) / 2.0;  // frac(phi)
  const auto nodes = sphereflakeNodesAtDepth(level, moving == 9 ? 1 : 2);
  scene.motions.reserve(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const SceneObject& parent = scene.objects[nodes[k][0]];
    const SceneObject& sphere = scene.objects[nodes[k][1]];
    const glm::dvec3 outward =
        glm::normalize(glm::dvec3(sphere.transform.translation) - glm::dvec3(parent.transform.translation));
    const double diameter = 2.0 * double(sphere.transform.scale.x);
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    double frequencyFraction = double(k) * goldenFraction;
    frequencyFraction -= std::floor(frequencyFraction);
    scene.motions.push_back(oscillation(sphere, sign * diameter * outward, 0.35 + 0.3 * frequencyFraction));
  }
  return scene;
}

Scene makeAnimatedTrianglesScene(std::uint64_t seed) {
  Scene scene = makeTrianglesScene(seed);
  scene.name = "triangles-animated:" + std::to_string(seed);
  // Its own stream, so the cloud stays that of makeTrianglesScene(seed).
  UnitRandom rnd(~seed);
  scene.motions.reserve(kTrianglesSceneCount);
  for (std::size_t i = 1; i < scene.objects.size(); ++i) {  // object 0 is the ground plane
    const SceneObject& triangle = scene.objects[i];
    const double amplitude = rnd(0.75, 1.0), frequency = rnd(0.25, 0.5);
    glm::dvec3 swing = amplitude * randomUnitVector(rnd);
    // Keep the lowest swing kAnimatedClearance over the plane: cut the
    // vertical part, lengthen the horizontal one to the same amplitude.
    const double maxDown = std::max(0.0, double(shapeBounds(shapeOf(scene, triangle)).lo.z) - kAnimatedClearance);
    if (std::fabs(swing.z) > maxDown) {
      const glm::dvec2 across(swing.x, swing.y);
      const glm::dvec2 way = glm::length(across) > 1e-9 ? glm::normalize(across) : glm::dvec2(1.0, 0.0);
      const glm::dvec2 horizontal = way * std::sqrt(amplitude * amplitude - maxDown * maxDown);
      swing = {horizontal.x, horizontal.y, std::copysign(maxDown, swing.z)};
    }
    scene.motions.push_back(oscillation(triangle, swing, frequency));
  }
  return scene;
}

Scene makeCornellScene() {
  // Published at http://www.graphics.cornell.edu/online/box/data.html, in
  // millimetres (also ../shared/data/cornell_box_embree/cornell_box.obj).
  // Reflectances and the light's emission are those of McGuire and Cardenas'
  // CornellBox-Original.mtl (Computer Graphics Archive, 2011).
  Scene scene;
  scene.name = "cornell";
  enum : std::uint32_t { kWhite, kRed, kGreen, kLight };
  scene.materials = {makeMaterial("white", {0.725f, 0.71f, 0.68f}, 0.0f, 1.0f),
                     makeMaterial("red", {1.0f, 0.065f, 0.05f}, 0.0f, 1.0f),
                     makeMaterial("green", {0.14f, 0.45f, 0.091f}, 0.0f, 1.0f),
                     makeMaterial("light", {0.78f, 0.78f, 0.78f}, 0.0f, 1.0f)};
  const glm::vec3 lightRadiance{17.0f, 12.0f, 4.0f};
  scene.materials[kLight].emission = lightRadiance;

  addQuad(scene, "floor", {{{552.8f, 0, 0}, {0, 0, 0}, {0, 0, 559.2f}, {549.6f, 0, 559.2f}}}, kWhite);
  addQuad(scene, "ceiling", {{{556, 548.8f, 0}, {556, 548.8f, 559.2f}, {0, 548.8f, 559.2f}, {0, 548.8f, 0}}}, kWhite);
  addQuad(scene, "back wall", {{{549.6f, 0, 559.2f}, {0, 0, 559.2f}, {0, 548.8f, 559.2f}, {556, 548.8f, 559.2f}}},
          kWhite);
  addQuad(scene, "right wall", {{{0, 0, 559.2f}, {0, 0, 0}, {0, 548.8f, 0}, {0, 548.8f, 559.2f}}}, kGreen);
  addQuad(scene, "left wall", {{{552.8f, 0, 0}, {549.6f, 0, 559.2f}, {556, 548.8f, 559.2f}, {556, 548.8f, 0}}}, kRed);

  // A block is its top quad and four sides; each side runs from a footprint
  // corner up to the top.
  const auto addBlock = [&](const std::string& name, const std::array<glm::vec2, 4>& footprint, float height) {
    const auto at = [&](int k, float y) { return glm::vec3(footprint[k].x, y, footprint[k].y); };
    addQuad(scene, name + " top", {at(0, height), at(1, height), at(2, height), at(3, height)}, kWhite);
    for (int k = 0; k < 4; ++k) {
      const int previous = (k + 3) % 4;  // as published: corner k up, across to corner k - 1, down
      addQuad(scene, name + " side " + std::to_string(k),
              {at(k, 0), at(k, height), at(previous, height), at(previous, 0)}, kWhite);
    }
  };
  addBlock("short block", {{{130, 65}, {82, 225}, {240, 272}, {290, 114}}}, 165.0f);
  addBlock("tall block", {{{423, 247}, {265, 296}, {314, 456}, {472, 406}}}, 330.0f);

  // The light: 130 x 105 mm at y = 548, 0.8 mm below the ceiling, facing down.
  const std::array<glm::vec3, 4> light{{{343, 548, 227}, {343, 548, 332}, {213, 548, 332}, {213, 548, 227}}};
  addQuad(scene, "light", light, kLight);
  scene.areaLights.push_back({light[0], light[1] - light[0], light[3] - light[0], lightRadiance});

  // The published camera: 35 mm focal length, 25 mm film, so a field of view
  // of 2 atan(12.5 / 35) = 39.3°.
  scene.camera = {{278, 273, -800}, {278, 273, 0}, {0, 1, 0}, float(2.0 * std::atan(12.5 / 35.0) * 180.0 / kPi)};
  scene.background = glm::vec3(0.0f);
  scene.settings.accel = AccelKind::HierarchicalGrid;
  return scene;
}

namespace {

// A built-in scene's name and how a spec of it becomes the scene: `arg` is
// what follows the colon, none without one; `spec` is for the messages.
struct BuiltinMaker {
  BuiltinSceneName name;
  Scene (*make)(std::string_view spec, std::optional<std::string_view> arg);
};

std::uint64_t seedOf(std::string_view spec, std::optional<std::string_view> arg) {
  return arg ? parseArgument<std::uint64_t>(spec, *arg) : std::uint64_t(1);
}

// The one list of the built-in scenes: builtinSceneNames(), builtinSceneList()
// and makeBuiltinScene() all read it.
const std::array<BuiltinMaker, 6> kBuiltinMakers{{
    {{"sphereflake", "LEVEL"},
     [](std::string_view spec, std::optional<std::string_view> arg) {
       const int level = arg ? parseArgument<int>(spec, *arg) : 4;
       if (level > kMaxSphereflakeLevel)
         badSpec(spec, "level " + std::to_string(level) + " is above the maximum " +
                           std::to_string(kMaxSphereflakeLevel));
       return makeSphereflakeScene(level);
     }},
    {{"triangles", "SEED"},
     [](std::string_view spec, std::optional<std::string_view> arg) { return makeTrianglesScene(seedOf(spec, arg)); }},
    {{"triangles-expanding", "SEED"},
     [](std::string_view spec, std::optional<std::string_view> arg) {
       return makeExpandingTrianglesScene(seedOf(spec, arg));
     }},
    {{"sphereflake-animated", "MOVING"},
     [](std::string_view spec, std::optional<std::string_view> arg) {
       const int moving = arg ? parseArgument<int>(spec, *arg) : 81;
       try {
         return makeAnimatedSphereflakeScene(moving);
       } catch (const std::invalid_argument& e) {
         badSpec(spec, e.what());
       }
     }},
    {{"triangles-animated", "SEED"},
     [](std::string_view spec, std::optional<std::string_view> arg) {
       return makeAnimatedTrianglesScene(seedOf(spec, arg));
     }},
    {{"cornell", ""},
     [](std::string_view spec, std::optional<std::string_view> arg) {
       if (arg) badSpec(spec, "cornell takes no argument");
       return makeCornellScene();
     }},
}};

}  // namespace

const std::vector<BuiltinSceneName>& builtinSceneNames() {
  static const std::vector<BuiltinSceneName> names = [] {
    std::vector<BuiltinSceneName> all;
    for (const BuiltinMaker& maker : kBuiltinMakers) all.push_back(maker.name);
    return all;
  }();
  return names;
}

Scene makeBuiltinScene(std::string_view spec) {
  const auto colon = spec.find(':');
  const std::string_view name = spec.substr(0, colon);
  std::optional<std::string_view> arg;
  if (colon != std::string_view::npos) arg = spec.substr(colon + 1);
  for (const BuiltinMaker& maker : kBuiltinMakers)
    if (maker.name.name == name) return maker.make(spec, arg);
  badSpec(spec, "unknown scene");
}

std::string builtinSceneList() {
  std::string list;
  for (const BuiltinSceneName& scene : builtinSceneNames()) {
    if (!list.empty()) list += ", ";
    list += scene.name;
    if (!scene.argument.empty()) list.append("[:").append(scene.argument).append("]");
  }
  return list;
}

std::vector<std::string> builtinSceneSpecs() {
  std::vector<std::string> specs;
  for (const BuiltinSceneName& scene : builtinSceneNames()) {
    specs.emplace_back(scene.name);
    if (scene.name == "sphereflake") specs.push_back("sphereflake:3");
  }
  return specs;
}

}  // namespace hgrid
