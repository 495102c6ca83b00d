#include "accel/mesh_blas.h"

#include <vector>

namespace hgrid {

MeshBlas::MeshBlas(MeshAsset mesh) : m_mesh(std::move(mesh)) {
  validateMesh(m_mesh);
  std::vector<Aabb> boxes(m_mesh.triangleCount());
  for (std::size_t i = 0; i < boxes.size(); ++i) boxes[i] = m_mesh.triangle(i).bounds();
  m_tree.build(boxes);
  m_bounds = m_tree.empty() ? Aabb{} : m_tree.bounds();
}

std::size_t MeshBlas::memoryBytes() const {
  return m_tree.memoryBytes() + m_mesh.positions.capacity() * sizeof(glm::vec3) +
         m_mesh.indices.capacity() * sizeof(std::uint32_t);
}

bool MeshBlas::intersect(const TraceRay& ray, float tMin, float tMax, Hit& hit,
                         TraversalCounters* counters) const {
  const auto& pos = m_mesh.positions;
  const auto& idx = m_mesh.indices;
  return m_tree.closestHit(
      ray, tMin, tMax,
      [&](std::uint32_t tri, float& tBest) {
        TriangleHit th;
        if (!intersectTriangle(pos[idx[3 * tri]], pos[idx[3 * tri + 1]], pos[idx[3 * tri + 2]], ray, tMin, tBest,
                               th))
          return false;
        tBest = th.t;
        hit.t = th.t;
        hit.u = th.u;
        hit.v = th.v;
        hit.primitive = tri;
        return true;
      },
      counters);
}

bool MeshBlas::occluded(const TraceRay& ray, float tMin, float tMax) const {
  const auto& pos = m_mesh.positions;
  const auto& idx = m_mesh.indices;
  return m_tree.anyHit(ray, tMin, tMax, [&](std::uint32_t tri) {
    TriangleHit th;
    return intersectTriangle(pos[idx[3 * tri]], pos[idx[3 * tri + 1]], pos[idx[3 * tri + 2]], ray, tMin, tMax, th);
  });
}

}  // namespace hgrid
