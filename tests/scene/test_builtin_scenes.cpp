#include <catch2/catch.hpp>

#include <cmath>
#include <variant>

#include <glm/geometric.hpp>

#include "scene/builtin_geometry.h"

using namespace hgrid;

namespace {
std::size_t countSpheres(const BuiltinScene& scene) {
  std::size_t n = 0;
  for (const Shape& s : scene.shapes) n += std::holds_alternative<Sphere>(s);
  return n;
}

// Rebuilds the parent of every sphere from the depth-first order the
// generator documents: sphere i's children follow it, each one a subtree of
// sphereflakeSphereCount(levelsLeft - 1) spheres.
void forEachChild(const std::vector<Shape>& shapes, std::size_t parent, int levelsLeft,
                  const auto& visit) {
  if (levelsLeft == 0) return;
  const std::size_t subtree = sphereflakeSphereCount(levelsLeft - 1);
  for (std::size_t k = 0; k < 9; ++k) {
    const std::size_t child = parent + 1 + k * subtree;
    visit(std::get<Sphere>(shapes[parent]), std::get<Sphere>(shapes[child]), parent, child);
    forEachChild(shapes, child, levelsLeft - 1, visit);
  }
}
}  // namespace

TEST_CASE("Sphereflake sphere counts are sum 9^n", "[scene][builtin]") {
  const std::size_t expected[] = {1, 10, 91, 820, 7381};
  for (int level = 0; level <= 4; ++level) {
    std::size_t formula = 0;
    for (int n = 0; n <= level; ++n) formula += std::size_t(std::pow(9.0, n));
    CHECK(formula == expected[level]);
    CHECK(sphereflakeSphereCount(level) == formula);
    const BuiltinScene scene = makeSphereflake(level);
    CHECK(countSpheres(scene) == formula);
    CHECK(scene.shapes.size() == formula + 2);  // plus the two floor triangles
  }
}

TEST_CASE("Sphereflake root, floor and camera follow SPD balls", "[scene][builtin]") {
  const BuiltinScene scene = makeSphereflake();
  CHECK(scene.name == "sphereflake:4");
  const auto& root = std::get<Sphere>(scene.shapes.front());
  CHECK(root.center == glm::vec3(0.0f));
  CHECK(root.radius == 0.5f);
  for (std::size_t i = scene.shapes.size() - 2; i < scene.shapes.size(); ++i) {
    const auto& t = std::get<Triangle>(scene.shapes[i]);
    for (const glm::vec3& v : {t.v0, t.v1, t.v2}) {
      CHECK(v.z == -0.5f);
      CHECK(std::fabs(v.x) == 12.0f);
      CHECK(std::fabs(v.y) == 12.0f);
    }
  }
  CHECK(scene.camera.from == glm::vec3(2.1f, 1.3f, 1.7f));
  CHECK(scene.camera.at == glm::vec3(0.0f));
  CHECK(scene.camera.up == glm::vec3(0, 0, 1));
  CHECK(scene.camera.fovDegrees == 45.0f);
}

TEST_CASE("Sphereflake children touch their parent, a third its size, never pointing down", "[scene][builtin]") {
  const int level = 4;
  const BuiltinScene scene = makeSphereflake(level);
  // Growth direction of every sphere: +Z for the root, else from its parent.
  std::vector<glm::vec3> growth(scene.shapes.size(), glm::vec3(0, 0, 1));
  std::size_t children = 0;
  forEachChild(scene.shapes, 0, level, [&](const Sphere& p, const Sphere& c, std::size_t parent, std::size_t child) {
    ++children;
    CHECK(c.radius == Approx(p.radius / 3.0f).epsilon(1e-6));
    const glm::vec3 offset = c.center - p.center;
    CHECK(std::fabs(glm::length(offset) - (p.radius + c.radius)) <= 1e-5f);
    const glm::vec3 dir = glm::normalize(offset);
    growth[child] = dir;
    // In the parent's frame (+Z = its growth direction) a child sits on the
    // equator or above it: the parent's own parent fills the lower half.
    CHECK(glm::dot(dir, growth[parent]) >= -1e-5f);
  });
  CHECK(children == sphereflakeSphereCount(level) - 1);
}

TEST_CASE("Sphereflake levels out of range are rejected", "[scene][builtin][input]") {
  CHECK_THROWS_AS(makeSphereflake(-1), std::invalid_argument);
  CHECK_THROWS_AS(makeSphereflake(kMaxSphereflakeLevel + 1), std::invalid_argument);
  CHECK_THROWS_WITH(makeBuiltinScene("sphereflake:x"), Catch::Contains("'x'"));
  CHECK_THROWS_WITH(makeBuiltinScene("teapot"), Catch::Contains("unknown scene") && Catch::Contains("sphereflake"));
  CHECK(makeBuiltinScene("sphereflake:2").shapes.size() == 91 + 2);
}

TEST_CASE("Triangles scene: 200 triangles over a one-object ground plane, deterministic", "[scene][builtin]") {
  const BuiltinScene a = makeTrianglesScene(7), b = makeTrianglesScene(7), c = makeTrianglesScene(8);
  REQUIRE(a.shapes.size() == 201);
  const auto tri = [](const BuiltinScene& s, std::size_t i) { return std::get<Triangle>(s.shapes[i]); };
  // Object 0 is the ground plane, far larger than any other triangle.
  const Triangle ground = tri(a, 0);
  CHECK(ground.v0.z == 0.0f);
  CHECK(ground.bounds().diagonal() > 40.0f);
  bool differs = false;
  for (std::size_t i = 0; i < a.shapes.size(); ++i) {
    const Triangle ta = tri(a, i), tb = tri(b, i);
    CHECK((ta.v0 == tb.v0 && ta.v1 == tb.v1 && ta.v2 == tb.v2));
    differs |= ta.v0 != tri(c, i).v0;
    if (i == 0) continue;
    const Aabb box = ta.bounds();
    CHECK(box.diagonal() < 2.0f);
    CHECK(box.lo.z > 0.0f);
  }
  CHECK(differs);
  CHECK(makeBuiltinScene("triangles").name == "triangles:1");
}
