#include "accel/bvh/mesh_blas.h"

#include <algorithm>
#include <bit>

#include "accel/bvh/wide_bvh_traversal.h"

namespace hgrid {

namespace {

constexpr auto kLanes = std::uint32_t(TrianglePacket::kLanes);

}  // namespace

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
  m_bvh.relocateLeaves([&](std::uint32_t first, std::uint32_t count) {
    const auto packet = std::uint32_t(m_packets.size());
    for (std::uint32_t k = 0; k < count; k += kLanes) {
      TrianglePacket& p = m_packets.emplace_back();
      for (std::uint32_t lane = 0; lane < kLanes; ++lane) {
        // Padding lanes repeat the leaf's last triangle: real numbers, masked out.
        const std::uint32_t tri = order[first + std::min(k + lane, count - 1)];
        p.set(int(lane), m_mesh.triangle(tri));
        m_packetIds.push_back(tri);
      }
    }
    return packet;
  });
  m_packets.shrink_to_fit();
  m_packetIds.shrink_to_fit();
}

std::size_t MeshBlas::memoryBytes() const {
  return m_bvh.memoryBytes() + m_packets.capacity() * sizeof(TrianglePacket) +
         m_packetIds.capacity() * sizeof(std::uint32_t) + m_mesh.positions.capacity() * sizeof(glm::vec3) +
         m_mesh.indices.capacity() * sizeof(std::uint32_t);
}

bool MeshBlas::intersect(const TraceRay& ray, float tMin, float tMax, Hit& hit,
                         TraversalCounters* counters) const {
  const PacketRay packetRay(ray);
  return wideClosestHit(
      m_bvh, ray, tMin, tMax,
      [&](std::uint32_t first, std::uint32_t count, float& tBest) {
        bool found = false;
        for (std::uint32_t k = 0; k * kLanes < count; ++k) {
          const TrianglePacket& p = m_packets[first + k];
          PacketHits h;
          intersectTrianglePacket(p, packetRay, tMin, tBest, leafPacketLanes(count, k), h);
          // Lanes in leaf order, each against the best hit so far: what one
          // scalar test after another would accept.
          for (int todo = h.hit | h.fallback; todo != 0; todo &= todo - 1) {
            const int lane = std::countr_zero(unsigned(todo));
            TriangleHit th;
            if ((h.fallback >> lane) & 1) {
              if (!intersectTriangle(p.get(lane), ray, tMin, tBest, th)) continue;
            } else {
              if (!packetHitBefore(h, lane, tBest)) continue;
              th = {h.t[lane], h.u[lane], h.v[lane]};
            }
            tBest = th.t;
            hit.t = th.t;
            hit.u = th.u;
            hit.v = th.v;
            hit.primitive = m_packetIds[(first + k) * kLanes + std::uint32_t(lane)];
            found = true;
          }
        }
        return found;
      },
      counters);
}

bool MeshBlas::occluded(const TraceRay& ray, float tMin, float tMax) const {
  const PacketRay packetRay(ray);
  return wideAnyHit(m_bvh, ray, tMin, tMax, [&](std::uint32_t first, std::uint32_t count) {
    for (std::uint32_t k = 0; k * kLanes < count; ++k) {
      const TrianglePacket& p = m_packets[first + k];
      PacketHits h;
      intersectTrianglePacket(p, packetRay, tMin, tMax, leafPacketLanes(count, k), h);
      if (h.hit != 0) return true;
      for (int todo = h.fallback; todo != 0; todo &= todo - 1) {
        TriangleHit th;
        if (intersectTriangle(p.get(std::countr_zero(unsigned(todo))), ray, tMin, tMax, th)) return true;
      }
    }
    return false;
  });
}

}  // namespace hgrid
