// The objects every acceleration structure indexes: spheres, triangles and
// mesh instances, each under a stable ObjectId that is never reused. The
// structures store ids; intersecting an object goes through here. Edits
// change an object here first, then tell the structures which id changed.
//
// What a ray test reads is kept apart from the Shape variant (128 bytes, a
// mesh instance's matrices included): a 48-byte hot record per id holding the
// kind and a sphere's centre and radius or a triangle's vertices, written by
// the same store() that writes the shape, so it is in step in O(1) per edit.
// The tests are inline, dispatched on the record's kind: a grid's innermost
// loop makes no call and reads no variant; only a mesh instance goes on to
// its cold out-of-line path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <variant>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "accel/bvh_tree.h"
#include "accel/mesh_blas.h"
#include "accel/traversal_counters.h"
#include "geometry/hit.h"
#include "geometry/shape_kind.h"
#include "geometry/sphere.h"
#include "geometry/sphere_batch.h"
#include "geometry/triangle.h"

namespace hgrid {

// A placed copy of a mesh asset: object-to-world affine transform.
struct MeshInstance {
  MeshBlasPtr blas;
  glm::mat4 objectToWorld{1.0f};
  glm::mat3 normalToWorld{1.0f};  // inverse transpose of objectToWorld's linear part
};

// Throws InvalidGeometry for a null mesh or a non-finite/singular transform.
MeshInstance makeMeshInstance(MeshBlasPtr blas, const glm::mat4& objectToWorld);

using Shape = std::variant<Sphere, Triangle, MeshInstance>;  // in ShapeKind order
static_assert(std::is_same_v<std::variant_alternative_t<std::size_t(ShapeKind::Mesh), Shape>, MeshInstance>);

// One object as the ray tests see it (see the file comment).
struct alignas(16) HotShape {
  glm::vec3 p0{0.0f};  // sphere: centre; triangle: v0
  float radius = 0.0f;  // sphere only
  glm::vec3 p1{0.0f};  // triangle: v1
  ShapeKind kind = ShapeKind::Sphere;
  glm::vec3 p2{0.0f};  // triangle: v2
};
static_assert(sizeof(HotShape) == 48);

class SceneGeometry {
 public:
  // Both throw InvalidGeometry, changing nothing, for bounds past the float range.
  ObjectId add(Shape shape);
  void set(ObjectId id, Shape shape);  // move, scale, replace
  void remove(ObjectId id);

  bool alive(ObjectId id) const { return id < m_alive.size() && m_alive[id]; }
  // One past the largest id ever handed out: per-object tables size to this.
  std::size_t idCapacity() const { return m_alive.size(); }
  std::size_t liveCount() const { return m_liveCount; }
  std::vector<ObjectId> liveIds() const;

  ShapeKind kind(ObjectId id) const { return ShapeKind(m_shapes[id].index()); }
  const Shape& shape(ObjectId id) const { return m_shapes[id]; }
  const HotShape& hot(ObjectId id) const { return m_hot[id]; }
  const Aabb& bounds(ObjectId id) const { return m_bounds[id]; }
  Aabb sceneBounds() const;  // of all live objects
  std::size_t triangleCount() const;  // triangles + mesh triangles of live objects

  // Closest hit of one object in (tMin, tMax); fills hit (object id included).
  bool intersect(ObjectId id, const TraceRay& ray, float tMin, float tMax, Hit& hit,
                 TraversalCounters* counters = nullptr) const {
    const HotShape& h = m_hot[id];
    switch (h.kind) {
      case ShapeKind::Sphere: {
        float t;
        if (!intersectSphere(h.p0, h.radius, ray.ray, tMin, tMax, t)) return false;
        hit = Hit{t, id, 0, 0.0f, 0.0f};
        return true;
      }
      case ShapeKind::Triangle: {
        TriangleHit th;
        if (!intersectTriangle(h.p0, h.p1, h.p2, ray, tMin, tMax, th)) return false;
        hit = Hit{th.t, id, 0, th.u, th.v};
        return true;
      }
      default:
        return intersectMesh(id, ray, tMin, tMax, hit, counters);
    }
  }
  bool occluded(ObjectId id, const TraceRay& ray, float tMin, float tMax) const {
    if (m_hot[id].kind == ShapeKind::Mesh) return occludedMesh(id, ray, tMin, tMax);
    Hit unused;
    return intersect(id, ray, tMin, tMax, unused);
  }

 private:
  void store(ObjectId id, Shape&& shape, const Aabb& bounds);
  bool intersectMesh(ObjectId id, const TraceRay& ray, float tMin, float tMax, Hit& hit,
                     TraversalCounters* counters) const;
  bool occludedMesh(ObjectId id, const TraceRay& ray, float tMin, float tMax) const;

  std::vector<HotShape> m_hot;  // per id, in step with m_shapes
  std::vector<Shape> m_shapes;
  std::vector<Aabb> m_bounds;
  std::vector<glm::mat4> m_worldToObject;  // used by mesh instances only
  std::vector<std::uint8_t> m_alive;
  std::size_t m_liveCount = 0;
};

Aabb shapeBounds(const Shape& shape);
// The same, but throws InvalidGeometry for bounds past the float range (a
// centre of 3e38 with a radius of 1e38): the grids' cell arithmetic must
// never see those.
Aabb checkedBounds(const Shape& shape);

// The running closest hit of one ray over candidate objects, each tested
// over (tMin, best so far): the inner step every structure shares. kCount
// says whether tests are counted (traversal_counters.h).
//
// Spheres are tested four at a time (sphere_batch.h): a sphere waits until
// three more have come or the answer is asked for. Each batch's lanes are
// tested over (tMin, best before the batch) and the closest of them wins,
// the first on equal t, which is what testing them one after the other
// gives. Other kinds are tested at once, so two different objects at
// exactly the same t may come out in the other order: a tie.
template <bool kCount = false>
class ClosestHitSearch {
 public:
  ClosestHitSearch(const SceneGeometry& geometry, const TraceRay& ray, TraversalCounters* counters)
      : m_geometry(geometry), m_ray(ray), m_batchRay(ray.ray), m_best(ray.ray.tMax), m_counters(counters) {}

  void test(ObjectId id) {
    if constexpr (kCount) ++m_counters->objectsTested;
    if (m_geometry.hot(id).kind == ShapeKind::Sphere) {
      m_pending[m_pendingCount++] = id;
      if (m_pendingCount == 4) testPendingSpheres();
      return;
    }
    Hit h;
    if (m_geometry.intersect(id, m_ray, m_ray.ray.tMin, m_best, h, kCount ? m_counters : nullptr)) take(h);
  }
  bool found() {
    flush();
    return m_found;
  }
  float best() {  // tMax until something is hit
    flush();
    return m_best;
  }
  const Hit& hit() {
    flush();
    return m_hit;
  }

 private:
  void take(const Hit& h) {
    m_best = h.t;
    m_hit = h;
    m_found = true;
  }
  void flush() {
    if (m_pendingCount == 0) return;
    // Fill the batch with repeats of its first sphere: the same answer again.
    while (m_pendingCount < 4) m_pending[m_pendingCount++] = m_pending[0];
    testPendingSpheres();
  }
  void testPendingSpheres() {
    const float* spheres[4];
    for (int i = 0; i < 4; ++i) spheres[i] = &m_geometry.hot(m_pending[i]).p0.x;
    float t[4];
    const int hits = intersectSpheres4(m_batchRay, spheres, m_ray.ray.tMin, m_best, t);
    for (int i = 0; i < 4; ++i)
      if ((hits >> i & 1) && t[i] < m_best) take(Hit{t[i], m_pending[i], 0, 0.0f, 0.0f});
    m_pendingCount = 0;
  }

  const SceneGeometry& m_geometry;
  const TraceRay& m_ray;
  SphereBatchRay m_batchRay;
  float m_best;
  TraversalCounters* m_counters;
  Hit m_hit;
  bool m_found = false;
  ObjectId m_pending[4];
  int m_pendingCount = 0;
};

}  // namespace hgrid
