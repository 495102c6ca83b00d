#include "io/mesh_checks.h"

#include <mutex>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "math/float_util.h"

namespace hgrid {

namespace {

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;

bool hasRepeatedVertex(const std::uint32_t* i) { return i[0] == i[1] || i[1] == i[2] || i[0] == i[2]; }

// A face whose vertices coincide, or whose area is below rounding of its
// longest edge (sin of its widest angle under ~1e-6): collinear in float.
bool isDegenerate(const MeshAsset& mesh, std::size_t face) {
  const std::uint32_t* i = &mesh.indices[3 * face];
  if (hasRepeatedVertex(i)) return true;
  const glm::vec3 &a = mesh.positions[i[0]], &b = mesh.positions[i[1]], &c = mesh.positions[i[2]];
  const float longest = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
  return glm::length(glm::cross(b - a, c - a)) <= 1e-6f * longest;
}

// The mesh in OpenMesh's half-edge kernel, vertex i = handle i. Faces with a
// repeated vertex are skipped (they have no edges to link); faces OpenMesh
// refuses are listed in `refused`.
struct HalfEdgeMesh {
  OmMesh mesh;
  std::vector<std::size_t> refused;
};

HalfEdgeMesh toHalfEdgeMesh(const MeshAsset& asset) {
  // OpenMesh prints "complex edge" to omerr for each refused face; the report
  // counts them instead, so its chatter is off for the whole program.
  static std::once_flag quiet;
  std::call_once(quiet, [] { omerr().disable(); });

  HalfEdgeMesh out;
  out.mesh.reserve(asset.positions.size(), asset.indices.size() / 2, asset.triangleCount());
  for (const glm::vec3& p : asset.positions) out.mesh.add_vertex(OmMesh::Point(p.x, p.y, p.z));
  for (std::size_t f = 0; f < asset.triangleCount(); ++f) {
    const std::uint32_t* i = &asset.indices[3 * f];
    if (hasRepeatedVertex(i)) continue;
    const OmMesh::FaceHandle fh =
        out.mesh.add_face(OmMesh::VertexHandle(int(i[0])), OmMesh::VertexHandle(int(i[1])),
                          OmMesh::VertexHandle(int(i[2])));
    if (!fh.is_valid()) out.refused.push_back(f);
  }
  return out;
}

glm::vec3 faceNormal(const MeshAsset& mesh, std::size_t face) {
  const Triangle t = mesh.triangle(face);
  const glm::vec3 n = glm::cross(t.v1 - t.v0, t.v2 - t.v0);
  const float length = glm::length(n);
  return length > 0.0f ? n / length : glm::vec3(0.0f);
}

}  // namespace

MeshReport checkMesh(const MeshAsset& mesh) {
  MeshReport r;
  r.vertices = mesh.positions.size();
  r.faces = mesh.triangleCount();

  // Faces per undirected edge, straight from the index list: exact whatever
  // OpenMesh later accepts.
  std::unordered_map<std::uint64_t, std::uint32_t> facesPerEdge;
  facesPerEdge.reserve(mesh.indices.size());
  for (std::size_t f = 0; f < r.faces; ++f) {
    if (isDegenerate(mesh, f)) ++r.degenerateFaces;
    const std::uint32_t* i = &mesh.indices[3 * f];
    if (hasRepeatedVertex(i)) continue;
    for (int e = 0; e < 3; ++e) {
      const std::uint64_t a = i[e], b = i[(e + 1) % 3];
      ++facesPerEdge[std::min(a, b) << 32 | std::max(a, b)];
    }
  }
  r.edges = facesPerEdge.size();
  for (const auto& [edge, count] : facesPerEdge) {
    if (count == 1) ++r.boundaryEdges;
    if (count > 2) ++r.nonManifoldEdges;
  }

  const HalfEdgeMesh he = toHalfEdgeMesh(mesh);
  r.refusedFaces = he.refused.size();
  for (const OmMesh::VertexHandle vh : he.mesh.vertices())
    if (!he.mesh.is_isolated(vh) && !he.mesh.is_manifold(vh)) ++r.nonManifoldVertices;
  return r;
}

std::vector<glm::vec3> computeVertexNormals(const MeshAsset& mesh) {
  HalfEdgeMesh he = toHalfEdgeMesh(mesh);
  he.mesh.request_face_normals();
  he.mesh.request_vertex_normals();
  he.mesh.update_normals();

  std::vector<glm::vec3> normals(mesh.positions.size());
  for (std::size_t v = 0; v < normals.size(); ++v) {
    const OmMesh::Normal& n = he.mesh.normal(OmMesh::VertexHandle(int(v)));
    // Faces with coordinates near the float range overflow OpenMesh's cross
    // products into NaN (fuzz_mesh found it): no usable face, as documented.
    const glm::vec3 normal(n[0], n[1], n[2]);
    normals[v] = isFinite(normal) ? normal : glm::vec3(0.0f);
  }
  // A vertex used only by faces OpenMesh refused has no normal yet: take the
  // mean of those faces' normals, so a non-manifold fin still shades.
  std::vector<glm::vec3> fallback(normals.size(), glm::vec3(0.0f));
  for (const std::size_t f : he.refused)
    for (int k = 0; k < 3; ++k) fallback[mesh.indices[3 * f + k]] += faceNormal(mesh, f);
  for (std::size_t v = 0; v < normals.size(); ++v) {
    const float length = glm::length(fallback[v]);
    if (normals[v] == glm::vec3(0.0f) && length > 0.0f) normals[v] = fallback[v] / length;
  }
  return normals;
}

}  // namespace hgrid
