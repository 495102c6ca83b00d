// The progressive schedule and its guarantees: previews then full passes,
// bit-identical images whatever the thread count, cancellation between
// tiles, and convergence: relative MSE against a many-sample render of a
// soft-shadow scene falls as 1/spp.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstring>
#include <vector>

#include <tbb/task_arena.h>

#include "render/render_fixtures.h"

using namespace hgrid;
using hgrid::test::PreparedScene;

namespace {

bool bitIdentical(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec3)) == 0;
}

// Mean over pixels and channels of (x - ref)^2, over the mean of ref^2.
double relativeMse(const Image& x, const Image& ref) {
  double err = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < x.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = double(x.pixels[i][c]) - double(ref.pixels[i][c]);
      err += d * d;
      norm += double(ref.pixels[i][c]) * double(ref.pixels[i][c]);
    }
  return err / norm;
}

// A matte floor and sphere under one area light only: soft shadows are the
// noise; no mirror, no point light.
Scene softShadowScene() {
  Scene scene = test::mixedScene();
  scene.pointLights.clear();
  for (Material& m : scene.materials) m.mirror = 0.0f;
  scene.areaLights.front().corner = {-1.0f, -1.5f, 3.0f};
  scene.areaLights.front().edgeU = {2.0f, 0.0f, 0.0f};
  scene.areaLights.front().edgeV = {0.0f, -1.0f, 0.0f};
  return scene;
}

}  // namespace

TEST_CASE("the progressive schedule runs previews, then full passes", "[render]") {
  const PreparedScene p(test::mixedScene(), AccelKind::HierarchicalGrid);
  RenderOptions options;
  options.width = 37;
  options.height = 29;  // not a multiple of any block or tile size
  options.spp = 3;
  options.tileSize = 8;
  ProgressiveRenderer renderer(p.scene, p.view, *p.accel, options);
  using Kind = PassResult::Kind;
  const std::vector<std::pair<Kind, int>> expected{{Kind::Preview, 8}, {Kind::Preview, 4}, {Kind::Preview, 2},
                                                   {Kind::Full, 1},    {Kind::Full, 1},    {Kind::Full, 1}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const PassResult r = renderer.renderPass();
    CHECK(r.kind == expected[i].first);
    CHECK(r.blockSize == expected[i].second);
    if (r.kind == Kind::Preview) {
      // Each preview pixel fills its block: the top-left block is uniform.
      const Image preview = renderer.image();
      for (int y = 0; y < r.blockSize; ++y)
        for (int x = 0; x < r.blockSize; ++x) CHECK(preview.at(x, y) == preview.at(0, 0));
    }
  }
  CHECK(renderer.renderPass().kind == Kind::Finished);
  CHECK(renderer.samplesPerPixel() == 3);
  // Previews do not leak into the film: the result is the one-shot render.
  CHECK(bitIdentical(renderer.image(), p.render(options)));
}

TEST_CASE("a cancelled pass is not counted and runs again", "[render]") {
  const PreparedScene p(test::mixedScene(), AccelKind::Bvh);
  RenderOptions options;
  options.width = options.height = 32;
  options.spp = 1;
  options.previews = false;
  ProgressiveRenderer renderer(p.scene, p.view, *p.accel, options);
  const std::atomic<bool> cancel{true};
  const PassResult r = renderer.renderPass(&cancel);
  CHECK(r.kind == PassResult::Kind::Cancelled);
  CHECK(renderer.samplesPerPixel() == 0);
  CHECK(renderer.renderPass().kind == PassResult::Kind::Full);
  CHECK(bitIdentical(renderer.image(), p.render(options)));
}

TEST_CASE("the same seed gives bit-identical images on 1 and 2 threads", "[render]") {
  const PreparedScene p(test::mixedScene(), AccelKind::HierarchicalGrid);
  RenderOptions options;
  options.width = options.height = 48;
  options.spp = 2;
  options.tileSize = 8;
  options.seed = 42;
  for (const RenderMode mode : {RenderMode::Shaded, RenderMode::Cost, RenderMode::Normals}) {
    INFO(renderModeName(mode));
    options.mode = mode;
    Image one, two;
    tbb::task_arena(1).execute([&] { one = p.render(options); });
    tbb::task_arena(2).execute([&] { two = p.render(options); });
    CHECK(bitIdentical(one, two));
  }
  // And another seed gives another image.
  Image other = p.render(options);
  options.seed = 43;
  options.mode = RenderMode::Shaded;
  CHECK_FALSE(bitIdentical(p.render(options), other));
}

TEST_CASE("relative MSE falls as 1/spp", "[render]") {
  const PreparedScene p(softShadowScene(), AccelKind::Brute);
  RenderOptions options;
  options.width = options.height = 32;
  options.seed = 1000;
  options.spp = 1024;
  const Image reference = p.render(options);

  // Least-squares slope of log MSE over log spp, each MSE averaged over a
  // few seeds so one lucky image does not tilt the line.
  const std::vector<int> spps{1, 4, 16, 64};
  std::vector<double> xs, ys;
  for (const int spp : spps) {
    double mse = 0.0;
    constexpr int kSeeds = 3;
    for (int s = 0; s < kSeeds; ++s) {
      options.spp = spp;
      options.seed = std::uint64_t(1 + s);
      mse += relativeMse(p.render(options), reference) / kSeeds;
    }
    xs.push_back(std::log(double(spp)));
    ys.push_back(std::log(mse));
  }
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    mx += xs[i] / double(xs.size());
    my += ys[i] / double(xs.size());
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    sxy += (xs[i] - mx) * (ys[i] - my);
    sxx += (xs[i] - mx) * (xs[i] - mx);
  }
  const double slope = sxy / sxx;
  INFO("slope " << slope << ", MSE at 1 spp " << std::exp(ys.front()) << ", at 64 spp " << std::exp(ys.back()));
  CHECK(slope > -1.3);
  CHECK(slope < -0.7);
}
