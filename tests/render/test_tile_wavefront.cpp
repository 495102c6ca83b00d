// The renderer's wavefront per tile (render/tile_wavefront.h) against its
// per-pixel path, the oracle: the same scene rendered both ways (the same
// samples and random numbers) gives the same image, pixel for pixel and bit
// for bit, in shaded and normals mode, through the grids' packets and
// through structures that answer batches ray by ray; with point lights, an
// area light and mirrors (the mixed scene), the sphereflake, the triangles
// and the Cornell box, odd image sizes (partial tiles and 8x8 blocks), and
// the same number of rays traced.
#include <catch2/catch.hpp>

#include <cstring>

#include "render/progressive_renderer.h"
#include "render/render_fixtures.h"
#include "scene/builtin_scenes.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

// Renders pass by pass both ways; the images and ray counts must agree.
void requireSameImage(const Scene& scene, AccelKind kind, RenderMode mode, int width, int height) {
  const PreparedScene prepared(scene, kind);
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.spp = 2;
  options.mode = mode;
  options.previews = false;
  options.wavefront = false;
  ProgressiveRenderer perPixel(prepared.scene, prepared.view, *prepared.accel, options);
  options.wavefront = true;
  ProgressiveRenderer wavefront(prepared.scene, prepared.view, *prepared.accel, options);
  while (!perPixel.finished()) {
    const PassResult a = perPixel.renderPass();
    const PassResult b = wavefront.renderPass();
    CHECK(a.rays == b.rays);
    CHECK(a.samplesPerPixel == b.samplesPerPixel);
  }
  REQUIRE(wavefront.finished());
  const Image expected = perPixel.image(), actual = wavefront.image();
  REQUIRE(expected.pixels.size() == actual.pixels.size());
  std::size_t differing = 0, lit = 0;
  for (std::size_t i = 0; i < expected.pixels.size(); ++i) {
    differing += std::memcmp(&expected.pixels[i], &actual.pixels[i], sizeof(glm::vec3)) != 0;
    lit += expected.pixels[i] != glm::vec3(0.0f);
  }
  CHECK(differing == 0);
  CHECK(lit > expected.pixels.size() / 10);  // the scene is in view: the comparison is not vacuous
}

}  // namespace

TEST_CASE("Tile wavefront: the per-pixel image, bit for bit", "[render][wavefront]") {
  const AccelKind kind = GENERATE(AccelKind::HierarchicalGrid, AccelKind::InteractiveGrid, AccelKind::Bvh);
  const RenderMode mode = GENERATE(RenderMode::Shaded, RenderMode::Normals);
  INFO("structure " << accelName(kind) << ", mode " << renderModeName(mode));
  SECTION("mixed scene: point and area light, mirrors") { requireSameImage(mixedScene(), kind, mode, 77, 53); }
  SECTION("sphereflake") { requireSameImage(makeSphereflakeScene(2), kind, mode, 96, 72); }
  SECTION("triangles") { requireSameImage(makeTrianglesScene(), kind, mode, 64, 64); }
  SECTION("cornell") { requireSameImage(makeCornellScene(), kind, mode, 50, 50); }
}
