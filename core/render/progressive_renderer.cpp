#include "render/progressive_renderer.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "base/float_environment.h"
#include "render/heat_ramp.h"
#include "render/tile_wavefront.h"

namespace hgrid {

namespace {

constexpr int kPreviewBlocks[] = {32, 16, 8, 4, 2};
// The 1/32 and 1/16 previews only while they have this many blocks along the
// longer side (images of 512 and 256 pixels or more).
constexpr int kCoarsePreviewMinBlocks = 16;

int ceilDiv(int a, int b) { return (a + b - 1) / b; }

}  // namespace

std::string_view renderModeName(RenderMode mode) {
  switch (mode) {
    case RenderMode::Shaded: return "shaded";
    case RenderMode::Cost: return "cost";
    case RenderMode::Normals: return "normals";
  }
  return "?";
}

std::optional<RenderMode> parseRenderMode(std::string_view name) {
  for (RenderMode m : {RenderMode::Shaded, RenderMode::Cost, RenderMode::Normals})
    if (renderModeName(m) == name) return m;
  return std::nullopt;
}

void checkRenderOptions(const RenderOptions& options) {
  if (options.width <= 0 || options.height <= 0 || options.spp <= 0 || options.tileSize <= 0 ||
      options.previewTileSize <= 0 ||
      options.trace.areaLightSamplesPerAxis <= 0 || options.trace.maxDepth < 0 || options.previewMaxDepth < 0)
    throw std::invalid_argument("render options: size, spp, tile size and light samples must be positive (got " +
                                std::to_string(options.width) + "x" + std::to_string(options.height) + ", " +
                                std::to_string(options.spp) + " spp)");
  if (options.width > kMaxRenderSide || options.height > kMaxRenderSide)
    throw std::invalid_argument("render options: " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) + " is larger than " + std::to_string(kMaxRenderSide) +
                                " pixels a side");
  if (options.spp > kMaxSamplesPerPixel)
    throw std::invalid_argument("render options: " + std::to_string(options.spp) + " spp is more than " +
                                std::to_string(kMaxSamplesPerPixel));
}

ProgressiveRenderer::ProgressiveRenderer(const Scene& scene, const SceneGeometryView& view, const Accelerator& accel,
                                         RenderOptions options)
    : m_options(options), m_scene(scene),
      m_camera(scene.camera, options.width, options.height) {
  checkRenderOptions(options);
  m_film.resize(options.width, options.height);
  m_preview = Image(options.width, options.height);
  rebind(view, accel);
  restart();
}

void ProgressiveRenderer::restart() {
  m_filmStale = true;  // cleared by the first full pass: a restart in a drag costs nothing
  m_previewBlocks.clear();
  // A preview is useful only while its blocks are smaller than the image;
  // the coarsest, for the time to the first frame of a large image.
  const int side = std::max(m_options.width, m_options.height);
  if (m_options.previews)
    for (int b : kPreviewBlocks)
      if (b < side && (b <= 8 || side / b >= kCoarsePreviewMinBlocks)) m_previewBlocks.push_back(b);
  m_previewsDone = 0;
  m_fullPasses = 0;
}

void ProgressiveRenderer::setCamera(const Camera& camera) {
  m_camera = PinholeCamera(camera, m_options.width, m_options.height);
  restart();
}

void ProgressiveRenderer::rebind(const SceneGeometryView& view, const Accelerator& accel) {
  m_tracer.emplace(m_scene, view, accel, m_options.trace);
  TraceOptions preview = m_options.trace;
  preview.maxDepth = std::min(preview.maxDepth, m_options.previewMaxDepth);
  m_previewTracer.emplace(m_scene, view, accel, preview);
}

bool ProgressiveRenderer::finished() const { return m_fullPasses >= m_options.spp; }

int ProgressiveRenderer::currentBlockSize() const {
  return m_previewsDone < m_previewBlocks.size() ? m_previewBlocks[m_previewsDone] : 1;
}

glm::vec3 ProgressiveRenderer::sample(const Tracer& tracer, float px, float py, Pcg32& rng) const {
  const Ray ray = m_camera.ray(px, py);
  switch (m_options.mode) {
    case RenderMode::Shaded: return tracer.radiance(ray, rng);
    case RenderMode::Normals: return tracer.normalColor(ray);
    case RenderMode::Cost: {
      const TraversalCounters c = tracer.cost(ray);
      return {float(c.cellsVisited), float(c.objectsTested), float(c.cellsVisited + c.objectsTested)};
    }
  }
  return glm::vec3(0.0f);
}

PassResult ProgressiveRenderer::renderPass(const std::atomic<bool>* cancel, const TileProgress& progress) {
  if (finished()) return {PassResult::Kind::Finished, 1, m_fullPasses};
  const int block = currentBlockSize();
  const int W = m_options.width, H = m_options.height;
  const int passW = ceilDiv(W, block), passH = ceilDiv(H, block);
  const int tile = block > 1 ? m_options.previewTileSize : m_options.tileSize;
  if (block == 1 && m_filmStale) {
    m_film.clear();
    m_filmStale = false;
  }
  const int tilesX = ceilDiv(passW, tile), tilesY = ceilDiv(passH, tile);
  const std::size_t tileCount = std::size_t(tilesX) * std::size_t(tilesY);
  std::atomic<std::size_t> tilesDone{0};
  std::atomic<bool> interrupted{false};
  std::atomic<std::uint64_t> rays{0};

  // Each pass pixel writes only its own film pixel (or preview block), so
  // tiles never share memory and need no locks.
  const auto traceTile = [&](std::size_t t) {
    const IeeeFloatScope ieee;  // base/float_environment.h
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      interrupted.store(true, std::memory_order_relaxed);
      return;
    }
    const int x0 = int(t % std::size_t(tilesX)) * tile, y0 = int(t / std::size_t(tilesX)) * tile;
    const int x1 = std::min(x0 + tile, passW), y1 = std::min(y0 + tile, passH);
    const std::uint64_t raysBefore = raysTracedOnThisThread();
    if (block == 1 && m_options.wavefront && m_options.mode != RenderMode::Cost)
      traceTileWavefront(*m_tracer, m_camera, m_options.mode == RenderMode::Normals, m_options.seed, m_film,
                         {x0, y0, x1, y1});
    else
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          if (block == 1) {
            // Full pass: a jittered position in the pixel; the pixel's sample
            // count is its sample index, whatever the tile order.
            const std::size_t pixel = m_film.index(x, y);
            Pcg32 rng = sampleRng(m_options.seed, pixel, m_film.samples(pixel));
            const float jx = rng.uniform(), jy = rng.uniform();
            m_film.add(pixel, sample(*m_tracer, float(x) + jx, float(y) + jy, rng));
          } else {
            // Preview: one ray through the centre of the block, clipped to the image.
            const int bx0 = x * block, by0 = y * block;
            const int bx1 = std::min(bx0 + block, W), by1 = std::min(by0 + block, H);
            Pcg32 rng = sampleRng(m_options.seed, std::size_t(y) * std::size_t(passW) + std::size_t(x), 0,
                                  std::uint64_t(block));
            const glm::vec3 value = sample(*m_previewTracer, 0.5f * float(bx0 + bx1), 0.5f * float(by0 + by1), rng);
            for (int py = by0; py < by1; ++py)
              for (int px = bx0; px < bx1; ++px) m_preview.at(px, py) = value;
          }
        }
    rays.fetch_add(raysTracedOnThisThread() - raysBefore, std::memory_order_relaxed);
    const std::size_t done = tilesDone.fetch_add(1, std::memory_order_relaxed) + 1;
    if (progress) progress(done, tileCount);
  };
  tbb::parallel_for(std::size_t(0), tileCount, traceTile);

  if (interrupted.load()) return {PassResult::Kind::Cancelled, block, m_fullPasses, rays.load()};
  if (block > 1) {
    ++m_previewsDone;
    return {PassResult::Kind::Preview, block, m_fullPasses, rays.load()};
  }
  ++m_fullPasses;
  return {PassResult::Kind::Full, 1, m_fullPasses, rays.load()};
}

Image ProgressiveRenderer::rawImage() const { return m_fullPasses > 0 ? m_film.resolve() : m_preview; }

Image ProgressiveRenderer::image() const {
  Image out;
  imageInto(out);
  return out;
}

void ProgressiveRenderer::imageInto(Image& out) const {
  if (m_fullPasses > 0) {
    m_film.resolveInto(out);
  } else {
    out.width = m_preview.width;
    out.height = m_preview.height;
    out.pixels.assign(m_preview.pixels.begin(), m_preview.pixels.end());
  }
  if (m_options.mode == RenderMode::Cost) applyCostHeatMap(out, m_options.costScale);
}

void applyCostHeatMap(Image& image, float scale) {
  if (!(scale > 0.0f)) {
    scale = 0.0f;
    for (const glm::vec3& p : image.pixels) scale = std::max(scale, p.z);
  }
  for (glm::vec3& p : image.pixels) p = heatRamp(scale > 0.0f ? p.z / scale : 0.0f);
}


Image render(const Scene& scene, const SceneGeometryView& view, const Accelerator& accel, RenderOptions options,
             const std::atomic<bool>* cancel, const TileProgress& progress) {
  options.previews = false;
  ProgressiveRenderer renderer(scene, view, accel, options);
  while (!renderer.finished()) {
    // Progress over the whole render: passes done so far plus this pass's tiles.
    const auto passesBefore = std::size_t(renderer.samplesPerPixel());
    const TileProgress overall = progress ? TileProgress([&](std::size_t done, std::size_t total) {
      progress(passesBefore * total + done, std::size_t(options.spp) * total);
    })
                                          : TileProgress{};
    if (renderer.renderPass(cancel, overall).kind == PassResult::Kind::Cancelled) break;
  }
  return renderer.image();
}

}  // namespace hgrid
