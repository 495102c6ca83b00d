// SessionWorld: the worker's scene, geometry and structure kept in step by
// edits. Checked against the reference semantics (applyToScene) and against
// brute-force hits on the world's own geometry.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "accel/brute_force.h"
#include "render/session_world.h"
#include "render/render_fixtures.h"

namespace hgrid {
namespace {

// The world's structure hits what brute force over its geometry hits, and
// every geometry object maps back to a scene object whose shape it is.
void requireConsistent(const SessionWorld& world) {
  const SceneGeometry& geometry = world.view().geometry;
  REQUIRE(geometry.liveCount() == world.scene().objects.size());
  for (ObjectId id : geometry.liveIds()) {
    const auto object = world.objectIdOf(id);
    REQUIRE(object);
    REQUIRE(world.geometryIdOf(*object) == std::optional<ObjectId>(id));
    const SceneObject& o = world.scene().objects[world.view().objectIndex[id]];
    CHECK(o.id == *object);
    CHECK(shapeBounds(shapeOf(world.scene(), o)).lo == geometry.bounds(id).lo);
  }
  BruteForce oracle;
  oracle.build(geometry);
  const Aabb box = geometry.sceneBounds();
  for (int i = 0; i < 200; ++i) {
    const float a = 0.1f * float(i);
    const glm::vec3 target =
        box.lo + box.extent() * glm::vec3(0.5f + 0.4f * std::sin(a), 0.5f + 0.4f * std::cos(1.3f * a), 0.5f);
    const glm::vec3 origin = target + glm::vec3(0.3f, -9.0f, 4.0f);
    const Ray ray{origin, glm::normalize(target - origin)};
    Hit expected, got;
    const bool want = oracle.intersect(ray, expected);
    REQUIRE(world.accel().intersect(ray, got) == want);
    if (want) CHECK(got.t == expected.t);
  }
}

}  // namespace

TEST_CASE("SessionWorld coalesces transform edits of one object into one update", "[session][world]") {
  SessionWorld world(test::mixedScene());
  const SceneObjectId id = world.scene().objects[2].id;
  CHECK(world.apply(edit::Move{id, {0.5f, 0.0f, 1.0f}}) == EditOutcome::Applied);
  CHECK(world.apply(edit::Scale{id, glm::vec3(0.5f)}) == EditOutcome::Coalesced);
  CHECK(world.apply(edit::Move{id, {0.7f, 0.1f, 1.2f}}) == EditOutcome::Coalesced);
  CHECK(world.pendingFlush());
  world.flush();
  CHECK_FALSE(world.pendingFlush());
  const auto& sphere = std::get<Sphere>(world.view().geometry.shape(*world.geometryIdOf(id)));
  CHECK(sphere.center == glm::vec3(0.7f, 0.1f, 1.2f));
  CHECK(sphere.radius == 0.5f);
  requireConsistent(world);
}

TEST_CASE("SessionWorld drops edits of a deleted object and re-adds an id (undo)", "[session][world]") {
  SessionWorld world(test::mixedScene());
  const SceneObjectId id = world.scene().objects[3].id;
  CHECK(world.apply(edit::Move{id, {1, 1, 1}}) == EditOutcome::Applied);
  CHECK(world.apply(edit::Delete{id}) == EditOutcome::Applied);
  CHECK(world.apply(edit::Move{id, {2, 2, 2}}) == EditOutcome::Dropped);
  CHECK(world.apply(edit::Delete{id}) == EditOutcome::Dropped);
  world.flush();
  CHECK_FALSE(world.geometryIdOf(id));
  requireConsistent(world);
  CHECK(world.apply(edit::Add{test::sphereObject(id, {-1, 0, 2}, 0.4f)}) == EditOutcome::Applied);
  CHECK(world.apply(edit::Move{id, {-1, 0, 2.5f}}) == EditOutcome::Coalesced);  // into the add
  world.flush();
  REQUIRE(world.geometryIdOf(id));
  CHECK(std::get<Sphere>(world.view().geometry.shape(*world.geometryIdOf(id))).center == glm::vec3(-1, 0, 2.5f));
  requireConsistent(world);
}

TEST_CASE("SessionWorld rejects bad edits and changes nothing", "[session][world]") {
  SessionWorld world(test::mixedScene());
  const Scene before = world.scene();
  const SceneObjectId id = before.objects[2].id;
  CHECK_THROWS_WITH(world.apply(edit::Move{id, {NAN, 0, 0}}), Catch::Contains("move of object"));
  CHECK_THROWS_WITH(world.apply(edit::Scale{id, glm::vec3(INFINITY)}), Catch::Contains("scale of object"));
  CHECK_THROWS_WITH(world.apply(edit::Add{test::sphereObject(id, {0, 0, 0}, 1.0f)}), Catch::Contains("already there"));
  CHECK_THROWS_WITH(world.apply(edit::AssignMaterial{id, 99}), Catch::Contains("material 99"));
  Camera broken = before.camera;
  broken.at = broken.from;
  CHECK_THROWS_WITH(world.apply(edit::SetCamera{broken}), Catch::Contains("camera"));
  Scene bad = test::mixedScene();
  bad.objects[1].transform.translation.x = INFINITY;
  CHECK_THROWS(world.apply(edit::LoadScene{std::make_shared<const Scene>(bad)}));
  world.flush();
  REQUIRE(world.scene().objects.size() == before.objects.size());
  CHECK(world.scene().objects[2].transform.translation == before.objects[2].transform.translation);
  CHECK(world.scene().objects[2].transform.scale == before.objects[2].transform.scale);
  CHECK(world.scene().camera.at == before.camera.at);
  requireConsistent(world);
}

TEST_CASE("SessionWorld stays consistent over random edits, and equals the reference replay", "[session][world]") {
  for (AccelKind kind : {AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid, AccelKind::Grid, AccelKind::Bvh}) {
    Scene start = test::mixedScene();
    start.settings.accel = kind;
    SessionWorld world(start);
    Scene reference = start;
    std::mt19937 rng(7);
    std::vector<SceneObjectId> deleted;
    for (int step = 0; step < 400; ++step) {
      std::uniform_real_distribution<float> u(-3.0f, 3.0f);
      const auto& objects = world.scene().objects;
      const SceneObjectId any = objects[rng() % objects.size()].id;
      std::optional<Edit> e;
      switch (rng() % 6) {
        case 0: e = edit::Move{any, {u(rng), u(rng), 1.0f + 0.3f * u(rng)}}; break;
        case 1: e = edit::Scale{any, glm::vec3(0.2f + 0.1f * std::abs(u(rng)))}; break;
        case 2: e = edit::Rotate{any, glm::angleAxis(u(rng), glm::vec3(0, 0, 1))}; break;
        case 3:
          if (objects.size() > 3) {
            e = edit::Delete{any};
            deleted.push_back(any);
          }
          break;
        case 4:
          if (!deleted.empty()) {
            e = edit::Add{test::sphereObject(deleted.back(), {u(rng), u(rng), 1.0f}, 0.3f)};
            deleted.pop_back();
          } else {
            e = edit::Add{test::sphereObject(world.scene().nextId, {u(rng), u(rng), 1.0f}, 0.2f)};
          }
          break;
        case 5: e = edit::Move{any, {40.0f * u(rng), u(rng), 1.0f}}; break;  // far: the grid wraps
      }
      if (e) {
        world.apply(*e);
        REQUIRE(applyToScene(reference, *e));
      }
      if (rng() % 7 == 0) world.flush();
    }
    world.flush();
    requireConsistent(world);
    auto byId = [](Scene s) {
      std::sort(s.objects.begin(), s.objects.end(), [](auto& a, auto& b) { return a.id < b.id; });
      return s.objects;
    };
    const auto got = byId(world.scene()), want = byId(reference);
    REQUIRE(got.size() == want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      CHECK(got[i].id == want[i].id);
      CHECK(got[i].transform.translation == want[i].transform.translation);
      CHECK(got[i].transform.scale == want[i].transform.scale);
      CHECK(got[i].transform.rotation == want[i].transform.rotation);
    }
  }
}

}  // namespace hgrid
