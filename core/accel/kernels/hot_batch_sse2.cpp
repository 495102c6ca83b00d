// The SSE2 table of hot_batch.h: the lane kernels at four lanes. SSE2 is
// part of every x86-64 CPU, so this file needs no target pragma.
#include "accel/kernels/hot_batch.h"
#include "accel/kernels/hot_batch_lanes.h"
#include "geometry/lanes_sse2.h"

namespace hgrid {

namespace {
struct Lanes4 : lanes_sse2::Lanes {};
}  // namespace

extern const HotBatchKernels kHotBatchSse2 = hot_batch_detail::kernelsFor<Lanes4>(SimdPath::Sse2);

}  // namespace hgrid
