// One sphere or one triangle against the rays of a grid packet
// (wrapped_grid_packets.cpp), as many rays per instruction as the SIMD path
// in use has lanes (simd_path.h): the kernels of geometry/ray_lanes.h at 4
// (SSE2), 8 (AVX2) or 16 (AVX-512) rays, over the lanes of the packet's
// rays that hold wanted ones; the scalar path hands every ray to the scalar
// tests. Every path gives each ray intersectSphere's or intersectTriangle's
// answer over its own interval, to the bit.
#pragma once

#include <span>
#include <vector>

#include "accel/kernels/simd_path.h"
#include "accel/ray_packet.h"
#include "geometry/packet_rays.h"

namespace hgrid {

// A packet's rays for the kernels: as components for spheres (and the
// node kernels of packet_boxes.h), as shear constants for triangles, and
// their intervals; the arrays padded to a multiple of 16 rays with copies
// of the first (the triangles' with copies of the last, so padding never
// mixes a group). The constants are made for all the rays at once by
// finish(), in loops the compiler vectorises; the TraceRays of the scalar
// tests only when a test asks for them.
struct PacketObjectRays {
  SpherePacketRays spheres;
  TrianglePacketRays triangles;
  alignas(64) float tMin[kMaxPacketRays];
  alignas(64) float tMax[kMaxPacketRays];

  int count() const { return m_count; }
  void clear() {
    m_count = 0;
    m_traceReady = false;
  }
  void add(const Ray& ray) {
    spheres.setComponents(m_count, ray);
    tMin[m_count] = ray.tMin;
    tMax[m_count] = ray.tMax;
    ++m_count;
  }
  // After add() of every ray: the constants and the padding.
  void finish();
  // The rays as the scalar tests take them.
  std::span<const TraceRay> trace() const {
    if (!m_traceReady) makeTrace();
    return m_trace;
  }
  Ray ray(int r) const {
    return {{spheres.ox[r], spheres.oy[r], spheres.oz[r]}, {spheres.dx[r], spheres.dy[r], spheres.dz[r]}, tMin[r],
            tMax[r]};
  }

 private:
  void makeTrace() const;

  int m_count = 0;
  mutable std::vector<TraceRay> m_trace;
  mutable bool m_traceReady = false;
};

// Per ray of the packet: the hits, with t (and the barycentrics of v1 and
// v2 for triangles) in the arrays at the ray's index.
struct PacketObjectHits {
  alignas(64) float t[kMaxPacketRays];
  alignas(64) float u[kMaxPacketRays];
  alignas(64) float v[kMaxPacketRays];
  RayMask hit = 0;
  RayMask fallback = 0;  // triangles: rays the scalar test must decide (an edge function exactly 0)
};

struct PacketObjectKernels {
  SimdPath path;
  // The rays of `rays` against the sphere (centre, radius: 16 aligned
  // bytes), ray r over (tMin[r], tMax[r]); the arrays are padded to a
  // multiple of 16 rays.
  void (*sphere)(const SpherePacketRays& packet, const float* sphere, RayMask rays, const float* tMin,
                 const float* tMax, PacketObjectHits& out);
  void (*triangle)(const TrianglePacketRays& packet, const float* vertices, RayMask rays, const float* tMin,
                   const float* tMax, PacketObjectHits& out);
};

const PacketObjectKernels& packetObjectKernels(SimdPath path);
const PacketObjectKernels& activePacketObjectKernels();

}  // namespace hgrid
