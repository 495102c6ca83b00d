// The AVX-512 tables of the kernels: the batch kernels of hot_batch.h at
// sixteen lanes (AVX-512F; eight and four for the last few objects of a
// batch) and the packet slice kernels of packet_slice.h at sixteen rays,
// compiled for AVX-512F (without FMA) by the pragma below and called only on
// a CPU that has it (simd_path.h). Everything not written for this set is
// included before the pragma (see hot_batch_lanes.h).
#include <algorithm>
#include <bit>

#include <immintrin.h>

#include "accel/kernels/hot_batch.h"
#include "accel/kernels/packet_boxes.h"
#include "accel/kernels/packet_objects.h"
#include "accel/kernels/packet_slice.h"

// GCC 12's AVX-512 intrinsics pass _mm512_undefined_ps() as the unused
// merge source, which its own -Wuninitialized then reports (fixed in GCC 13).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC push_options
#pragma GCC target("avx512f")
#define HGRID_TARGET_AVX512
#define HGRID_TARGET_AVX2  // AVX-512F includes AVX2 (for the 8-lane chunks)

#include "accel/kernels/hot_batch_lanes.h"
#include "accel/kernels/packet_boxes_lanes.h"
#include "accel/kernels/packet_objects_lanes.h"
#include "accel/kernels/packet_slice_lanes.h"
#include "geometry/lanes_avx512.h"
#include "geometry/lanes_avx2.h"
#include "geometry/lanes_sse2.h"

namespace hgrid {

namespace {
struct Lanes16 : lanes_avx512::Lanes {};
struct Lanes8 : lanes_avx2::Lanes {};
struct Lanes4 : lanes_sse2::Lanes {};
}  // namespace

extern const HotBatchKernels kHotBatchAvx512 =
    hot_batch_detail::kernelsFor<Lanes16, Lanes8, Lanes4>(SimdPath::Avx512);
extern const PacketSliceKernels kPacketSliceAvx512 = packet_slice_detail::kernelsFor<Lanes16>(SimdPath::Avx512);
extern const PacketBoxKernels kPacketBoxesAvx512 = packet_boxes_detail::kernelsFor<Lanes16>(SimdPath::Avx512);
extern const PacketObjectKernels kPacketObjectsAvx512 = packet_objects_detail::kernelsFor<Lanes16>(SimdPath::Avx512);

}  // namespace hgrid

#pragma GCC pop_options
#pragma GCC diagnostic pop
