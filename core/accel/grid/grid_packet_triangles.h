// A triangle against the rays of a grid packet (wrapped_grid_packets.cpp):
// the four-ray kernel of geometry/triangle_ray_packet.h over the packet's
// groups of four consecutive rays (8x8 camera rays give half rows), and the
// scalar test for the lanes it hands back (an edge function exactly 0), so
// each ray's answer is intersectTriangle's for it over its own interval.
#pragma once

#include <bit>
#include <span>

#include "accel/ray_packet.h"
#include "accel/kernels/hot_shape.h"
#include "geometry/triangle.h"
#include "geometry/triangle_ray_packet.h"

namespace hgrid {

// The rays of `rays` against one triangle (its hot record), ray r over
// (tMin[r], tMax[r]); hit(r, TriangleHit) for each that hits. A group's
// rays not in `rays` are computed and ignored.
template <class OnHit>
void testTriangleRays(const TrianglePacketRays& packetRays, std::span<const TraceRay> traceRays,
                      const HotShape& triangle, RayMask rays, const float* tMin, const float* tMax, OnHit&& hit) {
  while (rays != 0) {
    const int first = std::countr_zero(rays) & ~3;
    const int group = int(rays >> first & 0xFu);
    rays &= ~(RayMask(0xF) << first);
    TriangleRayGroupHits h;
    intersectTriangleRayGroup(packetRays, first, triangle.row(0), tMin, tMax, group, h);
    for (int j = 0; j < 4; ++j)
      if (h.hit >> j & 1) hit(first + j, TriangleHit{h.t[j], h.u[j], h.v[j]});
    for (int fallback = h.fallback; fallback != 0; fallback &= fallback - 1) {
      const int r = first + std::countr_zero(unsigned(fallback));
      TriangleHit th;
      if (intersectTriangle(triangle.p0, triangle.p1, triangle.p2, traceRays[std::size_t(r)], tMin[r], tMax[r], th))
        hit(r, th);
    }
  }
}

}  // namespace hgrid
