#include <catch2/catch.hpp>

#include <map>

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
