// The frustum step of coherent grid traversal (Wald, Ize, Kensler, Knoll,
// Parker, "Ray Tracing Animated Scenes using Coherent Grid Traversal",
// SIGGRAPH 2006), for all the rays of a packet at once: where each ray is in
// one slice of the grid, and which rays cross one column or row of it.
//
// The packet's rays are kept in a frame of their own (PacketFrame): leaf
// cell units, each axis mirrored where the packet's rays move towards
// negative coordinates, so every direction component is positive, and
// relative to an integer reference cell, so the numbers stay small. In it a
// ray is u = au + K su and v = av + K sv along the dominant axis K, live
// between kIn (its entry into the logical box) and kEnd (its exit, or just
// past its best hit). The values are floats, with a pad that covers their
// rounding many times over, so a ray's cells are a superset of the cells
// the exact line crosses: a cell too many costs a test, never an answer.
//
// One table per SIMD path (simd_path.h), as the batch kernels have: lanes of
// 4, 8 or 16 rays, and a scalar loop. The lanes compute exactly what the
// scalar loop computes (the same float operations, no fused multiply-add),
// so every path visits the same cells and gives the same answers.
#pragma once

#include <algorithm>
#include <cstdint>

#include <glm/vec3.hpp>

#include "accel/kernels/simd_path.h"
#include "accel/ray_packet.h"

namespace hgrid {

struct alignas(64) PacketFrame {
  // Lanes past the packet's rays, and rays that miss the box, hold
  // kIn = +inf and kEnd = -inf: never in a slice.
  alignas(64) float au[kMaxPacketRays], su[kMaxPacketRays];
  alignas(64) float av[kMaxPacketRays], sv[kMaxPacketRays];
  alignas(64) float kIn[kMaxPacketRays], kEnd[kMaxPacketRays];
  // Written by each slice: the ray's cells there, as padded u and v ranges.
  alignas(64) float uLo[kMaxPacketRays], uHi[kMaxPacketRays];
  alignas(64) float vLo[kMaxPacketRays], vHi[kMaxPacketRays];
  // K of the ray at t is k0 + t dk; kExit is kEnd before any hit.
  double k0[kMaxPacketRays], dk[kMaxPacketRays];
  float kExit[kMaxPacketRays];
  float pad = 0.0f;  // added to each end of every range (frame units)
  int lanes = 0;     // the rays rounded up to 16

  // The grid cells of the frame: axis k is the dominant one, u and v the
  // others; flip is -1 on a mirrored axis (logical cell c is frame cell ~c,
  // which is c ^ flip) and 0 on the others; frame coordinate x on an axis
  // is leaf cell ref + x.
  int k = 0, u = 1, v = 2;
  glm::ivec3 flip{0};
  glm::ivec3 ref{0};

  // Ray r's segment now ends at t (its best hit, or just past it).
  void endAt(int r, float t) { kEnd[r] = std::min(kExit[r], float(k0[r] + double(t) * dk[r]) + pad); }
};

// What a slice [kLo, kHi] is to the candidate rays: those with part of
// their live segment in it, those already past their end, and the union of
// the former's padded u and v ranges (the packet's rectangle of cells).
struct SliceRays {
  RayMask inSlice = 0;
  RayMask past = 0;
  float uLo, uHi, vLo, vHi;
};

// A packet's rays in double, as the frame set-up reads them: components by
// axis, the arrays padded to a multiple of 16 rays over an empty interval.
struct alignas(64) PacketDoubleRays {
  alignas(64) double o[3][kMaxPacketRays];
  alignas(64) double d[3][kMaxPacketRays];
  alignas(64) double tMin[kMaxPacketRays], tMax[kMaxPacketRays];
  int count = 0;

  static int lanesFor(int count) { return (count + 15) & ~15; }
  // From float arrays of `rays` rays padded to a multiple of 16, in loops
  // that convert 16 at a time; the padding's interval made empty.
  void convert(const float* const origin[3], const float* const direction[3], const float* rayTMin,
               const float* rayTMax, int rays) {
    count = rays;
    const int lanes = lanesFor(rays);
    for (int a = 0; a < 3; ++a)
      for (int r = 0; r < lanes; ++r) {
        o[a][r] = origin[a][r];
        d[a][r] = direction[a][r];
      }
    for (int r = 0; r < lanes; ++r) {
      tMin[r] = rayTMin[r];
      tMax[r] = rayTMax[r];
    }
    for (int r = rays; r < lanes; ++r) {
      tMin[r] = 1.0;
      tMax[r] = 0.0;
    }
  }
};

// The leaf lattice as the frame needs it.
struct FrameLattice {
  double boxLo[3], boxHi[3];  // the logical box, by the boundaries the 3D-DDA clips with
  double origin[3], cellSize[3];
  int topShift = 0;           // the reference cell is aligned to cells of 2^topShift leaves
  double maxCell = 0.0;       // cell coordinates are clamped to +-maxCell
};

// Of a packet's rays: those the frame holds, and those in the box that it
// cannot hold precisely enough, to be answered alone.
struct FramedRays {
  RayMask active = 0;
  RayMask alone = 0;
};

// floor(x) as an int, x clamped to +-limit first, without std::floor (a
// library call on baseline x86-64, as GridLattice says).
inline int floorClamped(double x, double limit) {
  const double c = std::clamp(x, -limit, limit);
  const int i = int(c);
  return double(i) > c ? i - 1 : i;
}

struct PacketSliceKernels {
  SimdPath path;
  // The packet's frame (packet_frame_setup.h).
  FramedRays (*frame)(const PacketDoubleRays& rays, const FrameLattice& lattice, PacketFrame& frame);
  // Fills frame.uLo .. vHi for the rays in the slice.
  SliceRays (*slice)(PacketFrame& frame, float kLo, float kHi, RayMask candidates);
  // The rays r of the first `lanes` whose range [lo[r], hi[r]] meets [a, b].
  RayMask (*over)(const float* lo, const float* hi, int lanes, float a, float b);
};

const PacketSliceKernels& packetSliceKernels(SimdPath path);
const PacketSliceKernels& activePacketSliceKernels();

}  // namespace hgrid
