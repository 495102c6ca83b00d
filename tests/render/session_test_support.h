// What the RenderSession tests share: small render options that converge in
// a few passes, a from-scratch render of a scene as the oracle of a
// converged frame, the largest pixel difference, and waiting for the worker
// to go idle (generously: the ThreadSanitizer build is slow).
#pragma once

#include <algorithm>
#include <chrono>
#include <memory>

#include <catch2/catch.hpp>
#include <glm/common.hpp>

#include "render/render_fixtures.h"
#include "render/render_session.h"

namespace hgrid::test {

inline constexpr std::chrono::seconds kSessionWait{120};

inline RenderOptions smallOptions() {
  RenderOptions o;
  o.width = 40;
  o.height = 32;
  o.spp = 2;
  o.tileSize = 8;
  o.trace.maxDepth = 2;
  o.trace.areaLightSamplesPerAxis = 1;
  return o;
}

inline Image reference(const Scene& scene, const RenderOptions& options) {
  return PreparedScene(scene, scene.settings.accel).render(options);
}

// Largest channel difference over the image; the images must be the same size.
inline float largestDifference(const Image& a, const Image& b) {
  REQUIRE(a.width == b.width);
  REQUIRE(a.height == b.height);
  float worst = 0.0f;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec3 d = glm::abs(a.pixels[i] - b.pixels[i]);
    worst = std::max({worst, d.x, d.y, d.z});
  }
  return worst;
}

inline std::shared_ptr<const Frame> idle(RenderSession& session) {
  auto frame = session.waitUntilIdle(kSessionWait);
  REQUIRE(frame);
  return frame;
}

}  // namespace hgrid::test
