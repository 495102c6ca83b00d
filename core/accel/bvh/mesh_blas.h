// A mesh asset with its own static, object-space BVH (the bottom level of a
// two-level structure). A mesh instance in the world is one object whose rays
// are moved into object space and tested against this BLAS, so moving or
// scaling a 100k-triangle mesh is one constant-time update of the world.
//
// The BVH is the binary SAH tree collapsed to 4-wide nodes (wide_bvh.h). The
// triangles' vertices are copied out of the indexed mesh in the order the
// leaves reference them, four to a packet (geometry/triangle_packet.h), so a
// leaf is one contiguous run of packets tested four triangles at a time and a
// ray reads no index array. They are the mesh's own floats and the packet
// test is the scalar watertight test lane for lane, with the triangles of a
// leaf accepted in leaf order as one scalar test after another would, so the
// answers are exactly those of intersectTriangle on the indexed mesh.
//
// Coherent rays (a grid packet's, wrapped_grid_packets.cpp) can also walk
// the BVH together (intersectPacket, occludedPacket: wide_bvh_packet.h, in
// mesh_blas_packet.cpp). Each ray tests the leaves its own slab tests enter,
// lanes in leaf order against its best hit so far, but the packet's order of
// leaves is not the ray's own: where two triangles are hit within the
// near-tie margin (nearTieBound, ray_packet.h; a ray through a shared edge
// hits both) the order of tests decides, so such a ray reports the nearer
// as its runner-up and its caller lets the single-ray walk answer it.
#pragma once

#include <algorithm>
#include <memory>
#include <span>
#include <vector>

#include "accel/bvh/mesh_blas_ptr.h"
#include "accel/ray_packet.h"
#include "accel/bvh/wide_bvh.h"
#include "accel/bvh/wide_bvh_traversal.h"
#include "geometry/hit.h"
#include "geometry/mesh_asset.h"
#include "geometry/triangle_packet.h"

namespace hgrid {

// One ray of a packet for MeshBlas::intersectPacket / occludedPacket: the
// object-space ray with the kernels' per-ray constants, its interval and,
// for closest hits, its answer.
struct BlasPacketRay {
  BlasPacketRay(const Ray& objectRay, float from, float to)
      : ray(objectRay), wide(ray), lanes(ray), tMin(from), tMax(to), bound(to) {}

  // A hit of the mesh: the best so far moves to the runner-up, or it is one.
  void offer(const TriangleHit& th, std::uint32_t triangle) {
    if (found && !(th.t < hit.t)) {
      runnerUp = std::min(runnerUp, th.t);
      return;
    }
    if (found) runnerUp = std::min(runnerUp, hit.t);
    hit = th;
    primitive = triangle;
    found = true;
    bound = nearTieBound(th.t, tMax);
  }
  // Another hit within the margin of the best: the order of tests decides.
  bool nearTie() const { return found && runnerUp < bound; }
  // The best hit as a hit of object id.
  Hit hitOf(GeometryId id) const { return {hit.t, id, primitive, hit.u, hit.v}; }

  TraceRay ray;
  WideRay wide;
  PacketRay lanes;
  float tMin, tMax;
  // Closest hits: the kernels' limit (tMax, then the near-tie bound of the
  // best hit), the best hit and its triangle, and the nearest other hit
  // seen below the bound (kInfinity when none).
  float bound;
  bool found = false;
  TriangleHit hit;
  std::uint32_t primitive = 0;
  float runnerUp = kInfinity;
};

class MeshBlas {
 public:
  // Validates the mesh (throws InvalidGeometry) and builds its BVH.
  explicit MeshBlas(MeshAsset mesh);

  const MeshAsset& mesh() const { return m_mesh; }
  const Aabb& bounds() const { return m_bounds; }
  const WideBvh& bvh() const { return m_bvh; }
  // The mesh, its BVH and the triangle packets.
  std::size_t memoryBytes() const;

  // Closest hit in (tMin, tMax) of an object-space ray; fills t, primitive, u, v.
  bool intersect(const TraceRay& ray, float tMin, float tMax, Hit& hit, TraversalCounters* counters) const;
  bool occluded(const TraceRay& ray, float tMin, float tMax) const;
  // Up to kMaxPacketRays rays through the BVH together: each ray's closest
  // hit within (tMin, tMax) is intersect()'s unless nearTie(); each blocked
  // ray's bit (its index in `rays`) is set in occludedPacket()'s answer
  // exactly when occluded() says so.
  void intersectPacket(std::span<BlasPacketRay> rays) const;
  RayMask occludedPacket(std::span<const BlasPacketRay> rays) const;

 private:
  // The lanes of a leaf's packet k that hold its triangles.
  static int leafPacketLanes(std::uint32_t count, std::uint32_t k) {
    constexpr auto kLanes = std::uint32_t(TrianglePacket::kLanes);
    const std::uint32_t left = count - k * kLanes;
    return left >= kLanes ? (1 << kLanes) - 1 : (1 << left) - 1;
  }

  MeshAsset m_mesh;
  Aabb m_bounds;
  WideBvh m_bvh;
  std::vector<TrianglePacket> m_packets;   // leaves' triangles in leaf order, a leaf's last packet padded
  std::vector<std::uint32_t> m_packetIds;  // per lane: the mesh's triangle index
};

}  // namespace hgrid
