// The AVX2 tables of the kernels: the batch kernels of hot_batch.h at eight
// lanes (four for the last few objects of a batch) and the packet slice
// kernels of packet_slice.h at eight rays, compiled for AVX2 (without FMA)
// by the pragma below and called only on a CPU that has it (simd_path.h).
// Everything not written for this set is included before the pragma (see
// hot_batch_lanes.h).
#include <algorithm>
#include <bit>

#include <immintrin.h>

#include "accel/kernels/hot_batch.h"
#include "accel/kernels/packet_boxes.h"
#include "accel/kernels/packet_objects.h"
#include "accel/kernels/packet_slice.h"

#pragma GCC push_options
#pragma GCC target("avx2")
#define HGRID_TARGET_AVX2

#include "accel/kernels/hot_batch_lanes.h"
#include "accel/kernels/packet_boxes_lanes.h"
#include "accel/kernels/packet_objects_lanes.h"
#include "accel/kernels/packet_slice_lanes.h"
#include "geometry/lanes_avx2.h"
#include "geometry/lanes_sse2.h"

namespace hgrid {

namespace {
struct Lanes8 : lanes_avx2::Lanes {};
struct Lanes4 : lanes_sse2::Lanes {};
}  // namespace

extern const HotBatchKernels kHotBatchAvx2 =
    hot_batch_detail::kernelsFor<Lanes8, Lanes4>(SimdPath::Avx2);
extern const PacketSliceKernels kPacketSliceAvx2 = packet_slice_detail::kernelsFor<Lanes8>(SimdPath::Avx2);
extern const PacketBoxKernels kPacketBoxesAvx2 = packet_boxes_detail::kernelsFor<Lanes8>(SimdPath::Avx2);
extern const PacketObjectKernels kPacketObjectsAvx2 = packet_objects_detail::kernelsFor<Lanes8>(SimdPath::Avx2);

}  // namespace hgrid

#pragma GCC pop_options
