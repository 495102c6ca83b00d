// The scalar table of packet_slice.h, and the choice among all four. The
// lane tables live in one file per instruction set with the batch kernels'
// (tables_sse2.cpp, tables_avx2.cpp, tables_avx512.cpp).
#include "accel/kernels/packet_slice.h"

#include "accel/kernels/packet_frame_setup.h"

#include <algorithm>
#include <limits>

namespace hgrid {

extern const PacketSliceKernels kPacketSliceSse2;
extern const PacketSliceKernels kPacketSliceAvx2;
extern const PacketSliceKernels kPacketSliceAvx512;

namespace {

// Ray by ray, the float operations the lane kernels do side by side.
SliceRays sliceScalar(PacketFrame& f, float kLo, float kHi, RayMask candidates) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  SliceRays out{.uLo = kInf, .uHi = -kInf, .vLo = kInf, .vHi = -kInf};
  forEachRay(candidates, [&](int r) {
    const float ka = std::max(f.kIn[r], kLo), kb = std::min(f.kEnd[r], kHi);
    if (kLo > f.kEnd[r]) out.past |= RayMask(1) << r;
    f.uLo[r] = f.au[r] + ka * f.su[r] - f.pad;
    f.uHi[r] = f.au[r] + kb * f.su[r] + f.pad;
    f.vLo[r] = f.av[r] + ka * f.sv[r] - f.pad;
    f.vHi[r] = f.av[r] + kb * f.sv[r] + f.pad;
    if (!(kb >= ka)) return;
    out.inSlice |= RayMask(1) << r;
    out.uLo = std::min(out.uLo, f.uLo[r]);
    out.uHi = std::max(out.uHi, f.uHi[r]);
    out.vLo = std::min(out.vLo, f.vLo[r]);
    out.vHi = std::max(out.vHi, f.vHi[r]);
  });
  return out;
}

RayMask overScalar(const float* lo, const float* hi, int lanes, float a, float b) {
  RayMask rays = 0;
  for (int r = 0; r < lanes; ++r)
    if (b >= lo[r] && hi[r] >= a) rays |= RayMask(1) << r;
  return rays;
}

struct ScalarTag {};

constexpr PacketSliceKernels kScalar{SimdPath::Scalar, packet_frame_detail::setUpFrame<ScalarTag>, sliceScalar,
                                     overScalar};

}  // namespace

const PacketSliceKernels& packetSliceKernels(SimdPath path) {
  return tableOf(path, kScalar, kPacketSliceSse2, kPacketSliceAvx2, kPacketSliceAvx512);
}

const PacketSliceKernels& activePacketSliceKernels() { return packetSliceKernels(activeSimdPath()); }

}  // namespace hgrid
