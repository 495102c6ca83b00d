#include "bench/ray_batches.h"

#include <atomic>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "accel/ray_families.h"
#include "math/float_util.h"
#include "render/tracer.h"

namespace hgrid::bench {

namespace {

constexpr std::size_t kRaysPerTask = 1024;

template <class PerRay>
std::size_t countInParallel(std::span<const Ray> rays, int threads, PerRay&& perRay) {
  std::atomic<std::size_t> total{0};
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), kRaysPerTask),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        std::size_t count = 0;
                        for (std::size_t i = range.begin(); i != range.end(); ++i) count += perRay(rays[i]);
                        total.fetch_add(count, std::memory_order_relaxed);
                      });
  });
  return total.load();
}

}  // namespace

RayBatch makeRayBatch(const LoadedScene& scene, const Accelerator& reference, int width, int height) {
  const Camera& camera = scene.scene.camera;
  RayBatch batch;
  batch.primary = cameraRays(camera.from, camera.at, camera.up, camera.fovDegrees, width, height);
  const Tracer tracer(scene.scene, *scene.view, reference);
  for (const Ray& ray : batch.primary) {
    Hit hit;
    if (!reference.intersect(ray, hit)) continue;
    const SurfacePoint surface = tracer.surfaceAt(ray, hit);
    const glm::vec3 origin = offsetRayOrigin(surface.position, surface.normal);
    for (const PointLight& light : scene.scene.pointLights) {
      const glm::vec3 toLight = light.position - origin;
      const float distance = glm::length(toLight);
      if (!(distance > 0.0f) || glm::dot(toLight, surface.normal) <= 0.0f) continue;
      batch.shadow.push_back(Ray{origin, toLight / distance, 0.0f, distance * (1.0f - kShadowRayShortening)});
    }
  }
  return batch;
}

std::size_t traceClosest(const Accelerator& accel, std::span<const Ray> rays, int threads) {
  return countInParallel(rays, threads, [&](const Ray& ray) {
    Hit hit;
    return std::size_t(accel.intersect(ray, hit));
  });
}

std::size_t traceOccluded(const Accelerator& accel, std::span<const Ray> rays, int threads) {
  return countInParallel(rays, threads, [&](const Ray& ray) { return std::size_t(accel.occluded(ray)); });
}

}  // namespace hgrid::bench
