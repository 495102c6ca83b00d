// MeshBlas's packet entry points: the rays of a packet through the BVH
// together (wide_bvh_packet.h), leaves tested ray by ray with the 4-triangle
// packet kernel of the single-ray path. A leaf's triangle packets are loaded
// once and tested against each ray in turn; per ray the lanes are taken in
// leaf order against its best hit so far, as MeshBlas::intersect takes them,
// but each kernel runs up to the ray's near-tie bound rather than its best
// hit, so every hit within the margin beyond the best is seen (the
// runner-up; see mesh_blas.h).
#include <bit>

#include "accel/bvh/mesh_blas.h"
#include "accel/bvh/wide_bvh_packet.h"

namespace hgrid {

namespace {

using Lanes = lanes_sse2::Lanes;
constexpr auto kLanes = std::uint32_t(TrianglePacket::kLanes);


// A triangle packet's coordinates in registers, loaded once for all rays.
struct LoadedPacket {
  Lanes::F v[3][3];
  explicit LoadedPacket(const TrianglePacket& p) {
    for (int vertex = 0; vertex < 3; ++vertex)
      for (int a = 0; a < 3; ++a) v[vertex][a] = Lanes::load(p.v[vertex][a]);
  }
};

template <class Rays>
struct PacketQuery {
  Rays rays;
  const WideRay& wide(int i) const { return rays[std::size_t(i)].wide; }
  float tMin(int i) const { return rays[std::size_t(i)].tMin; }
};

}  // namespace

void MeshBlas::intersectPacket(std::span<BlasPacketRay> rays) const {
  struct Query : PacketQuery<std::span<BlasPacketRay>> {
    const MeshBlas& blas;
    float bound(int i) const { return rays[std::size_t(i)].bound; }
    void leaf(std::uint32_t first, std::uint32_t count, RayMask which) const {
      for (std::uint32_t k = 0; k * kLanes < count; ++k) {
        const TrianglePacket& p = blas.m_packets[first + k];
        const LoadedPacket loaded(p);
        const int lanes = leafPacketLanes(count, k);
        forEachRay(which, [&](int i) {
          BlasPacketRay& r = rays[std::size_t(i)];
          PacketHits h;
          intersectTriangleLanes<Lanes>(loaded.v, r.lanes, r.tMin, r.bound, lanes, h);
          for (int todo = h.hit | h.fallback; todo != 0; todo &= todo - 1) {
            const int lane = std::countr_zero(unsigned(todo));
            TriangleHit th;
            if ((h.fallback >> lane) & 1) {
              if (!intersectTriangle(p.get(lane), r.ray, r.tMin, r.bound, th)) continue;
            } else {
              th = {h.t[lane], h.u[lane], h.v[lane]};
            }
            r.offer(th, blas.m_packetIds[(first + k) * kLanes + std::uint32_t(lane)]);
          }
        });
      }
    }
  } query{{rays}, *this};
  widePacketClosestHit(m_bvh, firstRays(rays.size()), query);
}

RayMask MeshBlas::occludedPacket(std::span<const BlasPacketRay> rays) const {
  struct Query : PacketQuery<std::span<const BlasPacketRay>> {
    const MeshBlas& blas;
    float bound(int i) const { return rays[std::size_t(i)].tMax; }
    RayMask leaf(std::uint32_t first, std::uint32_t count, RayMask which) const {
      RayMask blocked = 0;
      for (std::uint32_t k = 0; k * kLanes < count && which != 0; ++k) {
        const TrianglePacket& p = blas.m_packets[first + k];
        const LoadedPacket loaded(p);
        const int lanes = leafPacketLanes(count, k);
        forEachRay(which, [&](int i) {
          const BlasPacketRay& r = rays[std::size_t(i)];
          PacketHits h;
          intersectTriangleLanes<Lanes>(loaded.v, r.lanes, r.tMin, r.tMax, lanes, h);
          bool hit = h.hit != 0;
          for (int todo = h.fallback; !hit && todo != 0; todo &= todo - 1) {
            TriangleHit th;
            hit = intersectTriangle(p.get(std::countr_zero(unsigned(todo))), r.ray, r.tMin, r.tMax, th);
          }
          if (hit) blocked |= RayMask(1) << i;
        });
        which &= ~blocked;
      }
      return blocked;
    }
  } query{{rays}, *this};
  return widePacketAnyHit(m_bvh, firstRays(rays.size()), query);
}

}  // namespace hgrid
