// The batch seam (Accelerator::intersectBatch / occludedBatch) against the
// single-ray calls of the same structure, which the other accel tests check
// against brute force: every structure (brute force, the grids, the BVH,
// Embree in every edit mode and build, with single rays and with ray
// streams), on mixed, sphere-only and triangle-only random scenes and the
// sphereflake, for random, hard-case and camera rays, with both coherence
// hints. Every batch answer agrees with brute force by `hgrid check`'s rule,
// and, in batches of every awkward length (empty, one ray, around Embree's
// stream size of 256, all of them), is the single-ray answer bit for bit:
// hit or miss, distance, object, primitive and barycentrics. Embree's streams
// are the exception to the second (embree_accel.h): their packet kernels
// round differently, so they are held to the first.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>

#include "accel/accel_oracle_check.h"
#include "accel/embree/embree_accel.h"
#include "accel/scene_fixtures.h"
#include "scene/builtin_scenes.h"
#include "render/tracer.h"
#include "scene/scene_shapes.h"
#include "test_budget.h"

using namespace hgrid;
using namespace hgrid::test;

namespace {

// Every configuration: brute force, the structures under test (the static
// Embree builds among them) and Embree's streams over each build.
std::vector<AccelConfig> batchConfigs() {
  std::vector<AccelConfig> configs{{AccelKind::Brute, {}, "brute"}};
  for (const AccelConfig& config : structuresUnderTest()) configs.push_back(config);
  for (EmbreeBuild build : allEmbreeBuilds()) {
    const AccelSettings settings{.embreeBuild = build, .embreeRays = EmbreeRays::Stream};
    configs.push_back({AccelKind::Embree, settings, embreeConfigLabel(settings)});
  }
  const AccelSettings instanced{.embreeMode = EmbreeMode::Instanced, .embreeRays = EmbreeRays::Stream};
  configs.push_back({AccelKind::Embree, instanced, embreeConfigLabel(instanced)});
  return configs;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// Batches of 0, 1, 255, 256 and 257 rays, then the rest in one: around
// Embree's stream size, and the empty batch.
std::vector<std::span<const Ray>> awkwardBatches(std::span<const Ray> rays) {
  std::vector<std::span<const Ray>> batches;
  std::size_t first = 0;
  for (std::size_t length : {std::size_t(0), std::size_t(1), std::size_t(255), std::size_t(256), std::size_t(257),
                             rays.size()}) {
    const std::size_t n = std::min(length, rays.size() - first);
    batches.push_back(rays.subspan(first, n));
    first += n;
  }
  return batches;
}

// The batch answers against one single-ray call each, bit for bit.
void requireBatchesMatchSingleRays(const Accelerator& accel, std::span<const Ray> rays, RayCoherence coherence) {
  std::vector<Hit> hits(rays.size());
  std::vector<std::uint8_t> blocked(rays.size(), 2);
  for (std::span<const Ray> batch : awkwardBatches(rays)) {
    const std::size_t first = std::size_t(batch.data() - rays.data());
    accel.intersectBatch(batch, std::span(hits).subspan(first, batch.size()), coherence);
    accel.occludedBatch(batch, std::span(blocked).subspan(first, batch.size()), coherence);
  }
  std::size_t hitCount = 0, differences = 0, occlusionDifferences = 0;
  std::string example;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    Hit single;
    const bool found = accel.intersect(rays[i], single);
    if (!found) single = Hit{};
    hitCount += found;
    const Hit& batch = hits[i];
    const bool same = batch.valid() == found && sameBits(batch.t, single.t) && batch.object == single.object &&
                      batch.primitive == single.primitive && sameBits(batch.u, single.u) &&
                      sameBits(batch.v, single.v);
    if (!same && differences++ == 0)
      example = "ray " + std::to_string(i) + " [" + describeRay(rays[i]) + "]: single " +
                (found ? "hit t=" + std::to_string(single.t) : "miss") + ", batch " +
                (batch.valid() ? "hit t=" + std::to_string(batch.t) : "miss");
    if (blocked[i] != std::uint8_t(accel.occluded(rays[i]))) ++occlusionDifferences;
  }
  INFO(example);
  CHECK(differences == 0);
  CHECK(occlusionDifferences == 0);
  CHECK(hitCount > 0);  // the rays reach the scene: the check is not vacuous
}

// The batch answers against brute force, by the rule of `hgrid check`. The
// hard-case rays from `hardFrom` on aim exactly at edges and vertices; for
// Embree's streams only their closest hits are checked there (with the
// rule's allowance for rounding-decided rays): the streams' any-hit packets
// round differently from their closest-hit ones, so a ray through a vertex
// can be blocked and still have no closest hit, and an any-hit answer names
// no hit the rule could place at a decision boundary.
void requireBatchesMatchBrute(const SceneGeometry& g, std::span<const Answer> brute, const AccelConfig& config,
                              const Accelerator& accel, std::span<const Ray> rays, std::size_t hardFrom,
                              RayCoherence coherence) {
  const bool streams = config.settings.embreeRays == EmbreeRays::Stream;
  const std::size_t fullFrom = streams ? hardFrom : rays.size();
  const Tolerance tolerance = toleranceFor(config.kind);
  for (const CheckReport& report :
       {checkAgainstAnswers(g, brute.first(fullFrom), accel, rays.first(fullFrom), tolerance, true, coherence),
        checkAgainstAnswers(g, brute.subspan(fullFrom), accel, rays.subspan(fullFrom), tolerance, false, coherence)}) {
    std::string examples;
    for (const std::string& e : report.examples) examples += e + "\n";
    INFO(examples);
    CHECK(report.mismatches == 0);
    CHECK(report.occlusionMismatches == 0);
  }
}

// Every configuration agrees with brute force through its batch calls; all
// but Embree's streams give exactly their single-ray answers too (streams
// run Embree's packet kernels, which round differently: embree_accel.h).
void requireEveryStructureMatches(const SceneGeometry& g, std::span<const Ray> rays, std::size_t hardFrom,
                                  RayCoherence coherence) {
  BruteForce brute;
  brute.build(g);
  const std::vector<Answer> bruteAnswers = closestHits(brute, rays);
  for (const AccelConfig& config : batchConfigs()) {
    DYNAMIC_SECTION(config.label) {
      const auto accel = makeAccelerator(config.kind, config.settings);
      accel->build(g);
      accel->commit();
      requireBatchesMatchBrute(g, bruteAnswers, config, *accel, rays, hardFrom, coherence);
      if (config.settings.embreeRays == EmbreeRays::Single) requireBatchesMatchSingleRays(*accel, rays, coherence);
    }
  }
}

}  // namespace

TEST_CASE("Batch queries match single rays: random scenes with random and hard-case rays", "[accel][batch]") {
  const ShapeMix mix = GENERATE(ShapeMix::Mixed, ShapeMix::Spheres, ShapeMix::Triangles);
  const RayCoherence coherence = GENERATE(RayCoherence::Incoherent, RayCoherence::Coherent, RayCoherence::Divergent);
  INFO("mix " << int(mix) << ", coherence " << int(coherence));
  SceneGeometry g;
  populate(g, {.mix = mix, .count = 300, .minRelativeSize = 1e-3f, .maxRelativeSize = 0.3f, .seed = 7});
  constexpr std::size_t kRandomRays = test::randomSamples(3000);
  const std::vector<Ray> rays = oracleRays(g, kRandomRays, 11);  // random first, then the hard cases
  requireEveryStructureMatches(g, rays, kRandomRays, coherence);
}

TEST_CASE("Batch queries match single rays: the sphereflake with camera and shadow rays", "[accel][batch]") {
  const Scene scene = makeSphereflakeScene(2);
  const SceneGeometryView view = buildGeometry(scene);
  const Camera& c = scene.camera;
  std::vector<Ray> rays = cameraRays(c, 64, 64);
  // Rays from the camera to the first light: segments, as shadow rays are.
  for (std::size_t i = 0; i < rays.size(); i += 3)
    rays.push_back(shadowRayTo(c.from + 0.01f * rays[i].direction, scene.pointLights.at(0).position));
  requireEveryStructureMatches(view.geometry, rays, rays.size(), RayCoherence::Coherent);
}
