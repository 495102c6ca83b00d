// Mesh checks and shading normals through OpenMesh (design.md, "io/"): the
// validation report `hgrid info` shows for each mesh (degenerate faces,
// boundary edges, non-manifold edges and vertices), and area-independent
// vertex normals for files that carry none. OpenMesh's half-edge kernel
// refuses a face that would make an edge or vertex non-manifold; those
// refused faces are counted, not lost silently, and the non-manifold edges
// (more than two faces) are also counted directly from the index list, so the
// report is exact whatever OpenMesh accepted.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/mesh_asset.h"

namespace hgrid {

struct MeshReport {
  std::uint64_t vertices = 0;
  std::uint64_t faces = 0;
  std::uint64_t edges = 0;                // distinct undirected edges
  std::uint64_t degenerateFaces = 0;      // zero area, or a vertex repeated
  std::uint64_t boundaryEdges = 0;        // edges of exactly one face
  std::uint64_t nonManifoldEdges = 0;     // edges of more than two faces
  std::uint64_t nonManifoldVertices = 0;  // vertices whose faces are not one fan (in OpenMesh's mesh)
  std::uint64_t refusedFaces = 0;         // faces OpenMesh could not add (non-manifold or flipped)

  bool watertight() const { return boundaryEdges == 0 && nonManifoldEdges == 0 && refusedFaces == 0; }
};

MeshReport checkMesh(const MeshAsset& mesh);

// One unit normal per position: the mean of the unit normals of the faces
// around it, oriented by the triangles' winding (counter-clockwise seen from
// outside). A vertex no usable face touches gets (0, 0, 0), which a shader
// reads as "use the geometric normal".
std::vector<glm::vec3> computeVertexNormals(const MeshAsset& mesh);

}  // namespace hgrid
