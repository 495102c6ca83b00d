#include "check/ray_batch.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <thread>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "check/ray_families.h"
#include "base/float_environment.h"
#include "math/float_util.h"
#include "render/tracer.h"

namespace hgrid {

namespace {

constexpr std::size_t kRaysPerTask = 1024;
// Rays per batch call: enough to pay the virtual call and Embree's stream
// set-up once for many rays, few enough for the answers to sit on the stack.
constexpr std::size_t kRaysPerBatch = 256;

// Each task cuts its range of rays into batches and sums what perBatch
// counts in each.
template <class PerBatch>
std::size_t countInParallel(std::span<const Ray> rays, int threads, PerBatch&& perBatch) {
  std::atomic<std::size_t> total{0};
  tbb::task_arena arena(resolveThreads(threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), kRaysPerTask),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        const IeeeFloatScope ieee;  // base/float_environment.h
                        std::size_t count = 0;
                        for (std::size_t i = range.begin(); i < range.end(); i += kRaysPerBatch)
                          count += perBatch(rays.subspan(i, std::min(kRaysPerBatch, range.end() - i)));
                        total.fetch_add(count, std::memory_order_relaxed);
                      });
  });
  return total.load();
}

}  // namespace

RayBatch makeRayBatch(const Scene& scene, const SceneGeometryView& view, const Accelerator& reference,
                      const Camera& camera, int width, int height) {
  RayBatch batch;
  batch.primary =
      inTileOrder(cameraRays(camera, width, height), width, height);
  const Tracer tracer(scene, view, reference);
  std::vector<SurfacePoint> surfaces;
  std::vector<glm::vec3> origins;
  for (const Ray& ray : batch.primary) {
    Hit hit;
    if (!reference.intersect(ray, hit)) continue;
    surfaces.push_back(tracer.surfaceAt(ray, hit));
    origins.push_back(offsetRayOrigin(surfaces.back().position, surfaces.back().normal));
  }
  // Light by light, each light's rays in the primaries' order.
  for (const PointLight& light : scene.pointLights)
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
      const glm::vec3 toLight = light.position - origins[i];
      if (!(glm::length(toLight) > 0.0f) || glm::dot(toLight, surfaces[i].normal) <= 0.0f) continue;
      batch.shadow.push_back(shadowRayTo(origins[i], light.position));
    }
  return batch;
}

std::vector<Ray> inTileOrder(std::span<const Ray> scanlines, int width, int height, int tile) {
  std::vector<Ray> rays;
  rays.reserve(scanlines.size());
  for (int ty = 0; ty < height; ty += tile)
    for (int tx = 0; tx < width; tx += tile)
      for (int y = ty; y < std::min(ty + tile, height); ++y)
        for (int x = tx; x < std::min(tx + tile, width); ++x)
          rays.push_back(scanlines[std::size_t(y) * std::size_t(width) + std::size_t(x)]);
  return rays;
}

int resolveThreads(int threads) {
  return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

std::size_t traceClosest(const Accelerator& accel, std::span<const Ray> rays, int threads, RayCoherence coherence) {
  return countInParallel(rays, threads, [&](std::span<const Ray> batch) {
    std::array<Hit, kRaysPerBatch> hits;
    accel.intersectBatch(batch, std::span(hits).first(batch.size()), coherence);
    return std::size_t(
        std::count_if(hits.begin(), hits.begin() + batch.size(), [](const Hit& h) { return h.valid(); }));
  });
}

std::size_t traceOccluded(const Accelerator& accel, std::span<const Ray> rays, int threads, RayCoherence coherence) {
  return countInParallel(rays, threads, [&](std::span<const Ray> batch) {
    std::array<std::uint8_t, kRaysPerBatch> blocked;
    accel.occludedBatch(batch, std::span(blocked).first(batch.size()), coherence);
    return std::size_t(std::count(blocked.begin(), blocked.begin() + batch.size(), std::uint8_t(1)));
  });
}

TraversalCounters countClosest(const Accelerator& accel, std::span<const Ray> rays) {
  return accel.Accelerator::countCoherentBatch(rays);  // the single-ray counters, whatever the structure
}

}  // namespace hgrid
