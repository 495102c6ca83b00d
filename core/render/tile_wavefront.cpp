#include "render/tile_wavefront.h"

#include <algorithm>
#include <vector>

#include "render/sampler.h"

namespace hgrid {

namespace {

constexpr int kBlock = 8;  // camera rays go out in blocks of 8x8 pixels: one packet each

// Per thread, so a tile allocates nothing once warm. A path is a camera
// ray's: its pixel, generator and the radiance it has gathered; the paths
// still bouncing are `live`, each with its ray and hit this bounce.
struct WavefrontScratch {
  std::vector<std::size_t> pixels;  // per path: its film index
  std::vector<Pcg32> rngs;
  std::vector<glm::vec3> result, throughput;
  std::vector<std::uint32_t> live, nextLive;  // path indices
  std::vector<Ray> rays, nextRays;            // per live path
  std::vector<Hit> hits;
  std::vector<LightSample> samples;        // every hit's, live path after live path
  std::vector<std::uint32_t> firstSample;  // per live path, into samples; one more at the end
  std::vector<std::uint32_t> byLight;      // sample indices grouped by light point
  std::vector<std::uint32_t> lightCounts;
  std::vector<Ray> shadowRays;             // in byLight order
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

// Every live hit's light samples, then their shadow rays light by light:
// w.blocked[i] for sample i.
void traceShadowRays(const Tracer& tracer, int depth, WavefrontScratch& w) {
  const std::size_t n = w.live.size();
  w.samples.clear();
  w.firstSample.resize(n + 1);
  for (std::size_t k = 0; k < n; ++k) {
    w.firstSample[k] = std::uint32_t(w.samples.size());
    if (!w.hits[k].valid()) continue;
    const SurfacePoint s = tracer.surfaceAt(w.rays[k], w.hits[k]);
    tracer.lightSamples(s, -w.rays[k].direction, w.rngs[w.live[k]], w.samples);
  }
  w.firstSample[n] = std::uint32_t(w.samples.size());
  groupByLight(w);
  w.shadowRays.resize(w.samples.size());
  for (std::size_t j = 0; j < w.byLight.size(); ++j) w.shadowRays[j] = w.samples[w.byLight[j]].shadowRay;
  w.shadowBlocked.resize(w.samples.size());
  tracer.shadowRaysBlocked(w.shadowRays, w.shadowBlocked, depth);
  w.blocked.resize(w.samples.size());
  for (std::size_t j = 0; j < w.byLight.size(); ++j) w.blocked[w.byLight[j]] = w.shadowBlocked[j];
}

// Shade each live path's hit with its direct light; the paths a mirror ray
// continues become the next bounce's live paths, with those rays.
void shadeBounce(const Tracer& tracer, int depth, WavefrontScratch& w) {
  w.nextLive.clear();
  w.nextRays.clear();
  for (std::size_t k = 0; k < w.live.size(); ++k) {
    const std::uint32_t path = w.live[k];
    const std::size_t first = w.firstSample[k], count = w.firstSample[k + 1] - first;
    const glm::vec3 direct = Tracer::directLight(std::span(w.samples).subspan(first, count),
                                                 std::span(w.blocked).subspan(first, count));
    Ray ray = w.rays[k];
    // The surface again, not kept from traceShadowRays: an array of them
    // measured slower (the triangles' render 1.03x).
    const SurfacePoint s = w.hits[k].valid() ? tracer.surfaceAt(ray, w.hits[k]) : SurfacePoint{};
    if (!tracer.addBounce(w.hits[k], s, direct, depth, ray, w.result[path], w.throughput[path]))
      continue;
    w.nextLive.push_back(path);
    w.nextRays.push_back(ray);
  }
  std::swap(w.live, w.nextLive);
  std::swap(w.rays, w.nextRays);
}

}  // namespace

void traceTileWavefront(const Tracer& tracer, const PinholeCamera& camera, bool normals, std::uint64_t seed,
                        Film& film, const TileBounds& tile) {
  WavefrontScratch& w = wavefrontScratch();
  w.pixels.clear();
  w.rays.clear();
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
          w.rays.push_back(camera.ray(float(x) + jx, float(y) + jy));
          w.rngs.push_back(rng);
        }
  const std::size_t n = w.rays.size();
  w.hits.resize(n);
  tracer.primaryHits(w.rays, w.hits);
  if (normals) {
    for (std::size_t i = 0; i < n; ++i) film.add(w.pixels[i], tracer.normalColor(w.rays[i], w.hits[i]));
    return;
  }

  w.result.assign(n, glm::vec3(0.0f));
  w.throughput.assign(n, glm::vec3(1.0f));
  w.live.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) w.live[i] = i;
  for (int depth = 0;; ++depth) {
    traceShadowRays(tracer, depth, w);
    shadeBounce(tracer, depth, w);
    if (w.live.empty()) break;
    w.hits.resize(w.live.size());
    tracer.mirrorHits(w.rays, w.hits);
  }
  for (std::size_t i = 0; i < n; ++i) film.add(w.pixels[i], w.result[i]);
}

}  // namespace hgrid
