// The packet object kernels of packet_objects.h for one lane width L
// (geometry/lanes_*.h): the lane groups of a packet that hold wanted rays,
// each through geometry/ray_lanes.h. Only templates, included by each
// tables_<isa>.cpp after its `#pragma GCC target`, as hot_batch_lanes.h is.
#pragma once

#include <bit>

#include "accel/kernels/packet_objects.h"
#include "geometry/ray_lanes.h"

namespace hgrid::packet_objects_detail {

// Every function here is a template on the lane type, which differs per
// file, so no two files' instantiations share a name.

// run(first, lanes) for each chunk of L's lanes holding wanted rays. Every
// chunk is taken at the full width: measured against taking sparse chunks
// (a quarter of their lanes or fewer), or chunks whose rays differ in their
// shear's axes, four lanes at a time, and against eight lanes on the
// AVX-512 path, the full width was as fast or faster on every bench scene
// but the bunny's shadow rays (resources/doc/performance.md).
template <class L, class Run>
[[gnu::always_inline]] inline void forEachChunk(RayMask rays, Run&& run) {
  constexpr RayMask kChunk = (RayMask(1) << L::kWidth) - 1;
  while (rays != 0) {
    const int first = std::countr_zero(rays) & ~(L::kWidth - 1);
    const int lanes = int(rays >> first & kChunk);
    rays &= ~(kChunk << first);
    run(first, lanes);
  }
}

template <class L>
void sphere(const SpherePacketRays& packet, const float* sphere, RayMask rays, const float* tMin, const float* tMax,
            PacketObjectHits& out) {
  out.hit = 0;
  out.fallback = 0;
  forEachChunk<L>(rays, [&](int first, int lanes) {
    const int hits = intersectSphereRayLanes<L>(packet, first, sphere, tMin, tMax, lanes, out.t + first);
    out.hit |= RayMask(unsigned(hits)) << first;
  });
}

template <class L>
void triangle(const TrianglePacketRays& packet, const float* vertices, RayMask rays, const float* tMin,
              const float* tMax, PacketObjectHits& out) {
  out.hit = 0;
  out.fallback = 0;
  forEachChunk<L>(rays, [&](int first, int lanes) {
    TriangleRayLanesHits<L> h;
    intersectTriangleRayLanes<L>(packet, first, vertices, tMin, tMax, lanes, h);
    out.fallback |= RayMask(unsigned(h.fallback)) << first;
    if (h.hit == 0) return;
    out.hit |= RayMask(unsigned(h.hit)) << first;
    for (int i = 0; i < L::kWidth; ++i) {
      out.t[first + i] = h.t[i];
      out.u[first + i] = h.u[i];
      out.v[first + i] = h.v[i];
    }
  });
}

template <class L>
constexpr PacketObjectKernels kernelsFor(SimdPath path) {
  return {path, sphere<L>, triangle<L>};
}

}  // namespace hgrid::packet_objects_detail
