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
#pragma once

#include <memory>
#include <vector>

#include "accel/wide_bvh.h"
#include "geometry/hit.h"
#include "geometry/mesh_asset.h"
#include "geometry/triangle_packet.h"

namespace hgrid {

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

 private:
  MeshAsset m_mesh;
  Aabb m_bounds;
  WideBvh m_bvh;
  std::vector<TrianglePacket> m_packets;   // leaves' triangles in leaf order, a leaf's last packet padded
  std::vector<std::uint32_t> m_packetIds;  // per lane: the mesh's triangle index
};

using MeshBlasPtr = std::shared_ptr<const MeshBlas>;

}  // namespace hgrid
