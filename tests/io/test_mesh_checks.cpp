#include <catch2/catch.hpp>

#include <cmath>
#include <span>
#include <string>

#include <glm/geometric.hpp>

#include "io/mesh_checks.h"
#include "io/mesh_import.h"
#include "test_data.h"

using namespace hgrid;

TEST_CASE("Validation reports of the real meshes match SOURCES.md", "[io][checks][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  SECTION("the decimated bunny is watertight") {
    const MeshReport r = checkMesh(importMesh(dir / "bunny-decimated.off"));
    CHECK(r.faces == 6966);
    CHECK(r.boundaryEdges == 0);
    CHECK(r.nonManifoldEdges == 0);
    CHECK(r.refusedFaces == 0);
    CHECK(r.watertight());
  }
  SECTION("the scanned bunny has its 223 boundary edges") {
    const MeshReport r = checkMesh(importMesh(dir / "stanford-bunny.obj"));
    CHECK(r.boundaryEdges == 223);
    CHECK(r.nonManifoldEdges == 0);
    CHECK_FALSE(r.watertight());
  }
  SECTION("the teapot keeps open seams once welded") {
    const MeshReport r = checkMesh(importMesh(dir / "teapot.obj"));
    // SOURCES.md counts 1,036 on the file's own indices; Assimp welds
    // coincident vertices (aiProcess_JoinIdenticalVertices), which closes most
    // seams, so the welded mesh has fewer, but still some.
    CHECK(r.boundaryEdges > 0);
    CHECK(r.boundaryEdges < 1036);
    CHECK(r.nonManifoldEdges == 0);
  }
}

TEST_CASE("A degenerate face and a non-manifold edge are reported", "[io][checks]") {
  // Three triangles on the edge 0-1 (a fin), and a collinear sliver.
  MeshAsset m;
  m.name = "fin";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0}, {0.5f, 0, 1}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}};
  m.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4, 5, 6, 7};
  const MeshReport r = checkMesh(m);
  CHECK(r.faces == 4);
  CHECK(r.degenerateFaces == 1);
  CHECK(r.nonManifoldEdges == 1);
  CHECK(r.refusedFaces == 1);  // OpenMesh cannot link a third face to one edge
  CHECK_FALSE(r.watertight());
  // Every vertex still gets a normal but the sliver's, which has no direction.
  const std::vector<glm::vec3> n = computeVertexNormals(m);
  CHECK(glm::length(n[4]) == Approx(1.0f));
  CHECK(n[6] == glm::vec3(0.0f));
}

TEST_CASE("Computed normals of a closed sphere point outward", "[io][checks]") {
  const glm::vec3 center(1.0f, -2.0f, 0.5f);
  const MeshAsset sphere = makeUvSphereMesh(center, 3.0f, 16, 32);
  const MeshReport r = checkMesh(sphere);
  CHECK(r.watertight());
  CHECK(r.degenerateFaces == 0);
  const std::vector<glm::vec3> normals = computeVertexNormals(sphere);
  REQUIRE(normals.size() == sphere.positions.size());
  for (std::size_t v = 0; v < normals.size(); ++v) {
    INFO("vertex " << v);
    CHECK(glm::length(normals[v]) == Approx(1.0f));
    CHECK(glm::dot(normals[v], glm::normalize(sphere.positions[v] - center)) > 0.98f);
  }
}

TEST_CASE("Normals of faces whose cross product overflows are zero, never NaN", "[io][checks][input]") {
  // Two triangles sharing an edge: one at everyday size, one with a corner
  // at 2e31, whose edge vectors' cross product overflows to inf - inf. The
  // vertices only the overflowing face touches get no normal; the others
  // keep the unit normal of the small face (+z, counter-clockwise).
  MeshAsset mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2e31f, 3e31f, 2e31f}};
  mesh.indices = {0, 1, 2, 1, 3, 2};
  const std::vector<glm::vec3> normals = computeVertexNormals(mesh);
  REQUIRE(normals.size() == 4);
  CHECK(normals[0] == glm::vec3(0.0f, 0.0f, 1.0f));
  CHECK(normals[3] == glm::vec3(0.0f));
  for (const glm::vec3& n : normals) {
    INFO(n.x << " " << n.y << " " << n.z);
    CHECK((n == glm::vec3(0.0f) || std::abs(glm::length(n) - 1.0f) < 1e-5f));
  }
  // The import that computes missing normals therefore accepts such a mesh.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2e31 3e31 2e31\nf 1 2 3\nf 2 4 3\n";
  const MeshAsset imported = importMeshFromMemory(std::as_bytes(std::span(obj)), "huge.obj");
  CHECK(imported.triangleCount() == 2);
}
