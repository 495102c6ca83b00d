#include "accel/scene_fixtures.h"

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "accel/embree/embree_accel.h"
#include "check/hit_check.h"

namespace hgrid::test {

void populate(SceneGeometry& geometry, const SceneSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const auto sizeOf = [&] {
    const float lo = std::log10(spec.minRelativeSize), hi = std::log10(spec.maxRelativeSize);
    return spec.extent * std::pow(10.0f, lo + (hi - lo) * u(rng));
  };
  const auto point = [&] { return spec.extent * glm::vec3(u(rng), u(rng), u(rng)); };
  const auto mesh = std::make_shared<const MeshBlas>(makeUvSphereMesh(glm::vec3(0.0f), 1.0f, 8, 12));
  for (std::size_t i = 0; i < spec.count; ++i) {
    ShapeMix kind = spec.mix;
    if (kind == ShapeMix::Mixed) kind = ShapeMix(i % 3);
    const glm::vec3 c = point();
    const float size = sizeOf();
    switch (kind) {
      case ShapeMix::Spheres: geometry.add(makeSphere(c, 0.5f * size)); break;
      case ShapeMix::Triangles: {
        const auto corner = [&] { return c + size * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f); };
        geometry.add(makeTriangle(corner(), corner(), corner()));
        break;
      }
      default: {
        const glm::mat4 m = glm::translate(glm::mat4(1.0f), c) *
                            glm::rotate(glm::mat4(1.0f), 6.2831853f * u(rng), glm::vec3(u(rng), 1.0f, u(rng))) *
                            glm::scale(glm::mat4(1.0f), glm::vec3(0.5f * size, 0.3f * size, 0.4f * size));
        geometry.add(makeMeshInstance(mesh, m));
      }
    }
  }
}

std::vector<AccelConfig> structuresUnderTest() {
  AccelSettings b4;
  b4.branching = 4;
  std::vector<AccelConfig> configs{
      {AccelKind::Grid, {}, "grid"},
      {AccelKind::InteractiveGrid, {}, "igrid"},
      {AccelKind::HierarchicalGrid, {}, "hgrid (branching 2)"},
      {AccelKind::HierarchicalGrid, b4, "hgrid (branching 4)"},
      {AccelKind::Bvh, {}, "bvh"},
  };
  for (EmbreeMode mode : allEmbreeModes()) {
    AccelSettings settings;
    settings.embreeMode = mode;
    configs.push_back({AccelKind::Embree, settings, "embree (" + std::string(embreeModeName(mode)) + ")"});
  }
  // The static builds the benchmarks trace beside the viewport's dynamic one.
  for (EmbreeBuild build : {EmbreeBuild::StaticMedium, EmbreeBuild::StaticHigh}) {
    AccelSettings settings;
    settings.embreeBuild = build;
    configs.push_back({AccelKind::Embree, settings, "embree (" + std::string(embreeBuildName(build)) + ")"});
  }
  return configs;
}

Tolerance toleranceFor(AccelKind kind) { return toleranceBetween(AccelKind::Brute, kind); }

}  // namespace hgrid::test
