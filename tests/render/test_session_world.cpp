// SessionWorld: the worker's scene, geometry and structure kept in step by
// edits. Checked against the document's path (applyEdit on a plain scene)
// and against brute-force hits on the world's own geometry.
#include <catch2/catch.hpp>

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
  for (GeometryId id : geometry.liveIds()) {
    const auto object = world.sceneObjectOf(id);
    REQUIRE(object);
    REQUIRE(world.geometryIdOf(*object) == std::optional<GeometryId>(id));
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
    // Embree (the random edits switch to it too) finds the same hits, its own way.
    if (want && world.accel().kind() == AccelKind::Embree) CHECK(got.t == Approx(expected.t).epsilon(1e-5));
    if (want && world.accel().kind() != AccelKind::Embree) CHECK(got.t == expected.t);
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
  CHECK_THROWS_WITH(world.apply(edit::Add{test::sphereObject(id, {0, 0, 0}, 1.0f)}), Catch::Contains("in use"));
  CHECK_THROWS_WITH(world.apply(edit::Add{test::sphereObject(99, {0, 0, 0}, 1.0f), 99}), Catch::Contains("position 99"));
  CHECK_THROWS_WITH(world.apply(edit::Scale{id, glm::vec3(0)}), Catch::Contains("sphere radius"));
  CHECK_THROWS_WITH(world.apply(edit::AssignMaterial{id, 99}), Catch::Contains("material 99"));
  Camera broken = before.camera;
  broken.at = broken.from;
  CHECK_THROWS_WITH(world.apply(edit::SetCamera{broken}), Catch::Contains("camera"));
  Scene bad = test::mixedScene();
  bad.objects[1].transform.translation.x = INFINITY;
  CHECK_THROWS(world.apply(edit::LoadScene{std::make_shared<const Scene>(bad)}));
  world.flush();
  CHECK(world.scene() == before);
  requireConsistent(world);
}

TEST_CASE("SessionWorld keeps the document's order: positioned adds and deletes renumber the tail",
          "[session][world]") {
  const Scene start = test::mixedScene();
  SessionWorld world(start);
  const SceneObjectId first = start.objects[0].id, third = start.objects[2].id;
  CHECK(world.apply(edit::Delete{third}) == EditOutcome::Applied);  // from the last position down
  CHECK(world.apply(edit::Delete{first}) == EditOutcome::Applied);
  world.flush();
  requireConsistent(world);
  CHECK(world.apply(edit::Add{test::sphereObject(50, {0, 1, 1}, 0.3f), 1}) == EditOutcome::Applied);
  CHECK(world.apply(edit::Add{start.objects[0], 0}) == EditOutcome::Applied);  // undo, newest first
  CHECK(world.apply(edit::Add{start.objects[2], 2}) == EditOutcome::Applied);
  CHECK(world.apply(edit::Delete{50}) == EditOutcome::Applied);  // added and gone before a flush
  world.flush();
  CHECK(world.scene().objects == start.objects);
  requireConsistent(world);
  // The tracer's table: each geometry id to the index of its object.
  for (std::size_t i = 0; i < start.objects.size(); ++i)
    CHECK(world.view().objectIndex[*world.geometryIdOf(start.objects[i].id)] == i);
}

TEST_CASE("SessionWorld stays consistent over random edits, and equals the document's scene", "[session][world]") {
  for (AccelKind kind : {AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid, AccelKind::Grid, AccelKind::Bvh}) {
    INFO(accelName(kind));
    Scene start = test::mixedScene();
    start.settings.accel = kind;
    SessionWorld world(start);
    Scene document = start;
    test::RandomSceneEdits edits(7 + std::uint32_t(kind), true);
    std::mt19937 flushes(3);
    for (int step = 0; step < 400; ++step) {
      for (const SceneEdit& e : edits.next(document)) {
        INFO("step " << step << ": " << editName(e));
        const EditResult want = applyEdit(document, e);
        switch (want.status) {
          case EditResult::Status::Applied: CHECK(world.apply(toEdit(e)) != EditOutcome::Dropped); break;
          case EditResult::Status::Missing: CHECK(world.apply(toEdit(e)) == EditOutcome::Dropped); break;
          case EditResult::Status::Refused: CHECK_THROWS_WITH(world.apply(toEdit(e)), want.reason); break;
        }
        REQUIRE(world.scene() == document);
      }
      if (flushes() % 7 == 0) {
        world.flush();
        requireConsistent(world);
      }
    }
    world.flush();
    requireConsistent(world);
    CHECK(world.scene() == document);
  }
}

TEST_CASE("SessionWorld's live grids rebuild at once when a far move stretches them past the limit",
          "[session][world][numerics]") {
  // fuzz_edits found it (corpus/fuzz_edits/move_far_and_back.bin): a move
  // 1e20 away made the logical grid 1e20 cells across, and every walk through
  // it endless. Past kLiveStretchLimit the live structure rebuilds in its
  // commit, so the walk is bounded and the answers still those of brute force.
  for (const AccelKind kind : {AccelKind::InteractiveGrid, AccelKind::HierarchicalGrid}) {
    INFO(accelName(kind));
    Scene scene = test::mixedScene();
    scene.settings.accel = kind;
    SessionWorld world(scene);
    const SceneObjectId id = world.scene().objects[0].id;
    CHECK(world.apply(edit::Move{id, {1e20f, 0.0f, 0.0f}}) == EditOutcome::Applied);
    world.flush();
    CHECK(world.accel().logicalOverPhysicalDiagonal() <= kLiveStretchLimit);
    CHECK(world.accel().stats().rebuilds == 1);
    requireConsistent(world);
    // A moderate move stays for the session's background rebuild.
    CHECK(world.apply(edit::Move{id, {0.0f, 0.0f, 1.0f}}) == EditOutcome::Applied);
    world.flush();
    requireConsistent(world);
  }
}

}  // namespace hgrid
