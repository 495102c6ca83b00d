// Four sphere tests at once in SSE2: the width-generic kernel of
// sphere_lanes.h at four lanes, for callers that hold four spheres as
// (centre, radius) quadruples of 16 bytes (the first row of a HotShape,
// accel/kernels/hot_shape.h). SSE2 is part of every x86-64 CPU, so this needs no
// run-time choice of instruction set; the wider widths are chosen at run
// time in accel/kernels/hot_batch.h.
#pragma once

#include "geometry/lanes_sse2.h"
#include "geometry/sphere_lanes.h"

namespace hgrid {

using SphereBatchRay = SphereLanesRay<lanes_sse2::Lanes>;

// Lane i: the nearest root of sphere i in (tMin, tMax), as intersectSphere
// gives it. Returns a 4-bit mask of the lanes that hit; t[i] is set for those.
inline int intersectSpheres4(const SphereBatchRay& ray, const float* const spheres[4], float tMin, float tMax,
                             float t[4]) {
  using L = lanes_sse2::Lanes;
  L::F cx, cy, cz, r;
  L::transpose(spheres, cx, cy, cz, r);
  return intersectSphereLanes<L>(ray, cx, cy, cz, r, tMin, tMax, t);
}

}  // namespace hgrid
