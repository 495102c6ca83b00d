#include "scene/builtin_geometry.h"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "geometry/sphere.h"
#include "geometry/triangle.h"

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

void growSphereflake(const glm::dvec3& center, double radius, const glm::dvec3& dir, int levelsLeft,
                     const std::array<glm::dvec3, 9>& childDirs, std::vector<Shape>& out) {
  out.emplace_back(makeSphere(glm::vec3(center), float(radius)));
  if (levelsLeft == 0) return;
  // Each child touches its parent: centre distance r_p + r_p / 3.
  const double childDistance = radius * (1.0 + 1.0 / 3.0);
  for (const glm::dvec3& local : childDirs) {
    const glm::dvec3 world = rotateFromZ(dir, local);
    growSphereflake(center + world * childDistance, radius / 3.0, world, levelsLeft - 1, childDirs, out);
  }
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

Triangle randomTriangle(UnitRandom& rnd) {
  const glm::dvec3 centroid{rnd(-4.0, 4.0), rnd(-4.0, 4.0), rnd(0.8, 3.2)};
  const double radius = rnd(0.25, 0.6);
  // A uniformly distributed normal, then an orthonormal basis of its plane.
  const double nz = rnd(-1.0, 1.0), phi = rnd(0.0, 2.0 * kPi), nr = std::sqrt(1.0 - nz * nz);
  const glm::dvec3 normal{nr * std::cos(phi), nr * std::sin(phi), nz};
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
  return makeTriangle(v[0], v[1], v[2]);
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
    badSpec(spec, "'" + std::string(arg) + "' is not a non-negative integer");
  return value;
}

}  // namespace

std::size_t sphereflakeSphereCount(int level) {
  std::size_t count = 0, power = 1;
  for (int n = 0; n <= level; ++n, power *= 9) count += power;
  return count;
}

BuiltinScene makeSphereflake(int level) {
  if (level < 0 || level > kMaxSphereflakeLevel)
    throw std::invalid_argument("sphereflake level " + std::to_string(level) + " is outside [0, " +
                                std::to_string(kMaxSphereflakeLevel) + "]");
  BuiltinScene scene;
  scene.name = "sphereflake:" + std::to_string(level);
  scene.shapes.reserve(sphereflakeSphereCount(level) + 2);
  growSphereflake(glm::dvec3(0.0), 0.5, glm::dvec3(0, 0, 1), level, sphereflakeChildDirections(), scene.shapes);
  // The floor square at z = -0.5 (the root's lowest point), split on a diagonal.
  const glm::vec3 a{-12, -12, -0.5f}, b{12, -12, -0.5f}, c{12, 12, -0.5f}, d{-12, 12, -0.5f};
  scene.shapes.emplace_back(makeTriangle(a, b, c));
  scene.shapes.emplace_back(makeTriangle(a, c, d));
  scene.camera = {{2.1f, 1.3f, 1.7f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 45.0f};
  return scene;
}

BuiltinScene makeTrianglesScene(std::uint64_t seed) {
  BuiltinScene scene;
  scene.name = "triangles:" + std::to_string(seed);
  scene.shapes.reserve(kTrianglesSceneCount + 1);
  // The ground plane: one equilateral triangle with inradius 12 about the origin.
  std::array<glm::vec3, 3> ground;
  for (int k = 0; k < 3; ++k) {
    const double a = radians(90.0 + 120.0 * k);
    ground[k] = glm::vec3(float(24.0 * std::cos(a)), float(24.0 * std::sin(a)), 0.0f);
  }
  scene.shapes.emplace_back(makeTriangle(ground[0], ground[1], ground[2]));
  UnitRandom rnd(seed);
  for (int i = 0; i < kTrianglesSceneCount; ++i) scene.shapes.emplace_back(randomTriangle(rnd));
  scene.camera = {{7.0f, -9.0f, 5.5f}, {0.0f, 0.0f, 1.2f}, {0.0f, 0.0f, 1.0f}, 45.0f};
  return scene;
}

BuiltinScene makeBuiltinScene(std::string_view spec) {
  const auto colon = spec.find(':');
  const std::string_view name = spec.substr(0, colon);
  const bool hasArg = colon != std::string_view::npos;
  const std::string_view arg = hasArg ? spec.substr(colon + 1) : std::string_view{};
  if (name == "sphereflake") {
    const int level = hasArg ? parseArgument<int>(spec, arg) : 4;
    if (level > kMaxSphereflakeLevel)
      badSpec(spec, "level " + std::to_string(level) + " is above the maximum " +
                        std::to_string(kMaxSphereflakeLevel));
    return makeSphereflake(level);
  }
  if (name == "triangles") return makeTrianglesScene(hasArg ? parseArgument<std::uint64_t>(spec, arg) : 1);
  badSpec(spec, "unknown scene");
}

std::string builtinSceneList() { return "sphereflake[:LEVEL], triangles[:SEED]"; }

}  // namespace hgrid
