// How the Lanes types (lanes_sse2.h, lanes_avx2.h, lanes_avx512.h) declare
// their operations: always inlined, never emitted on their own. A file
// compiled for a wider instruction set includes the narrower Lanes headers
// too (accel/kernels/hot_batch_lanes.h), so an out-of-line copy compiled for one set
// must never exist to stand in for another file's.
#pragma once

#define HGRID_LANE_OP [[gnu::always_inline]] static inline
