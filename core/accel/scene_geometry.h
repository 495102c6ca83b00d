// The objects every acceleration structure indexes: spheres, triangles and
// mesh instances, each under a stable GeometryId that is never reused. The
// structures store ids; intersecting an object goes through here. Edits
// change an object here first, then tell the structures which id changed.
//
// What a ray test reads is kept apart from the Shape variant (128 bytes, a
// mesh instance's matrices included): a 48-byte hot record per id holding the
// kind and a sphere's centre and radius or a triangle's vertices, written by
// the same store() that writes the shape, so it is in step in O(1) per edit.
// The searches below batch spheres and triangles by kind for the SIMD batch
// kernels (hot_batch.h): a grid's innermost loop reads no variant and makes
// one call per batch; only a mesh instance goes on to its cold out-of-line
// path.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <variant>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "accel/bvh/bvh_tree.h"
#include "accel/ray_packet.h"
#include "accel/kernels/hot_batch.h"
#include "accel/kernels/hot_shape.h"
#include "accel/bvh/mesh_blas.h"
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

class SceneGeometry {
 public:
  // Both throw InvalidGeometry, changing nothing, for bounds past the float range.
  GeometryId add(Shape shape);
  void set(GeometryId id, Shape shape);  // move, scale, replace
  void remove(GeometryId id);

  bool alive(GeometryId id) const { return id < m_alive.size() && m_alive[id]; }
  // One past the largest id ever handed out: per-object tables size to this.
  std::size_t idCapacity() const { return m_alive.size(); }
  std::size_t liveCount() const { return m_liveCount; }
  std::size_t liveCount(ShapeKind kind) const { return m_liveByKind[std::size_t(kind)]; }
  std::size_t liveSphereCount() const { return liveCount(ShapeKind::Sphere); }
  std::vector<GeometryId> liveIds() const;

  ShapeKind kind(GeometryId id) const { return ShapeKind(m_shapes[id].index()); }
  const Shape& shape(GeometryId id) const { return m_shapes[id]; }
  const HotShape& hot(GeometryId id) const { return m_hot[id]; }
  const HotShape* hotShapes() const { return m_hot.data(); }  // indexed by id
  const Aabb& bounds(GeometryId id) const { return m_bounds[id]; }
  Aabb sceneBounds() const;  // of all live objects
  std::size_t triangleCount() const;  // triangles + mesh triangles of live objects

  // Closest hit of one object in (tMin, tMax); fills hit (object id included).
  bool intersect(GeometryId id, const TraceRay& ray, float tMin, float tMax, Hit& hit,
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
  bool occluded(GeometryId id, const TraceRay& ray, float tMin, float tMax) const {
    if (m_hot[id].kind == ShapeKind::Mesh) return occludedMesh(id, ray, tMin, tMax);
    Hit unused;
    return intersect(id, ray, tMin, tMax, unused);
  }

  // A mesh instance against several rays of a packet at once, through its
  // BVH together (MeshBlas::intersectPacket): the rays `which` of `rays`,
  // moved to object space as intersect() moves one, ray r over (its tMin,
  // tMax[r]). The answers are in the order of the bits of `which` (thread-
  // local storage, valid until the next call on this thread); the closest
  // hit of a ray is intersect()'s unless it has a near tie.
  // tMax may be null: each ray's own tMax.
  std::span<const BlasPacketRay> intersectMeshPacket(GeometryId id, std::span<const TraceRay> rays, RayMask which,
                                                     const float* tMax) const;
  std::span<const BlasPacketRay> intersectMeshPacket(GeometryId id, std::span<const Ray> rays, RayMask which,
                                                     const float* tMax) const;
  // The rays of `which` that occluded(id, ray, its tMin, its tMax) says are blocked.
  RayMask occludedMeshPacket(GeometryId id, std::span<const TraceRay> rays, RayMask which) const;
  RayMask occludedMeshPacket(GeometryId id, std::span<const Ray> rays, RayMask which) const;

 private:
  void store(GeometryId id, Shape&& shape, const Aabb& bounds);
  bool intersectMesh(GeometryId id, const TraceRay& ray, float tMin, float tMax, Hit& hit,
                     TraversalCounters* counters) const;
  bool occludedMesh(GeometryId id, const TraceRay& ray, float tMin, float tMax) const;
  // A world ray in a mesh instance's object space. Not normalised, so t is
  // the same in both spaces.
  Ray toObjectSpace(GeometryId id, const Ray& ray) const;
  // The packet queries for world rays given as Ray or TraceRay.
  template <class WorldRay>
  std::span<const BlasPacketRay> intersectMeshPacketOf(GeometryId id, std::span<const WorldRay> rays, RayMask which,
                                                       const float* tMax) const;
  template <class WorldRay>
  RayMask occludedMeshPacketOf(GeometryId id, std::span<const WorldRay> rays, RayMask which) const;

  std::vector<HotShape> m_hot;  // per id, in step with m_shapes
  std::vector<Shape> m_shapes;
  std::vector<Aabb> m_bounds;
  std::vector<glm::mat4> m_worldToObject;  // used by mesh instances only
  std::vector<std::uint8_t> m_alive;
  std::size_t m_liveCount = 0;
  std::array<std::size_t, 3> m_liveByKind{};  // live objects per ShapeKind
};

Aabb shapeBounds(const Shape& shape);
// The same, but throws InvalidGeometry for bounds past the float range (a
// centre of 3e38 with a radius of 1e38): the grids' cell arithmetic must
// never see those.
Aabb checkedBounds(const Shape& shape);

// Small batches skip the call through the batch table, whose gathering
// costs more than it saves below these counts (measured on the sphereflake
// and the triangles scene): up to four spheres take the inline SSE2 kernel
// (sphere_batch.h; not on the scalar path, which stays scalar throughout),
// up to two triangles the scalar test. The answers are the same either way.
inline constexpr int kInlineSpheres = 4;
inline constexpr int kInlineTriangles = 2;

// As HotBatchKernels::closestSphere, n <= 4, in one inline SSE2 test.
inline int closestSphereInline(const HotShape* hot, const GeometryId* ids, int n, const SphereBatchRay& ray, float tMin,
                               float& best) {
  const float* rows[4];
  for (int i = 0; i < 4; ++i) rows[i] = hot[ids[i < n ? i : n - 1]].row(0);
  float t[4];
  const int hits = intersectSpheres4(ray, rows, tMin, best, t) & ((1 << n) - 1);
  int winner = -1;
  for (int i = 0; i < n; ++i)
    if ((hits >> i & 1) && t[i] < best) {
      best = t[i];
      winner = i;
    }
  return winner;
}

// The running closest hit of one ray over candidate objects, each tested
// over (tMin, best so far): the inner step every structure shares. kCount
// says whether tests are counted (traversal_counters.h).
//
// Spheres and triangles wait, each kind in its own batch, until
// kMaxHotBatch of it have come or the answer is asked for, and then go to
// the batch kernels of the SIMD path chosen for this query (hot_batch.h):
// one call per batch, lanes as wide as the CPU allows, the answer that one
// scalar test after another gives. Mesh instances are tested at once, so two
// objects of different kinds at exactly the same t may come out in another
// order than they came: a tie.
template <bool kCount = false>
class ClosestHitSearch {
 public:
  ClosestHitSearch(const SceneGeometry& geometry, const TraceRay& ray, TraversalCounters* counters)
      : m_geometry(geometry),
        m_hot(geometry.hotShapes()),
        m_kernels(activeHotBatchKernels()),
        m_ray(ray),
        m_sphereRay(ray.ray),
        m_best(ray.ray.tMax),
        m_counters(counters) {}

  void test(GeometryId id) {
    if constexpr (kCount) ++m_counters->objectsTested;
    switch (m_hot[id].kind) {
      case ShapeKind::Sphere:
        m_spheres[m_sphereCount++] = id;
        if (m_sphereCount == kMaxHotBatch) testSpheres();
        return;
      case ShapeKind::Triangle:
        m_triangles[m_triangleCount++] = id;
        if (m_triangleCount == kMaxHotBatch) testTriangles();
        return;
      default: {
        Hit h;
        if (m_geometry.intersect(id, m_ray, m_ray.ray.tMin, m_best, h, kCount ? m_counters : nullptr)) take(h);
      }
    }
  }
  bool found() {
    flush();
    return m_found;
  }
  float best() {  // tMax until something is hit
    flush();
    return m_best;
  }
  // The best of the objects tested so far, without testing those that wait
  // in a batch: a bound that is never below best().
  float bestTested() const { return m_best; }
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
    if (m_sphereCount != 0) testSpheres();
    if (m_triangleCount != 0) testTriangles();
  }
  void testSpheres() {
    const int i = m_sphereCount <= kInlineSpheres && m_kernels.path != SimdPath::Scalar
                      ? closestSphereInline(m_hot, m_spheres, m_sphereCount, m_sphereRay, m_ray.ray.tMin, m_best)
                      : m_kernels.closestSphere(m_hot, m_spheres, m_sphereCount, m_ray.ray, m_ray.ray.tMin, m_best);
    if (i >= 0) take(Hit{m_best, m_spheres[i], 0, 0.0f, 0.0f});
    m_sphereCount = 0;
  }
  void testTriangles() {
    TriangleHit th;
    const int i =
        m_triangleCount <= kInlineTriangles
            ? closestTriangleOneByOne(m_hot, m_triangles, m_triangleCount, m_ray, m_ray.ray.tMin, m_best, th)
            : m_kernels.closestTriangle(m_hot, m_triangles, m_triangleCount, m_ray, m_ray.ray.tMin, m_best, th);
    if (i >= 0) take(Hit{th.t, m_triangles[i], 0, th.u, th.v});
    m_triangleCount = 0;
  }

  const SceneGeometry& m_geometry;
  const HotShape* m_hot;
  const HotBatchKernels& m_kernels;
  const TraceRay& m_ray;
  SphereBatchRay m_sphereRay;
  float m_best;
  TraversalCounters* m_counters;
  Hit m_hit;
  bool m_found = false;
  int m_sphereCount = 0, m_triangleCount = 0;
  GeometryId m_spheres[kMaxHotBatch];
  GeometryId m_triangles[kMaxHotBatch];
};

// Whether anything blocks one ray in (tMin, tMax), over candidate objects:
// the any-hit step of the structures' occluded(). Spheres and triangles wait
// in batches as in ClosestHitSearch, and a batch stops at its first hit.
// test() says whether the ray is blocked so far; blocked() also tests what
// still waits, and is the answer once every candidate has been given.
class AnyHitSearch {
 public:
  AnyHitSearch(const SceneGeometry& geometry, const TraceRay& ray)
      : m_geometry(geometry), m_hot(geometry.hotShapes()), m_kernels(activeHotBatchKernels()), m_ray(ray) {}

  bool test(GeometryId id) {
    if (m_blocked) return true;
    switch (m_hot[id].kind) {
      case ShapeKind::Sphere:
        m_spheres[m_sphereCount++] = id;
        if (m_sphereCount == kMaxHotBatch) testSpheres();
        break;
      case ShapeKind::Triangle:
        m_triangles[m_triangleCount++] = id;
        if (m_triangleCount == kMaxHotBatch) testTriangles();
        break;
      default:
        m_blocked = m_geometry.occluded(id, m_ray, m_ray.ray.tMin, m_ray.ray.tMax);
    }
    return m_blocked;
  }
  bool blocked() {
    if (!m_blocked && m_sphereCount != 0) testSpheres();
    if (!m_blocked && m_triangleCount != 0) testTriangles();
    return m_blocked;
  }

 private:
  void testSpheres() {
    const float tMin = m_ray.ray.tMin, tMax = m_ray.ray.tMax;
    if (m_sphereCount <= kInlineSpheres && m_kernels.path != SimdPath::Scalar) {
      float best = tMax;
      m_blocked = closestSphereInline(m_hot, m_spheres, m_sphereCount, SphereBatchRay(m_ray.ray), tMin, best) >= 0;
    } else {
      m_blocked = m_kernels.anySphere(m_hot, m_spheres, m_sphereCount, m_ray.ray, tMin, tMax);
    }
    m_sphereCount = 0;
  }
  void testTriangles() {
    const float tMin = m_ray.ray.tMin, tMax = m_ray.ray.tMax;
    if (m_triangleCount <= kInlineTriangles) {
      float best = tMax;
      TriangleHit unused;
      m_blocked = closestTriangleOneByOne(m_hot, m_triangles, m_triangleCount, m_ray, tMin, best, unused) >= 0;
    } else {
      m_blocked = m_kernels.anyTriangle(m_hot, m_triangles, m_triangleCount, m_ray, tMin, tMax);
    }
    m_triangleCount = 0;
  }

  const SceneGeometry& m_geometry;
  const HotShape* m_hot;
  const HotBatchKernels& m_kernels;
  const TraceRay& m_ray;
  bool m_blocked = false;
  int m_sphereCount = 0, m_triangleCount = 0;
  GeometryId m_spheres[kMaxHotBatch];
  GeometryId m_triangles[kMaxHotBatch];
};

}  // namespace hgrid
