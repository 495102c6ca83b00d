// One sphere or one triangle against the rays of a grid packet
// (wrapped_grid_packets.cpp), as many rays per instruction as the SIMD path
// in use has lanes (simd_path.h): the kernels of geometry/ray_lanes.h at 4
// (SSE2), 8 (AVX2) or 16 (AVX-512) rays, over the lanes of the packet's
// rays that hold wanted ones; the scalar path hands every ray to the scalar
// tests. Every path gives each ray intersectSphere's or intersectTriangle's
// answer over its own interval, to the bit.
#pragma once

#include <vector>

#include "accel/kernels/simd_path.h"
#include "accel/ray_packet.h"
#include "geometry/packet_rays.h"

namespace hgrid {

// A packet's rays for the kernels: as components for spheres, as shear
// constants for triangles, as TraceRays for the scalar tests, and their
// tMin; the arrays padded to a multiple of 16 rays with copies of the first.
struct PacketObjectRays {
  std::vector<TraceRay> trace;
  SpherePacketRays spheres;
  TrianglePacketRays triangles;
  alignas(64) float tMin[kMaxPacketRays];

  int count() const { return int(trace.size()); }
  void clear() { trace.clear(); }
  void add(const Ray& ray) {
    const int r = count();
    trace.emplace_back(ray);
    spheres.set(r, ray);
    triangles.set(r, trace.back());
    tMin[r] = ray.tMin;
  }
  void finish() {
    const int count = this->count();
    for (int r = count; r % 16 != 0; ++r) {
      spheres.set(r, trace[0].ray);
      tMin[r] = trace[0].ray.tMin;
    }
    triangles.finish(count);
  }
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
