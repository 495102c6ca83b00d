// A triangle mesh as flat arrays: positions, and three vertex indices per
// triangle. Shared, immutable once built, and instanced any number of times
// (see accel/bvh/mesh_blas.h for its object-space acceleration structure).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/triangle.h"
#include "math/aabb.h"

namespace hgrid {

struct MeshAsset {
  std::string name;
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices;  // 3 per triangle
  // Optional shading normals, one per position (unit length), or empty. The
  // importer fills them from the file or computes them (io/mesh_checks.h);
  // intersection never reads them.
  std::vector<glm::vec3> normals;

  std::size_t triangleCount() const { return indices.size() / 3; }
  Triangle triangle(std::size_t i) const {
    return {positions[indices[3 * i]], positions[indices[3 * i + 1]], positions[indices[3 * i + 2]]};
  }
  Aabb bounds() const;
};

// Checks a mesh that came from outside: finite positions, indices in range,
// a whole number of triangles. Throws InvalidGeometry naming the mesh and the
// first bad element.
void validateMesh(const MeshAsset& mesh);

// A closed UV sphere of the given tessellation, for tests of watertightness
// and as a built-in mesh. Shared vertices, so neighbours share exact edges.
MeshAsset makeUvSphereMesh(const glm::vec3& center, float radius, int rings, int segments);

// The box as a closed mesh of 12 triangles over its 8 corners, each wound
// counter-clockwise seen from outside (geometric normals point out).
MeshAsset makeBoxMesh(const Aabb& box);

}  // namespace hgrid
