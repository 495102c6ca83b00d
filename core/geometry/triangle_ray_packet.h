// One triangle against four rays at once in SSE2: the kernel of
// ray_lanes.h at four lanes, for code and tests that take a packet's rays
// four by four. The grids' packets take the same kernel at the width of the
// SIMD path in use (accel/kernels/packet_objects.h). A lane with an edge
// function exactly 0 is reported in `fallback` for the scalar test's
// double-precision decision.
#pragma once

#include "geometry/lanes_sse2.h"
#include "geometry/ray_lanes.h"

namespace hgrid {

using TriangleRayGroupHits = TriangleRayLanesHits<lanes_sse2::Lanes>;

// Lane i: the triangle at `vertices` (three 16-byte rows) against ray
// first + i (first a multiple of 4) over (tMin[first + i], tMax[first + i]);
// lanes: the bit mask of lanes wanted.
inline void intersectTriangleRayGroup(const TrianglePacketRays& rays, int first, const float* vertices,
                                      const float* tMin, const float* tMax, int lanes, TriangleRayGroupHits& out) {
  intersectTriangleRayLanes<lanes_sse2::Lanes>(rays, first, vertices, tMin, tMax, lanes, out);
}

}  // namespace hgrid
