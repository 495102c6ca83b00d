// The rays a throughput measurement fires, the same for every structure:
// one primary ray per pixel centre of a camera, and for each primary hit one
// shadow ray to each point light (from the offset hit point, as the renderer
// starts them), with the tracing loops that time them on a chosen number of
// threads. `hgrid bench embree` and the studio's structure comparison
// (structure_comparison.h) both fire these, so their Mrays/s can agree.
// The primary rays come in 8x8 pixel tiles, tile by tile, and the shadow
// rays light by light in the same order, as the renderer's wavefront hands
// them over (tile_wavefront.h): coherent (RayCoherence) for every structure
// alike.
#pragma once

#include <span>
#include <vector>

#include "accel/accelerator.h"
#include "math/ray.h"
#include "scene/scene.h"
#include "scene/scene_shapes.h"

namespace hgrid {

struct RayBatch {
  std::vector<Ray> primary;
  std::vector<Ray> shadow;
};

// The camera's width x height primary rays, and shadow rays from the hits of
// `reference` (any correct structure over `view`'s geometry) to the scene's
// point lights, in the order above. Area lights get none.
RayBatch makeRayBatch(const Scene& scene, const SceneGeometryView& view, const Accelerator& reference,
                      const Camera& camera, int width, int height);

// Rays of a width x height image in scanline order regrouped tile by tile
// (tile x tile pixels, scanline order within each and among the tiles).
std::vector<Ray> inTileOrder(std::span<const Ray> scanlines, int width, int height, int tile = 8);

// The threads `threads` asks for: itself, or every core for 0.
int resolveThreads(int threads);

// Closest hits / any hits of every ray, tile-parallel on `threads` threads
// (0: every core), each task handing the structure batches of a few hundred
// rays (Accelerator::intersectBatch) with the coherence hint. Returns the
// number of hits, so the work cannot be optimised away.
std::size_t traceClosest(const Accelerator& accel, std::span<const Ray> rays, int threads,
                         RayCoherence coherence = RayCoherence::Incoherent);
std::size_t traceOccluded(const Accelerator& accel, std::span<const Ray> rays, int threads,
                          RayCoherence coherence = RayCoherence::Incoherent);

// The counters of closest-hit queries of every ray, summed (one thread, not
// timed): what a structure did per ray, beside its speed in the benchmarks.
TraversalCounters countClosest(const Accelerator& accel, std::span<const Ray> rays);

// Rays per second in millions from a median time.
inline double mraysPerSecond(std::size_t rays, double seconds) { return double(rays) / seconds * 1e-6; }

}  // namespace hgrid
