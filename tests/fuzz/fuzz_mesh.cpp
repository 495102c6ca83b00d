// Fuzz target: mesh import (core/io/mesh_import.h, Assimp) and the OpenMesh
// checks and normals (core/io/mesh_checks.h) on the bytes of a mesh file.
// The first byte picks the format (kFormats[byte % count], the extension the
// import is told), the rest is the file, read from memory by the same code
// as a file on disk. A file is imported or refused with an ImportError; an
// imported mesh must be what the import promises (valid: finite positions,
// indices in range) and its report and normals must be consistent with it
// (counts within their bounds, one normal per position, each zero or unit),
// or the target aborts.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include <glm/geometric.hpp>

#include "fuzz_support.h"
#include "geometry/input_check.h"
#include "geometry/mesh_asset.h"
#include "io/mesh_checks.h"
#include "io/mesh_import.h"

namespace {

using hgrid::fuzz::fail;

// The formats the studio imports (design.md, "io/"), and a few more Assimp reads. The
// index is the seed corpus's first byte (make_mesh_seeds.py writes them).
constexpr const char* kFormats[] = {"obj", "ply", "stl", "off", "gltf", "glb", "fbx", "dae", "3ds", "x"};
constexpr std::size_t kFormatCount = std::size(kFormats);

void checkReport(const hgrid::MeshAsset& mesh, const hgrid::MeshReport& r) {
  if (r.vertices != mesh.positions.size()) fail("checkMesh: vertex count differs from the mesh's");
  if (r.faces != mesh.triangleCount()) fail("checkMesh: face count differs from the mesh's");
  if (r.edges > 3 * r.faces) fail("checkMesh: more edges than three per face");
  if (r.boundaryEdges + r.nonManifoldEdges > r.edges) fail("checkMesh: more boundary and non-manifold edges than edges");
  if (r.degenerateFaces > r.faces || r.refusedFaces > r.faces) fail("checkMesh: more degenerate or refused faces than faces");
  if (r.nonManifoldVertices > r.vertices) fail("checkMesh: more non-manifold vertices than vertices");
}

void checkNormals(const hgrid::MeshAsset& mesh, std::span<const glm::vec3> normals) {
  if (normals.size() != mesh.positions.size()) fail("computeVertexNormals: not one normal per position");
  for (std::size_t v = 0; v < normals.size(); ++v) {
    const glm::vec3 n = normals[v], p = mesh.positions[v];
    const float length = glm::length(n);
    if (!(length == 0.0f || std::fabs(length - 1.0f) < 1e-3f))
      fail("computeVertexNormals: normal (" + std::to_string(n.x) + ", " + std::to_string(n.y) + ", " +
           std::to_string(n.z) + ") of vertex " + std::to_string(v) + " at (" + std::to_string(p.x) + ", " +
           std::to_string(p.y) + ", " + std::to_string(p.z) + ") is neither zero nor unit");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hgrid::fuzz::setUpOnce();
  if (size == 0) return 0;
  const std::string name = std::string("fuzz.") + kFormats[data[0] % kFormatCount];
  const auto bytes = std::as_bytes(std::span(data + 1, size - 1));
  hgrid::MeshAsset mesh;
  try {
    mesh = hgrid::importMeshFromMemory(bytes, name);
  } catch (const hgrid::ImportError&) {
    return 0;  // refused, naming the file: what a bad file gets
  }
  try {
    hgrid::validateMesh(mesh);
  } catch (const hgrid::InvalidGeometry& e) {
    fail(std::string("an imported mesh is not valid: ") + e.what());
  }
  checkReport(mesh, hgrid::checkMesh(mesh));
  checkNormals(mesh, hgrid::computeVertexNormals(mesh));
  return 0;
}
