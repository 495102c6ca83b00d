// The object table every structure indexes: bad objects are refused before
// anything changes.
#include <catch2/catch.hpp>

#include "accel/scene_geometry.h"
#include "geometry/input_check.h"

using namespace hgrid;

TEST_CASE("SceneGeometry refuses bounds past the float range and changes nothing", "[accel][input]") {
  SceneGeometry g;
  const ObjectId id = g.add(makeSphere({0, 0, 0}, 1.0f));
  // Finite centre and radius, but centre + radius overflows.
  CHECK_THROWS_AS(g.add(makeSphere({3e38f, 0, 0}, 1e38f)), InvalidGeometry);
  CHECK(g.liveCount() == 1);
  CHECK(g.idCapacity() == 1);
  CHECK_THROWS_WITH(g.set(id, makeSphere({0, -3e38f, 0}, 1e38f)), Catch::Contains("float range"));
  CHECK(std::get<Sphere>(g.shape(id)).radius == 1.0f);
  CHECK(g.bounds(id).hi.x == Approx(1.0f));
}
