// The batch kernels a closest-hit or any-hit search (scene_geometry.h) hands
// its waiting spheres and triangles to: one ray against up to kMaxHotBatch
// objects of one kind, read from their hot records by id. One table of
// function pointers per SIMD path (simd_path.h): scalar (one intersectSphere
// or intersectTriangle after another), and the width-generic lane kernels of
// geometry/sphere_lanes.h and triangle_lanes.h at 4 (SSE2), 8 (AVX2) and 16
// (AVX-512) lanes, each compiled in the tables file of its instruction set
// (hot_batch_lanes.h says how). The path is chosen once per query; the call
// through the table is paid once per batch, never per object.
//
// Every path gives the same answer: objects are taken in the order given,
// each tested over (tMin, the best so far), which is what one scalar test
// after another gives, because every lane is bit for bit the scalar kernel.
#pragma once

#include "accel/kernels/hot_shape.h"
#include "accel/kernels/simd_path.h"
#include "geometry/hit.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "math/ray.h"

namespace hgrid {

inline constexpr int kMaxHotBatch = 16;

struct HotBatchKernels {
  SimdPath path;
  // The closest of the objects hot[ids[0..n)] in (tMin, best), n <= kMaxHotBatch,
  // the first on equal t: its index in ids, with best lowered to its t (and
  // hit set, for triangles); -1, best unchanged, when none is hit.
  int (*closestSphere)(const HotShape* hot, const GeometryId* ids, int n, const Ray& ray, float tMin, float& best);
  int (*closestTriangle)(const HotShape* hot, const GeometryId* ids, int n, const TraceRay& ray, float tMin,
                         float& best, TriangleHit& hit);
  // Whether any of them is hit in (tMin, tMax).
  bool (*anySphere)(const HotShape* hot, const GeometryId* ids, int n, const Ray& ray, float tMin, float tMax);
  bool (*anyTriangle)(const HotShape* hot, const GeometryId* ids, int n, const TraceRay& ray, float tMin, float tMax);
};

// The scalar path's closest triangle, one test after another: the table's
// entry for SimdPath::Scalar, and inline for the small batches every path
// tests without the table call (scene_geometry.h).
inline int closestTriangleOneByOne(const HotShape* hot, const GeometryId* ids, int n, const TraceRay& ray, float tMin,
                                   float& best, TriangleHit& hit) {
  int winner = -1;
  for (int i = 0; i < n; ++i) {
    const HotShape& h = hot[ids[i]];
    TriangleHit th;  // written on some misses too
    if (intersectTriangle(h.p0, h.p1, h.p2, ray, tMin, best, th)) {
      best = th.t;
      hit = th;
      winner = i;
    }
  }
  return winner;
}

// The table of a path, whether or not this CPU can run it (see cpuHasSimdPath).
const HotBatchKernels& hotBatchKernels(SimdPath path);
// The table of activeSimdPath().
const HotBatchKernels& activeHotBatchKernels();

}  // namespace hgrid
