// A mesh asset with its own static, object-space BVH (the bottom level of a
// two-level structure). A mesh instance in the world is one object whose rays
// are moved into object space and tested against this BLAS, so moving or
// scaling a 100k-triangle mesh is one constant-time update of the world.
#pragma once

#include <memory>

#include "accel/bvh_tree.h"
#include "geometry/hit.h"
#include "geometry/mesh_asset.h"

namespace hgrid {

class MeshBlas {
 public:
  // Validates the mesh (throws InvalidGeometry) and builds its BVH.
  explicit MeshBlas(MeshAsset mesh);

  const MeshAsset& mesh() const { return m_mesh; }
  const Aabb& bounds() const { return m_bounds; }
  std::size_t memoryBytes() const;

  // Closest hit in (tMin, tMax) of an object-space ray; fills t, primitive, u, v.
  bool intersect(const TraceRay& ray, float tMin, float tMax, Hit& hit, TraversalCounters* counters) const;
  bool occluded(const TraceRay& ray, float tMin, float tMax) const;

 private:
  MeshAsset m_mesh;
  Aabb m_bounds;
  BvhTree m_tree;
};

using MeshBlasPtr = std::shared_ptr<const MeshBlas>;

}  // namespace hgrid
