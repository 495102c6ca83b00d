// The rays the throughput benchmarks fire, the same for every structure:
// one primary ray per pixel centre from the scene's camera, and for each
// primary hit one shadow ray to each point light (from the offset hit point,
// as the renderer starts them), and the tracing loops that time them on a
// chosen number of threads.
#pragma once

#include <span>
#include <vector>

#include "accel/accelerator.h"
#include "bench/bench_context.h"
#include "math/ray.h"

namespace hgrid::bench {

struct RayBatch {
  std::vector<Ray> primary;
  std::vector<Ray> shadow;
};

// Shadow rays come from the hits of `reference` (any correct structure).
RayBatch makeRayBatch(const LoadedScene& scene, const Accelerator& reference, int width, int height);

// Closest hits / any hits of every ray, tile-parallel on `threads` threads.
// Returns the number of hits, so the work cannot be optimised away.
std::size_t traceClosest(const Accelerator& accel, std::span<const Ray> rays, int threads);
std::size_t traceOccluded(const Accelerator& accel, std::span<const Ray> rays, int threads);

// Rays per second in millions from a median time.
inline double mraysPerSecond(std::size_t rays, double seconds) { return double(rays) / seconds * 1e-6; }

}  // namespace hgrid::bench
