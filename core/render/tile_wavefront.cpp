#include "render/tile_wavefront.h"

#include <algorithm>
#include <vector>

#include "render/sampler.h"

namespace hgrid {

namespace {

constexpr int kBlock = 8;  // camera rays go out in blocks of 8x8 pixels: one packet each

// Per thread, so a tile allocates nothing once warm.
struct WavefrontScratch {
  std::vector<std::size_t> pixels;  // film index of each camera ray
  std::vector<Ray> cameraRays;
  std::vector<Hit> hits;
  std::vector<Pcg32> rngs;
  std::vector<LightSample> samples;       // every hit's, pixel after pixel
  std::vector<std::uint32_t> firstSample;  // per camera ray, into samples; one more at the end
  std::vector<std::uint32_t> byLight;     // sample indices grouped by light point
  std::vector<std::uint32_t> lightCounts;
  std::vector<Ray> shadowRays;            // in byLight order
  std::vector<std::uint8_t> shadowBlocked, blocked;
};

WavefrontScratch& wavefrontScratch() {
  thread_local WavefrontScratch scratch;
  return scratch;
}

// The samples' order grouped by light point, each group in pixel order: a
// counting sort, stable.
void groupByLight(WavefrontScratch& w) {
  std::uint32_t lights = 0;
  for (const LightSample& s : w.samples) lights = std::max(lights, s.lightPoint + 1);
  w.lightCounts.assign(std::size_t(lights) + 1, 0);
  for (const LightSample& s : w.samples) ++w.lightCounts[s.lightPoint + 1];
  for (std::size_t l = 1; l < w.lightCounts.size(); ++l) w.lightCounts[l] += w.lightCounts[l - 1];
  w.byLight.resize(w.samples.size());
  for (std::uint32_t i = 0; i < w.samples.size(); ++i) w.byLight[w.lightCounts[w.samples[i].lightPoint]++] = i;
}

}  // namespace

void traceTileWavefront(const Tracer& tracer, const PinholeCamera& camera, bool normals, std::uint64_t seed,
                        Film& film, const TileBounds& tile) {
  WavefrontScratch& w = wavefrontScratch();
  w.pixels.clear();
  w.cameraRays.clear();
  w.rngs.clear();
  // The camera rays, 8x8 block after block; each pixel's generator draws
  // the jitter first, as the per-pixel path does.
  for (int by = tile.y0; by < tile.y1; by += kBlock)
    for (int bx = tile.x0; bx < tile.x1; bx += kBlock)
      for (int y = by; y < std::min(by + kBlock, tile.y1); ++y)
        for (int x = bx; x < std::min(bx + kBlock, tile.x1); ++x) {
          const std::size_t pixel = film.index(x, y);
          Pcg32 rng = sampleRng(seed, pixel, film.samples(pixel));
          const float jx = rng.uniform(), jy = rng.uniform();
          w.pixels.push_back(pixel);
          w.cameraRays.push_back(camera.ray(float(x) + jx, float(y) + jy));
          w.rngs.push_back(rng);
        }
  const std::size_t n = w.cameraRays.size();
  w.hits.resize(n);
  tracer.primaryHits(w.cameraRays, w.hits);
  if (normals) {
    for (std::size_t i = 0; i < n; ++i) film.add(w.pixels[i], tracer.normalColor(w.cameraRays[i], w.hits[i]));
    return;
  }

  // Every hit's light samples, then their shadow rays light by light.
  w.samples.clear();
  w.firstSample.resize(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    w.firstSample[i] = std::uint32_t(w.samples.size());
    if (!w.hits[i].valid()) continue;
    const SurfacePoint s = tracer.surfaceAt(w.cameraRays[i], w.hits[i]);
    tracer.lightSamples(s, -w.cameraRays[i].direction, w.rngs[i], w.samples);
  }
  w.firstSample[n] = std::uint32_t(w.samples.size());
  groupByLight(w);
  w.shadowRays.resize(w.samples.size());
  for (std::size_t j = 0; j < w.byLight.size(); ++j) w.shadowRays[j] = w.samples[w.byLight[j]].shadowRay;
  w.shadowBlocked.resize(w.samples.size());
  tracer.shadowRaysBlocked(w.shadowRays, w.shadowBlocked);
  w.blocked.resize(w.samples.size());
  for (std::size_t j = 0; j < w.byLight.size(); ++j) w.blocked[w.byLight[j]] = w.shadowBlocked[j];

  // Shading, and the mirror bounces ray by ray.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t first = w.firstSample[i], count = w.firstSample[i + 1] - first;
    const glm::vec3 direct = Tracer::directLight(std::span(w.samples).subspan(first, count),
                                                 std::span(w.blocked).subspan(first, count));
    film.add(w.pixels[i], tracer.radiance(w.cameraRays[i], w.hits[i], direct, w.rngs[i]));
  }
}

}  // namespace hgrid
