#include "geometry/mesh_asset.h"

#include <cmath>
#include <numbers>
#include <string>

#include "geometry/input_check.h"

namespace hgrid {

Aabb MeshAsset::bounds() const {
  Aabb b;
  for (const glm::vec3& p : positions) b.extend(p);
  return b;
}

void validateMesh(const MeshAsset& mesh) {
  const std::string label = "mesh '" + mesh.name + "'";
  if (mesh.indices.size() % 3 != 0)
    throw InvalidGeometry(label + ": index count " + std::to_string(mesh.indices.size()) +
                          " is not a multiple of 3");
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    requireFinite(mesh.positions[i], label + " vertex " + std::to_string(i));
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
    throw InvalidGeometry(label + ": " + std::to_string(mesh.normals.size()) + " normals for " +
                          std::to_string(mesh.positions.size()) + " vertices");
  for (std::size_t i = 0; i < mesh.normals.size(); ++i)
    requireFinite(mesh.normals[i], label + " normal " + std::to_string(i));
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= mesh.positions.size())
      throw InvalidGeometry(label + ": triangle " + std::to_string(i / 3) + " uses vertex " +
                            std::to_string(mesh.indices[i]) + " of " + std::to_string(mesh.positions.size()));
}

MeshAsset makeUvSphereMesh(const glm::vec3& center, float radius, int rings, int segments) {
  MeshAsset m;
  m.name = "uv-sphere";
  const float pi = std::numbers::pi_v<float>;
  // Poles are single vertices, so the mesh is closed with no slivers at the top.
  m.positions.push_back(center + glm::vec3(0.0f, 0.0f, radius));
  for (int r = 1; r < rings; ++r) {
    const float theta = pi * float(r) / float(rings);
    for (int s = 0; s < segments; ++s) {
      const float phi = 2.0f * pi * float(s) / float(segments);
      m.positions.push_back(center + radius * glm::vec3(std::sin(theta) * std::cos(phi),
                                                        std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  m.positions.push_back(center - glm::vec3(0.0f, 0.0f, radius));
  const auto ring = [&](int r, int s) { return std::uint32_t(1 + (r - 1) * segments + (s % segments)); };
  const auto south = std::uint32_t(m.positions.size() - 1);
  for (int s = 0; s < segments; ++s) m.indices.insert(m.indices.end(), {0u, ring(1, s), ring(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      m.indices.insert(m.indices.end(), {ring(r, s), ring(r + 1, s), ring(r + 1, s + 1), ring(r, s),
                                         ring(r + 1, s + 1), ring(r, s + 1)});
  for (int s = 0; s < segments; ++s)
    m.indices.insert(m.indices.end(), {ring(rings - 1, s), south, ring(rings - 1, s + 1)});
  return m;
}

MeshAsset makeBoxMesh(const Aabb& box) {
  MeshAsset m;
  m.name = "box";
  // Corner i takes hi on axis k when bit k of i is set.
  for (std::uint32_t i = 0; i < 8; ++i)
    m.positions.push_back(
        {(i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y, (i & 4) ? box.hi.z : box.lo.z});
  // Each face's corners counter-clockwise from outside: -x, +x, -y, +y, -z, +z.
  constexpr std::uint32_t kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                          {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : kFaces) m.indices.insert(m.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
  return m;
}

}  // namespace hgrid
