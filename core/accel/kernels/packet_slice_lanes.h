// The slice kernels of packet_slice.h for one lane width L (geometry/lanes_*.h).
// Only templates, included by each tables_<isa>.cpp after its
// `#pragma GCC target`, as hot_batch_lanes.h is.
#pragma once

#include <algorithm>
#include <limits>

#include "accel/kernels/packet_frame_setup.h"
#include "accel/kernels/packet_slice.h"

namespace hgrid::packet_slice_detail {

template <class L>
SliceRays slice(PacketFrame& f, float kLo, float kHi, RayMask candidates) {
  using F = typename L::F;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const F lo = L::set1(kLo), hi = L::set1(kHi), pad = L::set1(f.pad);
  F uMin = L::set1(kInf), vMin = uMin, uMax = L::set1(-kInf), vMax = uMax;
  SliceRays out;
  for (int first = 0; first < f.lanes; first += L::kWidth) {
    const int chosen = int(candidates >> first) & int((1ull << L::kWidth) - 1);
    if (chosen == 0) continue;
    const F kIn = L::load(f.kIn + first), kEnd = L::load(f.kEnd + first);
    const F ka = L::max(kIn, lo), kb = L::min(kEnd, hi);
    const int past = L::bits(L::gt(lo, kEnd)) & chosen;
    const typename L::M in = L::andMask(L::nlt(kb, ka), L::fromBits(chosen));
    const F su = L::load(f.su + first), sv = L::load(f.sv + first);
    const F au = L::load(f.au + first), av = L::load(f.av + first);
    const F uLo = L::sub(L::add(au, L::mul(ka, su)), pad), uHi = L::add(L::add(au, L::mul(kb, su)), pad);
    const F vLo = L::sub(L::add(av, L::mul(ka, sv)), pad), vHi = L::add(L::add(av, L::mul(kb, sv)), pad);
    L::store(f.uLo + first, uLo);
    L::store(f.uHi + first, uHi);
    L::store(f.vLo + first, vLo);
    L::store(f.vHi + first, vHi);
    uMin = L::min(uMin, L::select(in, uLo, L::set1(kInf)));
    vMin = L::min(vMin, L::select(in, vLo, L::set1(kInf)));
    uMax = L::max(uMax, L::select(in, uHi, L::set1(-kInf)));
    vMax = L::max(vMax, L::select(in, vHi, L::set1(-kInf)));
    out.inSlice |= RayMask(unsigned(L::bits(in))) << first;
    out.past |= RayMask(unsigned(past)) << first;
  }
  alignas(64) float lanes[4][L::kWidth];
  L::store(lanes[0], uMin);
  L::store(lanes[1], uMax);
  L::store(lanes[2], vMin);
  L::store(lanes[3], vMax);
  out.uLo = *std::min_element(lanes[0], lanes[0] + L::kWidth);
  out.uHi = *std::max_element(lanes[1], lanes[1] + L::kWidth);
  out.vLo = *std::min_element(lanes[2], lanes[2] + L::kWidth);
  out.vHi = *std::max_element(lanes[3], lanes[3] + L::kWidth);
  return out;
}

template <class L>
RayMask over(const float* lo, const float* hi, int lanes, float a, float b) {
  const typename L::F va = L::set1(a), vb = L::set1(b);
  RayMask rays = 0;
  for (int first = 0; first < lanes; first += L::kWidth) {
    const int meets = L::bits(L::andMask(L::nlt(vb, L::load(lo + first)), L::nlt(L::load(hi + first), va)));
    rays |= RayMask(unsigned(meets)) << first;
  }
  return rays;
}

template <class L>
constexpr PacketSliceKernels kernelsFor(SimdPath path) {
  return {path, packet_frame_detail::setUpFrame<L>, slice<L>, over<L>};
}

}  // namespace hgrid::packet_slice_detail
