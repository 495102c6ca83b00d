// The node kernel of packet_boxes.h for one lane width L (geometry/lanes_*.h).
// Only templates, included by each tables_<isa>.cpp after its
// `#pragma GCC target`, as packet_slice_lanes.h is.
#pragma once

#include "accel/kernels/packet_boxes.h"
#include "math/float_util.h"

namespace hgrid::packet_boxes_detail {

template <class L>
void enter(const PacketBoxRays& p, const WideBvhNode& node, const float* bound, RayMask rays, RayMask* children,
           float (*tEntry)[kMaxPacketRays]) {
  using F = typename L::F;
  const F widen = L::set1(2.0f * gamma(3));
  for (int first = 0; first < p.lanes; first += L::kWidth) {
    const int chosen = int(rays >> first) & int((1ull << L::kWidth) - 1);
    if (chosen == 0) continue;
    const F tMin = L::load(p.tMin + first), tMax = L::load(bound + first);
    F o[3], inv[3];
    for (int a = 0; a < 3; ++a) {
      o[a] = L::load(p.origin[a] + first);
      inv[a] = L::load(p.inv[a] + first);
    }
    for (int c = 0; c < node.childCount; ++c) {
      F t0 = tMin, t1 = tMax;
      for (int a = 0; a < 3; ++a) {
        const F tNear = L::mul(L::sub(L::set1(node.planes[p.nearPlane[a]][c]), o[a]), inv[a]);
        F tFar = L::mul(L::sub(L::set1(node.planes[p.farPlane[a]][c]), o[a]), inv[a]);
        tFar = L::add(tFar, L::mul(L::abs(tFar), widen));
        t0 = L::max(tNear, t0);
        t1 = L::min(tFar, t1);
      }
      L::store(tEntry[c] + first, t0);
      const int in = L::bits(L::orMask(L::lt(t0, t1), L::eq(t0, t1))) & chosen;  // t0 <= t1, false on NaN
      children[c] |= RayMask(unsigned(in)) << first;
    }
  }
}

template <class L>
constexpr PacketBoxKernels kernelsFor(SimdPath path) {
  return {path, enter<L>};
}

}  // namespace hgrid::packet_boxes_detail
