#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <utility>
#include <variant>

#include <glm/geometric.hpp>

#include "scene/builtin_scenes.h"
#include "scene/scene_shapes.h"

using namespace hgrid;

namespace {
// The engine's shapes of a built-in scene: what `hgrid check` traces.
std::vector<Shape> shapesOf(const Scene& scene) {
  const SceneGeometryView view = buildGeometry(scene);
  std::vector<Shape> shapes;
  for (GeometryId id : view.geometry.liveIds()) shapes.push_back(view.geometry.shape(id));
  return shapes;
}

std::size_t countSpheres(const std::vector<Shape>& shapes) {
  std::size_t n = 0;
  for (const Shape& s : shapes) n += std::holds_alternative<Sphere>(s);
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
    const std::vector<Shape> shapes = shapesOf(makeSphereflakeScene(level));
    CHECK(countSpheres(shapes) == formula);
    CHECK(shapes.size() == formula + 2);  // plus the two floor triangles
  }
}

TEST_CASE("Sphereflake root, floor and camera follow SPD balls", "[scene][builtin]") {
  const Scene scene = makeSphereflakeScene();
  const std::vector<Shape> shapes = shapesOf(scene);
  CHECK(scene.name == "sphereflake:4");
  const auto& root = std::get<Sphere>(shapes.front());
  CHECK(root.center == glm::vec3(0.0f));
  CHECK(root.radius == 0.5f);
  for (std::size_t i = shapes.size() - 2; i < shapes.size(); ++i) {
    const auto& t = std::get<Triangle>(shapes[i]);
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
  const std::vector<Shape> shapes = shapesOf(makeSphereflakeScene(level));
  // Growth direction of every sphere: +Z for the root, else from its parent.
  std::vector<glm::vec3> growth(shapes.size(), glm::vec3(0, 0, 1));
  std::size_t children = 0;
  forEachChild(shapes, 0, level, [&](const Sphere& p, const Sphere& c, std::size_t parent, std::size_t child) {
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
  CHECK_THROWS_AS(makeSphereflakeScene(-1), std::invalid_argument);
  CHECK_THROWS_AS(makeSphereflakeScene(kMaxSphereflakeLevel + 1), std::invalid_argument);
  CHECK_THROWS_WITH(makeBuiltinScene("sphereflake:x"), Catch::Contains("'x'"));
  CHECK_THROWS_WITH(makeBuiltinScene("teapot"), Catch::Contains("unknown scene") && Catch::Contains("sphereflake"));
  CHECK(makeBuiltinScene("sphereflake:2").objects.size() == 91 + 2);
  CHECK_THROWS_WITH(makeBuiltinScene("cornell:2"), Catch::Contains("no argument"));
}

TEST_CASE("Triangles scene: 200 triangles over a one-object ground plane, deterministic", "[scene][builtin]") {
  const Scene scene = makeTrianglesScene(7);
  REQUIRE(scene.objects.size() == 201);
  const std::vector<Shape> a = shapesOf(scene), b = shapesOf(makeTrianglesScene(7)), c = shapesOf(makeTrianglesScene(8));
  const auto tri = [](const std::vector<Shape>& s, std::size_t i) { return std::get<Triangle>(s[i]); };
  // Object 0 is the ground plane, far larger than any other triangle.
  const Triangle ground = tri(a, 0);
  CHECK(ground.v0.z == 0.0f);
  CHECK(ground.bounds().diagonal() > 40.0f);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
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

TEST_CASE("Sphereflake materials, lights and background are SPD's", "[scene][builtin]") {
  const Scene scene = makeSphereflakeScene(1);
  REQUIRE(scene.materials.size() == 2);
  const Material& floor = scene.materials[scene.objects.back().material];
  CHECK(floor.baseColor == glm::vec3(1.0f, 0.75f, 0.33f));
  CHECK(floor.ambient == 0.2f);
  CHECK(floor.diffuse == 0.8f);
  CHECK(floor.mirror == 0.0f);
  const Material& ball = scene.materials[scene.objects.front().material];
  CHECK(ball.baseColor == glm::vec3(1.0f, 0.9f, 0.7f));
  CHECK(ball.ambient == 0.0f);
  CHECK(ball.diffuse == 0.5f);
  CHECK(ball.specular == 0.5f);
  CHECK(ball.mirror == 0.5f);
  // The highlight falls to one half at 37° off the mirror direction.
  CHECK(std::pow(std::cos(37.0 * std::numbers::pi / 180.0), double(ball.phongExponent)) == Approx(0.5));
  CHECK(ball.phongExponent == Approx(3.0827).epsilon(1e-4));

  REQUIRE(scene.pointLights.size() == 3);
  const glm::vec3 positions[] = {{4, 3, 2}, {1, -4, 4}, {-3, 1, 5}};
  for (int i = 0; i < 3; ++i) {
    CHECK(scene.pointLights[i].position == positions[i]);
    CHECK(scene.pointLights[i].intensity == glm::vec3(float(1.0 / std::sqrt(3.0))));
    CHECK_FALSE(scene.pointLights[i].falloff);
  }
  CHECK(scene.background == glm::vec3(0.078f, 0.361f, 0.753f));
  CHECK(scene.settings.accel == AccelKind::HierarchicalGrid);
  CHECK(scene.camera.from == glm::vec3(2.1f, 1.3f, 1.7f));
}

TEST_CASE("Expanding triangles move every triangle strictly away from the centre", "[scene][builtin]") {
  const Scene still = makeTrianglesScene(3), scene = makeExpandingTrianglesScene(3);
  REQUIRE(scene.objects.size() == 201);
  REQUIRE(scene.motions.size() == 200);
  // The same cloud as the triangles scene, over a smaller ground plane.
  for (std::size_t i = 1; i < scene.objects.size(); ++i)
    CHECK(scene.objects[i].transform.translation == still.objects[i].transform.translation);
  const Aabb ground = shapeBounds(shapeOf(scene, scene.objects[0]));
  CHECK(ground.diagonal() < shapeBounds(shapeOf(still, still.objects[0])).diagonal() / 1.5f);
  std::set<SceneObjectId> moved;
  for (const MotionPath& path : scene.motions) {
    const SceneObject* object = scene.find(path.object);
    REQUIRE(object != nullptr);
    CHECK(object->name != "ground");
    CHECK(path.positionAt(0.0f) == object->transform.translation);
    float previous = glm::length(path.positionAt(0.0f));
    for (float t : {0.25f, 1.0f, 4.0f, 20.0f}) {
      const float distance = glm::length(path.positionAt(t));
      CHECK(distance > previous);
      previous = distance;
      // Up and out: never down through the ground plane.
      CHECK(path.positionAt(t).z >= object->transform.translation.z);
    }
    moved.insert(path.object);
  }
  CHECK(moved.size() == 200);
}

namespace {
// The farthest apart two of `samples` positions over one period of the path.
float swingWithinPeriod(const MotionPath& path, int samples = 64) {
  std::vector<glm::vec3> at;
  for (int i = 0; i < samples; ++i) at.push_back(path.positionAt(float(i) / float(samples) / path.frequency));
  float farthest = 0.0f;
  for (const glm::vec3& a : at)
    for (const glm::vec3& b : at) farthest = std::max(farthest, glm::length(a - b));
  return farthest;
}
}  // namespace

TEST_CASE("Animated sphereflake: 9 or 81 spheres of one level swing along their offset, clear of themselves",
          "[scene][builtin][motion]") {
  const int level = 4;
  const Scene still = makeSphereflakeScene(level);
  const std::vector<Shape> shapes = shapesOf(still);
  // Parent and depth of every sphere, from the documented depth first order.
  std::vector<std::size_t> parentOf(shapes.size(), 0);
  std::vector<int> depthOf(shapes.size(), 0);
  forEachChild(shapes, 0, level, [&](const Sphere&, const Sphere&, std::size_t parent, std::size_t child) {
    parentOf[child] = parent;
    depthOf[child] = depthOf[parent] + 1;
  });
  for (const auto& [moving, depth] : {std::pair{9, 1}, std::pair{81, 2}}) {
    CAPTURE(moving);
    const Scene scene = makeAnimatedSphereflakeScene(moving);
    CHECK(scene.name == "sphereflake-animated:" + std::to_string(moving));
    REQUIRE(scene.objects.size() == still.objects.size());
    REQUIRE(scene.motions.size() == std::size_t(moving));
    const float radius = float(0.5 / std::pow(3.0, depth));  // 1/6 or 1/18
    std::set<SceneObjectId> moved;
    std::set<float> frequencies;
    for (const MotionPath& path : scene.motions) {
      const SceneObject* object = scene.find(path.object);
      REQUIRE(object != nullptr);
      REQUIRE(object->kind == ShapeKind::Sphere);
      const std::size_t index = std::size_t(object - scene.objects.data());
      CHECK(depthOf[index] == depth);
      CHECK(std::get<Sphere>(shapeOf(scene, *object)).radius == Approx(radius).epsilon(1e-6));
      // At t = 0 exactly where the scene has it, and the still sphereflake too.
      CHECK(path.positionAt(0.0f) == object->transform.translation);
      CHECK(object->transform.translation == still.objects[index].transform.translation);
      // An oscillation about 0.5 Hz along the offset from its parent, of the
      // sphere's diameter.
      CHECK(path.velocity == glm::vec3(0.0f));
      CHECK(path.frequency >= 0.3f);
      CHECK(path.frequency <= 0.7f);
      CHECK(glm::length(path.amplitude) == Approx(2.0f * radius).epsilon(1e-5));
      const glm::vec3 offset = object->transform.translation - scene.objects[parentOf[index]].transform.translation;
      CHECK(glm::length(glm::cross(glm::normalize(offset), glm::normalize(path.amplitude))) < 1e-5f);
      // Within one period it is wholly clear of an earlier self.
      CHECK(swingWithinPeriod(path) > 2.0f * radius);
      moved.insert(path.object);
      frequencies.insert(path.frequency);
    }
    CHECK(moved.size() == std::size_t(moving));
    CHECK(frequencies.size() == std::size_t(moving));  // not in lockstep
  }
  CHECK(makeBuiltinScene("sphereflake-animated").motions.size() == 81);
  CHECK(makeBuiltinScene("sphereflake-animated:9").motions.size() == 9);
}

TEST_CASE("Animated triangles: 200 triangles swing over a still plane, never down to it", "[scene][builtin][motion]") {
  const Scene still = makeTrianglesScene(5), scene = makeAnimatedTrianglesScene(5);
  CHECK(scene.name == "triangles-animated:5");
  REQUIRE(scene.objects.size() == 201);
  REQUIRE(scene.motions.size() == 200);
  std::set<SceneObjectId> moved;
  for (const MotionPath& path : scene.motions) {
    const SceneObject* object = scene.find(path.object);
    REQUIRE(object != nullptr);
    REQUIRE(object->kind == ShapeKind::Triangle);
    CHECK(object->id != scene.objects[0].id);  // the ground plane stays
    const std::size_t index = std::size_t(object - scene.objects.data());
    CHECK(object->transform.translation == still.objects[index].transform.translation);
    CHECK(path.positionAt(0.0f) == object->transform.translation);
    CHECK(path.velocity == glm::vec3(0.0f));
    CHECK(path.frequency >= 0.25f);
    CHECK(path.frequency <= 0.5f);
    CHECK(glm::length(path.amplitude) >= 0.75f * (1.0f - 1e-5f));
    CHECK(glm::length(path.amplitude) <= 1.0f * (1.0f + 1e-5f));
    // Clear of its bounding sphere about the translation within one period.
    const Triangle triangle = std::get<Triangle>(shapeOf(scene, *object));
    float size = 0.0f;
    for (const glm::vec3& v : {triangle.v0, triangle.v1, triangle.v2})
      size = std::max(size, glm::length(v - object->transform.translation));
    CHECK(swingWithinPeriod(path) > 2.0f * size);
    // Above the plane all the way: sampled, and at the lowest swing.
    const float lowest = triangle.bounds().lo.z;
    CHECK(lowest - std::fabs(path.amplitude.z) >= kAnimatedClearance * (1.0f - 1e-4f));
    for (int i = 0; i <= 100; ++i) {
      const float t = float(i) / 100.0f / path.frequency;
      CHECK(lowest + (path.positionAt(t).z - object->transform.translation.z) > 0.0f);
    }
    moved.insert(path.object);
  }
  CHECK(moved.size() == 200);
  // Deterministic in the seed.
  const Scene again = makeAnimatedTrianglesScene(5), other = makeAnimatedTrianglesScene(6);
  CHECK(again.motions[17].amplitude == scene.motions[17].amplitude);
  CHECK(again.motions[17].frequency == scene.motions[17].frequency);
  CHECK(other.motions[17].amplitude != scene.motions[17].amplitude);
  CHECK(makeBuiltinScene("triangles-animated").name == "triangles-animated:1");
}

TEST_CASE("Animated scene specs out of range are rejected", "[scene][builtin][input]") {
  for (int moving : {0, 1, 10, 80, 729}) CHECK_THROWS_AS(makeAnimatedSphereflakeScene(moving), std::invalid_argument);
  CHECK_THROWS_WITH(makeAnimatedSphereflakeScene(10), Catch::Contains("10"));
  CHECK_THROWS_WITH(makeBuiltinScene("sphereflake-animated:10"),
                    Catch::Contains("10") && Catch::Contains("9") && Catch::Contains("81"));
  CHECK_THROWS_AS(makeBuiltinScene("sphereflake-animated:x"), std::invalid_argument);
  CHECK_THROWS_AS(makeBuiltinScene("sphereflake-animated:-9"), std::invalid_argument);
  CHECK_THROWS_WITH(makeBuiltinScene("triangles-animated:seed"), Catch::Contains("'seed'"));
}

TEST_CASE("Cornell box: the published measurements, a ceiling light, the published camera", "[scene][builtin]") {
  const Scene scene = makeCornellScene();
  const std::vector<Shape> shapes = shapesOf(scene);
  // 5 walls, 2 blocks of 5 quads and the light quad, two triangles each.
  CHECK(shapes.size() == 2 * (5 + 10 + 1));
  const auto hasVertex = [&](const glm::vec3& p) {
    for (const Shape& s : shapes) {
      const Triangle& t = std::get<Triangle>(s);
      if (t.v0 == p || t.v1 == p || t.v2 == p) return true;
    }
    return false;
  };
  CHECK(hasVertex({552.8f, 0.0f, 0.0f}));       // floor and red wall
  CHECK(hasVertex({556.0f, 548.8f, 559.2f}));   // ceiling, back and red wall
  CHECK(hasVertex({240.0f, 165.0f, 272.0f}));   // short block top
  CHECK(hasVertex({314.0f, 330.0f, 456.0f}));   // tall block top
  CHECK(scene.materials[0].name == "white");
  REQUIRE(scene.areaLights.size() == 1);
  const AreaLight& light = scene.areaLights.front();
  CHECK(light.corner == glm::vec3(343.0f, 548.0f, 227.0f));
  CHECK(glm::length(glm::cross(light.edgeU, light.edgeV)) == Approx(130.0 * 105.0));
  CHECK(glm::cross(light.edgeU, light.edgeV).y < 0.0f);  // it shines down into the box
  bool emissive = false;
  for (const SceneObject& o : scene.objects) emissive |= scene.materials[o.material].emission != glm::vec3(0.0f);
  CHECK(emissive);
  CHECK(scene.camera.from == glm::vec3(278.0f, 273.0f, -800.0f));
  CHECK(scene.camera.at == glm::vec3(278.0f, 273.0f, 0.0f));
  CHECK(scene.camera.fovDegrees == Approx(39.3f).margin(0.05f));
}

TEST_CASE("Every built-in scene builds its geometry and lists itself", "[scene][builtin]") {
  for (const char* spec : {"sphereflake:1", "triangles", "triangles-expanding", "sphereflake-animated:9",
                           "triangles-animated", "cornell"}) {
    const Scene scene = makeBuiltinScene(spec);
    CHECK(buildGeometry(scene).geometry.liveCount() == scene.objects.size());
    CHECK(scene.nextId == scene.objects.size());
    CHECK(builtinSceneList().find(std::string(spec).substr(0, std::string(spec).find(':'))) != std::string::npos);
  }
}

TEST_CASE("The built-in scenes' one list names what makeBuiltinScene makes", "[scene][builtin]") {
  // Every name of the list, as the studio's menu offers it, is a scene.
  std::size_t named = 0;
  for (const std::string& spec : builtinSceneSpecs()) {
    CHECK_NOTHROW(makeBuiltinScene(spec));
    named += spec.find(':') == std::string::npos;
  }
  CHECK(named == builtinSceneNames().size());
  CHECK(builtinSceneList() ==
        "sphereflake[:LEVEL], triangles[:SEED], triangles-expanding[:SEED], sphereflake-animated[:MOVING], "
        "triangles-animated[:SEED], cornell");
}
