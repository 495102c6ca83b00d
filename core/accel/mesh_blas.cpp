#include "accel/mesh_blas.h"

#include "accel/wide_bvh_traversal.h"

namespace hgrid {

MeshBlas::MeshBlas(MeshAsset mesh) : m_mesh(std::move(mesh)) {
  validateMesh(m_mesh);
  std::vector<Aabb> boxes(m_mesh.triangleCount());
  for (std::size_t i = 0; i < boxes.size(); ++i) boxes[i] = m_mesh.triangle(i).bounds();
  // The binary tree is the builder; only its collapsed form is kept.
  BvhTree tree;
  tree.build(boxes);
  m_bounds = tree.empty() ? Aabb{} : tree.bounds();
  m_bvh = WideBvh(tree);
  const std::span<const std::uint32_t> order = tree.primitiveOrder();
  m_leafTriangleIds.assign(order.begin(), order.end());
  m_leafTriangles.reserve(order.size());
  for (std::uint32_t tri : order) m_leafTriangles.push_back(m_mesh.triangle(tri));
}

std::size_t MeshBlas::memoryBytes() const {
  return m_bvh.memoryBytes() + m_leafTriangles.capacity() * sizeof(Triangle) +
         m_leafTriangleIds.capacity() * sizeof(std::uint32_t) + m_mesh.positions.capacity() * sizeof(glm::vec3) +
         m_mesh.indices.capacity() * sizeof(std::uint32_t);
}

bool MeshBlas::intersect(const TraceRay& ray, float tMin, float tMax, Hit& hit,
                         TraversalCounters* counters) const {
  const Triangle* tris = m_leafTriangles.data();
  return wideClosestHit(
      m_bvh, ray, tMin, tMax,
      [&](std::uint32_t position, float& tBest) {
        TriangleHit th;
        if (!intersectTriangle(tris[position], ray, tMin, tBest, th)) return false;
        tBest = th.t;
        hit.t = th.t;
        hit.u = th.u;
        hit.v = th.v;
        hit.primitive = m_leafTriangleIds[position];
        return true;
      },
      counters);
}

bool MeshBlas::occluded(const TraceRay& ray, float tMin, float tMax) const {
  const Triangle* tris = m_leafTriangles.data();
  return wideAnyHit(m_bvh, ray, tMin, tMax, [&](std::uint32_t position) {
    TriangleHit th;
    return intersectTriangle(tris[position], ray, tMin, tMax, th);
  });
}

}  // namespace hgrid
