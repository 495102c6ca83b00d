// The pieces of coherent grid traversal (Wald, Ize, Kensler, Knoll, Parker,
// "Ray Tracing Animated Scenes using Coherent Grid Traversal", SIGGRAPH 2006)
// that do not depend on the grid: which rays of a batch may travel together,
// and the per-packet mailbox. Each ray's constants in double (the 3D-DDA's
// precision, grid_dda.h) are set up with the packet's frame
// (kernels/packet_frame_setup.h).
//
// A packet is up to 64 rays whose direction components all have the same
// signs, none of them negligible (0, -0, denormal): then every ray crosses
// the slices of the packet's dominant axis in the same order, and each
// slice's entry and exit t of a ray are finite. Any other ray goes through
// the single-ray walk, which handles those cases exactly.
//
// The mailbox remembers, per object, WHICH rays of the packet tested it: a
// cell is tested only against the rays whose frustum footprint covers it, so
// an object met again in another cell is tested against the rays not yet
// tested. Direct-mapped by a hash of the id: an evicted object is tested
// again, which costs time, never an answer (every test spans the ray's whole
// interval).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>

#include "geometry/hit.h"
#include "math/float_util.h"
#include "math/ray.h"

namespace hgrid {

inline constexpr int kMaxPacketRays = 64;
using RayMask = std::uint64_t;  // bit r: ray r of the packet

// The direction octant a packet shares (bit a: component a negative), or -1
// for a ray the packet walk does not take: non-finite, a negligible
// component, or an empty or NaN interval.
inline int packetOctant(const Ray& ray) {
  if (!isFinite(ray.origin) || !isFinite(ray.direction) || !(ray.tMin <= ray.tMax)) return -1;
  int octant = 0;
  for (int a = 0; a < 3; ++a) {
    if (isNegligibleDirection(ray.direction[a])) return -1;
    octant |= ray.direction[a] < 0.0f ? 1 << a : 0;
  }
  return octant;
}

// The near-tie rule of the packets: a packet searches past its best hit t
// up to this bound (but no further than the ray's tMax), and a second hit
// below it means the order of tests may decide the answer, so the
// single-ray walk answers that ray. 2^-17 relative, at least one float.
inline float nearTieBound(float t, float tMax) {
  constexpr float kTieMargin = 0x1p-17f;
  return std::min(tMax, std::max(t + std::fabs(t) * kTieMargin, nextFloatUp(t)));
}

// The bits of rays 0 .. n - 1 (n <= kMaxPacketRays).
inline RayMask firstRays(std::size_t n) { return n >= kMaxPacketRays ? ~RayMask(0) : (RayMask(1) << n) - 1; }

// f(int r) for each set bit r of a mask, lowest first.
template <class F>
inline void forEachRay(RayMask mask, F&& f) {
  while (mask) {
    f(std::countr_zero(mask));
    mask &= mask - 1;
  }
}

// Cut a batch into packets: rays of one octant gather, in batch order, until
// 64 have come (then packet(indices) runs) or the batch ends; single(i) for
// every ray a packet cannot take, and for an octant's lone ray at the end.
template <class Single, class Packet>
void formPackets(std::span<const Ray> rays, Single&& single, Packet&& packet) {
  std::uint32_t pending[8][kMaxPacketRays];
  int counts[8] = {};
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const int octant = packetOctant(rays[i]);
    if (octant < 0) {
      single(std::uint32_t(i));
      continue;
    }
    pending[octant][counts[octant]++] = std::uint32_t(i);
    if (counts[octant] == kMaxPacketRays) {
      packet(std::span<const std::uint32_t>(pending[octant], kMaxPacketRays));
      counts[octant] = 0;
    }
  }
  for (int octant = 0; octant < 8; ++octant) {
    if (counts[octant] == 1)
      single(pending[octant][0]);
    else if (counts[octant] > 1)
      packet(std::span<const std::uint32_t>(pending[octant], std::size_t(counts[octant])));
  }
}

// Slots stamped with the number of the packet walk that wrote them, so a
// walk starts with an empty mailbox without clearing 512 slots: one mailbox
// per thread, reused walk after walk.
class PacketMailbox {
 public:
  static constexpr int kSlotBits = 9;

  // Empty, for a new packet walk.
  void start() {
    if (++m_walk == 0) {  // the stamps wrapped: forget them all
      m_slots.fill(Slot{});
      m_walk = 1;
    }
  }

  // The rays of `rays` that have not tested id yet in this walk; they count
  // as tested from now on.
  RayMask untested(GeometryId id, RayMask rays) {
    Slot& slot = m_slots[(id * 0x9E3779B1u) >> (32 - kSlotBits)];
    if (slot.id != id || slot.walk != m_walk) {
      slot = {id, m_walk, rays};
      return rays;
    }
    const RayMask fresh = rays & ~slot.tested;
    slot.tested |= rays;
    return fresh;
  }

 private:
  struct Slot {
    GeometryId id = kInvalidGeometry;
    std::uint32_t walk = 0;  // 0: never written
    RayMask tested = 0;
  };
  std::array<Slot, std::size_t(1) << kSlotBits> m_slots{};
  std::uint32_t m_walk = 0;
};

}  // namespace hgrid
