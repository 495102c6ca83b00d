// The BVH node kernels of a packet's walk through a brick (grid_bricks.h,
// wrapped_grid_packets.cpp): a 4-wide node's child boxes against the
// packet's rays, 4, 8 or 16 rays per instruction, one kernel per SIMD path
// chosen at run time (simd_path.h). Per ray and child, the kernel computes
// exactly what the single-ray slab test of wide_bvh_traversal.h
// (intersectChildren) does lane for lane, in the same operations and
// operand order, so each ray enters the children its own walk would.
//
// The rays are taken as component arrays (PacketBoxRays); a packet with a
// ray whose direction is negligible along an axis, whose own test is
// another one, or whose rays do not share an octant, is not valid here and
// takes the per-ray walk (wide_bvh_packet.h's default).
#pragma once

#include <span>

#include "accel/bvh/wide_bvh.h"
#include "accel/kernels/simd_path.h"
#include "accel/ray_packet.h"
#include "geometry/packet_rays.h"

namespace hgrid {

struct alignas(64) PacketBoxRays {
  alignas(64) float origin[3][kMaxPacketRays];
  alignas(64) float inv[3][kMaxPacketRays];
  alignas(64) float tMin[kMaxPacketRays];
  int nearPlane[3] = {0, 1, 2}, farPlane[3] = {3, 4, 5};  // the planes of WideBvhNode, as WideRay picks them
  int lanes = 0;                                          // the rays rounded up to 16
  bool valid = false;

  // From the first `count` rays' components (as the sphere kernel takes
  // them, geometry/packet_rays.h) and their tMin.
  void set(const SpherePacketRays& rays, const float* tMin, int count);
};

struct PacketBoxKernels {
  SimdPath path;
  // For the rays `rays` (bits) with limits bound[r]: children[c] gets the
  // rays that enter child c of node within [tMin, bound], tEntry[c][r]
  // their entry distances. Null on the scalar path: the per-ray walk.
  void (*enter)(const PacketBoxRays& boxRays, const WideBvhNode& node, const float* bound, RayMask rays,
                RayMask* children, float (*tEntry)[kMaxPacketRays]);
};

const PacketBoxKernels& packetBoxKernels(SimdPath path);
const PacketBoxKernels& activePacketBoxKernels();

}  // namespace hgrid
