// One sphere or triangle against the wanted rays of a grid packet
// (wrapped_grid_packets.cpp), through the kernels of packet_objects.h, as
// the packet walks and the tests call it.
#pragma once

#include "accel/kernels/hot_shape.h"
#include "accel/kernels/packet_objects.h"
#include "geometry/triangle.h"

namespace hgrid {

// The rays of `wanted` against the object (its hot record), ray r over
// (tMin[r], tMax[r]); hit(r, t, u, v) for each that hits, a triangle's rays
// with an edge function exactly 0 decided by the scalar test. `hits` is
// scratch.
template <class OnHit>
void testPacketShape(const PacketObjectKernels& kernels, const PacketObjectRays& rays, const HotShape& shape,
                     RayMask wanted, const float* tMax, PacketObjectHits& hits, OnHit&& hit) {
  if (shape.kind == ShapeKind::Sphere) {
    kernels.sphere(rays.spheres, &shape.p0.x, wanted, rays.tMin, tMax, hits);
    forEachRay(hits.hit, [&](int r) { hit(r, hits.t[r], 0.0f, 0.0f); });
    return;
  }
  kernels.triangle(rays.triangles, shape.row(0), wanted, rays.tMin, tMax, hits);
  forEachRay(hits.hit, [&](int r) { hit(r, hits.t[r], hits.u[r], hits.v[r]); });
  forEachRay(hits.fallback, [&](int r) {
    TriangleHit th;
    if (intersectTriangle(shape.p0, shape.p1, shape.p2, rays.trace()[std::size_t(r)], rays.tMin[r], tMax[r], th))
      hit(r, th.t, th.u, th.v);
  });
}

}  // namespace hgrid
