// The object table every structure indexes: bad objects are refused before
// anything changes.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "accel/scene_geometry.h"
#include "geometry/input_check.h"

using namespace hgrid;

TEST_CASE("SceneGeometry refuses bounds past the float range and changes nothing", "[accel][input]") {
  SceneGeometry g;
  const GeometryId id = g.add(makeSphere({0, 0, 0}, 1.0f));
  // Finite centre and radius, but centre + radius overflows.
  CHECK_THROWS_AS(g.add(makeSphere({3e38f, 0, 0}, 1e38f)), InvalidGeometry);
  CHECK(g.liveCount() == 1);
  CHECK(g.idCapacity() == 1);
  CHECK_THROWS_WITH(g.set(id, makeSphere({0, -3e38f, 0}, 1e38f)), Catch::Contains("float range"));
  CHECK(std::get<Sphere>(g.shape(id)).radius == 1.0f);
  CHECK(g.bounds(id).hi.x == Approx(1.0f));
}

TEST_CASE("SceneGeometry keeps its live sphere count through adds and replacements and removals", "[accel]") {
  // The oracle: a recount over the live ids after every step.
  SceneGeometry g;
  std::mt19937_64 rng(5);
  const auto randomShape = [&]() -> Shape {
    const glm::vec3 p(float(rng() % 100), float(rng() % 100), float(rng() % 100));
    if (rng() % 2 == 0) return makeSphere(p, 1.0f);
    return makeTriangle(p, p + glm::vec3(1, 0, 0), p + glm::vec3(0, 1, 0));
  };
  for (int step = 0; step < 2000; ++step) {
    const std::vector<GeometryId> ids = g.liveIds();
    const unsigned action = ids.empty() ? 0 : unsigned(rng() % 3);
    if (action == 0) g.add(randomShape());
    if (action == 1) g.set(ids[rng() % ids.size()], randomShape());
    if (action == 2) g.remove(ids[rng() % ids.size()]);
    std::size_t spheres = 0;
    for (GeometryId id : g.liveIds()) spheres += g.kind(id) == ShapeKind::Sphere;
    REQUIRE(g.liveSphereCount() == spheres);
  }
}
