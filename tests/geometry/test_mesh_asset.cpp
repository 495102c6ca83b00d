#include <catch2/catch.hpp>

#include <map>

#include <glm/geometric.hpp>

#include "geometry/input_check.h"
#include "geometry/mesh_asset.h"

using namespace hgrid;

TEST_CASE("UV sphere mesh is closed: every edge is shared by exactly two triangles", "[geometry][mesh]") {
  const MeshAsset m = makeUvSphereMesh({0, 0, 0}, 1.0f, 8, 12);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < m.triangleCount(); ++t)
    for (int e = 0; e < 3; ++e) {
      std::uint32_t a = m.indices[3 * t + e], b = m.indices[3 * t + (e + 1) % 3];
      if (a > b) std::swap(a, b);
      ++edges[{a, b}];
    }
  for (const auto& [edge, count] : edges) CHECK(count == 2);
  CHECK(m.triangleCount() == 2 * 12 + 2 * 12 * (8 - 2));
}

TEST_CASE("Box mesh: 12 triangles, closed, facing out, exactly the box", "[geometry][mesh]") {
  const Aabb box{{-0.5f, -2.0f, 1.0f}, {0.5f, 3.0f, 1.25f}};
  const MeshAsset m = makeBoxMesh(box);
  REQUIRE(m.triangleCount() == 12);
  CHECK(m.bounds().lo == box.lo);
  CHECK(m.bounds().hi == box.hi);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const Triangle tri = m.triangle(t);
    // Each triangle lies on one face and its normal points away from the centre.
    const glm::vec3 centroid = (tri.v0 + tri.v1 + tri.v2) / 3.0f;
    CHECK(glm::dot(tri.geometricNormal(), centroid - box.center()) > 0.0f);
    for (int e = 0; e < 3; ++e) ++directed[{m.indices[3 * t + e], m.indices[3 * t + (e + 1) % 3]}];
  }
  // Closed and consistently wound: every edge once in each direction.
  CHECK(directed.size() == 36);
  for (const auto& [edge, count] : directed) {
    CHECK(count == 1);
    CHECK(directed.count({edge.second, edge.first}) == 1);
  }
}

TEST_CASE("Mesh validation names the bad element", "[geometry][mesh][input]") {
  MeshAsset m;
  m.name = "broken";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  CHECK_NOTHROW(validateMesh(m));
  m.indices = {0, 1, 3};
  CHECK_THROWS_WITH(validateMesh(m), Catch::Contains("broken") && Catch::Contains("vertex 3"));
  m.indices = {0, 1};
  CHECK_THROWS_AS(validateMesh(m), InvalidGeometry);
  m.indices = {0, 1, 2};
  m.positions[1].y = std::nanf("");
  CHECK_THROWS_WITH(validateMesh(m), Catch::Contains("vertex 1"));
}
