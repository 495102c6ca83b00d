// One sphere against four rays at once in SSE2: the kernel of ray_lanes.h
// at four lanes, for code and tests that take a packet's rays four by four.
// The grids' packets take the same kernel at the width of the SIMD path in
// use (accel/kernels/packet_objects.h).
#pragma once

#include "geometry/lanes_sse2.h"
#include "geometry/ray_lanes.h"

namespace hgrid {

// Lane i: the nearest root of the sphere (centre, radius: 16 bytes, aligned,
// as a HotShape starts) along ray first + i (first a multiple of 4) in
// (tMin[first + i], tMax[first + i]), as intersectSphere gives it. Returns a
// 4-bit mask of the lanes that hit; t[i] is set for those.
inline int intersectSphereRayGroup(const SpherePacketRays& rays, int first, const float* sphere, const float* tMin,
                                   const float* tMax, float t[4]) {
  return intersectSphereRayLanes<lanes_sse2::Lanes>(rays, first, sphere, tMin, tMax, 0xF, t);
}

}  // namespace hgrid
