// The SSE2 tables of the kernels: the batch kernels of hot_batch.h at four
// lanes, and the packet slice kernels of packet_slice.h at four rays. SSE2
// is part of every x86-64 CPU, so this file needs no target pragma.
#include "accel/kernels/hot_batch.h"
#include "accel/kernels/hot_batch_lanes.h"
#include "accel/kernels/packet_boxes.h"
#include "accel/kernels/packet_objects.h"
#include "accel/kernels/packet_slice.h"
#include "accel/kernels/packet_boxes_lanes.h"
#include "accel/kernels/packet_objects_lanes.h"
#include "accel/kernels/packet_slice_lanes.h"
#include "geometry/lanes_sse2.h"

namespace hgrid {

namespace {
struct Lanes4 : lanes_sse2::Lanes {};
}  // namespace

extern const HotBatchKernels kHotBatchSse2 = hot_batch_detail::kernelsFor<Lanes4>(SimdPath::Sse2);
extern const PacketSliceKernels kPacketSliceSse2 = packet_slice_detail::kernelsFor<Lanes4>(SimdPath::Sse2);
extern const PacketBoxKernels kPacketBoxesSse2 = packet_boxes_detail::kernelsFor<Lanes4>(SimdPath::Sse2);
extern const PacketObjectKernels kPacketObjectsSse2 = packet_objects_detail::kernelsFor<Lanes4>(SimdPath::Sse2);

}  // namespace hgrid
