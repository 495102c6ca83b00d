// The scalar table of hot_batch.h, and the choice among all four. The lane
// tables live in files of their own, one per instruction set
// (tables_sse2.cpp, tables_avx2.cpp, tables_avx512.cpp).
#include "accel/kernels/hot_batch.h"

#include "geometry/sphere.h"

namespace hgrid {

extern const HotBatchKernels kHotBatchSse2;
extern const HotBatchKernels kHotBatchAvx2;
extern const HotBatchKernels kHotBatchAvx512;

namespace {

// One scalar test after another: the reference every lane kernel equals.
int closestSphereScalar(const HotShape* hot, const GeometryId* ids, int n, const Ray& ray, float tMin, float& best) {
  int winner = -1;
  for (int i = 0; i < n; ++i) {
    const HotShape& h = hot[ids[i]];
    float t;
    if (intersectSphere(h.p0, h.radius, ray, tMin, best, t)) {
      best = t;
      winner = i;
    }
  }
  return winner;
}

bool anySphereScalar(const HotShape* hot, const GeometryId* ids, int n, const Ray& ray, float tMin, float tMax) {
  float t;
  for (int i = 0; i < n; ++i)
    if (intersectSphere(hot[ids[i]].p0, hot[ids[i]].radius, ray, tMin, tMax, t)) return true;
  return false;
}

bool anyTriangleScalar(const HotShape* hot, const GeometryId* ids, int n, const TraceRay& ray, float tMin,
                       float tMax) {
  TriangleHit hit;
  for (int i = 0; i < n; ++i) {
    const HotShape& h = hot[ids[i]];
    if (intersectTriangle(h.p0, h.p1, h.p2, ray, tMin, tMax, hit)) return true;
  }
  return false;
}

constexpr HotBatchKernels kScalar{SimdPath::Scalar, closestSphereScalar, closestTriangleOneByOne, anySphereScalar,
                                  anyTriangleScalar};

}  // namespace

const HotBatchKernels& hotBatchKernels(SimdPath path) {
  return tableOf(path, kScalar, kHotBatchSse2, kHotBatchAvx2, kHotBatchAvx512);
}

const HotBatchKernels& activeHotBatchKernels() { return hotBatchKernels(activeSimdPath()); }

}  // namespace hgrid
