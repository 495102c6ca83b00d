// The progressive schedule of the viewport and the one-shot render of the
// command line (design.md, "render/"). A ProgressiveRenderer runs one pass
// per renderPass() call: previews at 1/32 and 1/16 (for images of 512 and
// 256 pixels a side or more: 16 blocks a side at least), 1/8, 1/4 and 1/2
// resolution (one ray per block of 32x32 ... 2x2 pixels, the block filled
// with its value, with at most previewMaxDepth mirror bounces), then
// full resolution passes of one jittered sample per pixel, accumulated in a
// Film until the target samples per pixel. A pass is tile-parallel on oneTBB
// and checks a cancel flag before each tile; a cancelled pass is not counted
// and runs again on the next call. Each sample's random numbers come from
// (seed, pixel, sample index), so the image is bit-identical whatever the
// number of threads. RenderSession (the worker thread) drives this class.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "accel/accelerator.h"
#include "render/film.h"
#include "render/image.h"
#include "render/pinhole_camera.h"
#include "render/tracer.h"
#include "scene/scene.h"

namespace hgrid {

enum class RenderMode {
  Shaded,   // Whitted shading (tracer.h)
  Cost,     // heat map of cells visited + objects tested by the primary ray (heat_ramp.h)
  Normals,  // primary rays only: the facing geometric normal as colour
};

std::string_view renderModeName(RenderMode mode);
std::optional<RenderMode> parseRenderMode(std::string_view name);

struct RenderOptions {
  int width = 512;
  int height = 512;
  int spp = 4;  // full-resolution samples per pixel
  RenderMode mode = RenderMode::Shaded;
  std::uint64_t seed = 1;
  TraceOptions trace;
  bool previews = true;    // run the 1/32, 1/16, 1/8, 1/4, 1/2 passes first
  int previewMaxDepth = 1;  // mirror bounces in previews (at most trace.maxDepth): a drag's frames come sooner
  float costScale = 0.0f;  // cost mode: the cost at the top of the ramp; 0 = the image's largest
  // Pixels per tile side of a full pass: a tile is one batch of the
  // wavefront, and a bounce's mirror rays fill their packets better from
  // more pixels; and of a preview pass: small, so an edit cuts one short
  // soon, and a coarse pass still has tiles for every thread.
  int tileSize = 32;
  int previewTileSize = 8;
  // Full passes in shaded and normals mode as a wavefront per tile
  // (tile_wavefront.h), the same image as pixel by pixel (false), faster.
  bool wavefront = true;

  bool operator==(const RenderOptions&) const = default;
};

inline constexpr int kMaxRenderSide = 16384;
// More samples than any image needs (a million): an absurd count is refused,
// not rendered for ever.
inline constexpr int kMaxSamplesPerPixel = 1 << 20;

// Throws std::invalid_argument naming the problem for options no image can
// be rendered with (sizes, spp, tile size or light samples not positive, a
// side over kMaxRenderSide, spp over kMaxSamplesPerPixel, a negative depth).
void checkRenderOptions(const RenderOptions& options);

struct PassResult {
  enum class Kind { Preview, Full, Cancelled, Finished };
  Kind kind = Kind::Finished;
  int blockSize = 1;        // pixels per preview pixel side; 1 for a full pass
  int samplesPerPixel = 0;  // full-resolution samples accumulated after the pass
  std::uint64_t rays = 0;   // rays traced by the pass (its finished tiles)
};

// Called from worker threads after each tile (thread-safe callbacks only).
using TileProgress = std::function<void(std::size_t tilesDone, std::size_t tilesInPass)>;

class ProgressiveRenderer {
 public:
  // The view must be the geometry the structure was built from; all three
  // must outlive the renderer and stay unchanged while a pass runs.
  ProgressiveRenderer(const Scene& scene, const SceneGeometryView& view, const Accelerator& accel,
                      RenderOptions options);

  PassResult renderPass(const std::atomic<bool>* cancel = nullptr, const TileProgress& progress = {});
  void restart();  // back to the first pass, film cleared
  // A new camera: restart() with it; the geometry and structure stay.
  void setCamera(const Camera& camera);
  // The same scene in another structure (a rebuilt one swapped in): the
  // film and schedule stay, as the image does not change.
  void rebind(const SceneGeometryView& view, const Accelerator& accel);

  bool finished() const;
  // The next pass is the first since the last restart (the coarsest preview).
  bool atFirstPass() const { return m_previewsDone == 0 && m_fullPasses == 0; }
  int samplesPerPixel() const { return m_fullPasses; }
  const RenderOptions& options() const { return m_options; }
  // The displayable image so far: the latest preview until the first full
  // pass, then the film's mean; in cost mode, mapped through the heat ramp.
  Image image() const;
  // The same into `out`, reusing its storage: a session publishes a frame
  // per pass, and a new image of a megapixel would cost more than the pass.
  void imageInto(Image& out) const;
  // The raw film mean (cost mode: cells, objects, their sum per pixel).
  Image rawImage() const;

 private:
  int currentBlockSize() const;  // of the next pass: 8, 4, 2 or 1
  glm::vec3 sample(const Tracer& tracer, float px, float py, Pcg32& rng) const;

  RenderOptions m_options;
  const Scene& m_scene;
  std::optional<Tracer> m_tracer;         // re-made by rebind()
  std::optional<Tracer> m_previewTracer;  // the same, with previewMaxDepth
  PinholeCamera m_camera;
  Film m_film;
  bool m_filmStale = true;  // holds samples of before the last restart
  Image m_preview;
  std::vector<int> m_previewBlocks;  // still to run, in order
  std::size_t m_previewsDone = 0;
  int m_fullPasses = 0;
};

// The whole render at once (the command line): no previews, `options.spp`
// full passes. Progress reports tiles done over all passes. Returns the
// displayable image (see ProgressiveRenderer::image); a cancelled render
// returns what was accumulated.
Image render(const Scene& scene, const SceneGeometryView& view, const Accelerator& accel, RenderOptions options,
             const std::atomic<bool>* cancel = nullptr, const TileProgress& progress = {});

// Cost mode: raw per-pixel counts (channel z = cells + objects) to colours,
// in place.
void applyCostHeatMap(Image& image, float scale);

}  // namespace hgrid
