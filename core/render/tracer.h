// Whitted-style ray tracing of a Scene through any Accelerator (design.md,
// "render/"). At each hit: emission, ambient (ka * baseColor), direct light
// from point lights and from area lights (stratified, jittered samples on
// the parallelogram) with shadow rays, Lambert diffuse and Phong highlights,
// then a mirror ray to a set depth; a miss returns the background.
//
// Shading convention (documented, and what the closed-form test checks). It
// is the Whitted/NFF one the SPD scenes are defined in: kd scales irradiance
// straight into radiance (a physical Lambert BRDF would be kd baseColor / pi,
// so a scene in physical units divides its light intensities by pi).
//   irradiance of a point light    E = I cos(theta) / r^2, or I cos(theta)
//                                  for a light without falloff (scene.h)
//   irradiance of an area sample   E = L cos(theta) cos(theta_l) A / (N d^2)
//   diffuse radiance               kd * baseColor * E
//   Phong highlight radiance       ks * max(0, R.V)^n * E    (R: mirrored light direction)
//   ambient radiance               ka * baseColor            (unit ambient light)
//   mirror                         mirror * radiance of the reflected ray (untinted)
// Shadow and reflection rays start at offsetRayOrigin (Ray Tracing Gems ch. 6)
// of the hit point along the geometric normal turned to the side the ray
// leaves from: ulps that scale with the point, never a scene epsilon. Rays to
// a light stop short of it by kShadowRayShortening of their length, so the
// light's own emissive geometry, which sits at the light, does not shadow it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "accel/accelerator.h"
#include "render/sampler.h"
#include "scene/scene.h"
#include "scene/scene_shapes.h"

namespace hgrid {

// Relative: a shadow ray to a light point at distance d ends at d * (1 - 1e-4).
// Far above float rounding of the hit distance (~1e-7 relative), far below
// any gap a scene would model between a light and an occluder.
inline constexpr float kShadowRayShortening = 1e-4f;

// The shadow ray from `origin` (the offset hit point) to a light point `target`.
inline Ray shadowRayTo(const glm::vec3& origin, const glm::vec3& target) {
  const glm::vec3 path = target - origin;
  const float length = glm::length(path);
  return Ray{origin, path / length, 0.0f, length * (1.0f - kShadowRayShortening)};
}

struct TraceOptions {
  int maxDepth = 5;                 // mirror bounces after the primary hit
  int areaLightSamplesPerAxis = 2;  // stratified n x n shadow rays per area light per sample

  bool operator==(const TraceOptions&) const = default;
};

// One light point's share of a hit's direct light, before its shadow ray is
// traced: the shadow ray, and the light it brings when not blocked.
struct LightSample {
  Ray shadowRay;
  glm::vec3 radiance{0.0f};
  std::uint32_t lightPoint = 0;  // which: point light i, then the area lights' samples in order
};

// A hit made ready for shading: position, unit geometric normal facing the
// incoming ray, and the object's material.
struct SurfacePoint {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  const Material* material = nullptr;
};

// Rays (closest-hit and any-hit) traced by Tracers on the calling thread
// since it started; the renderer takes the difference around each tile.
std::uint64_t raysTracedOnThisThread();

class Tracer {
 public:
  // The view must be the geometry the structure was built from. Keeps
  // references; all three must outlive the tracer.
  Tracer(const Scene& scene, const SceneGeometryView& view, const Accelerator& accel, TraceOptions options = {});

  // Radiance along a camera ray; rng draws the area light samples.
  glm::vec3 radiance(const Ray& ray, Pcg32& rng) const;
  // Normals mode: the first hit's facing geometric normal n as 0.5 (n + 1); black on a miss.
  glm::vec3 normalColor(const Ray& ray) const;
  // Cost mode: cells visited and objects tested by the primary ray.
  TraversalCounters cost(const Ray& ray) const;

  // The shading frame of a hit of `ray` (exposed for tests).
  SurfacePoint surfaceAt(const Ray& ray, const Hit& hit) const;

  // The steps of radiance(), for the renderer's wavefront (tile_wavefront.h),
  // which traces each step's rays of a whole tile in one batch:
  //  * the closest hits of camera rays (counted as traced rays), Hit{} for a miss;
  void primaryHits(std::span<const Ray> rays, std::span<Hit> hits) const;
  //  * normals mode's colour of a camera ray's hit (or miss);
  glm::vec3 normalColor(const Ray& ray, const Hit& hit) const;
  //  * the light samples of a hit (appended to `out`, drawing on rng as
  //    radiance() does), the any-hits of their shadow rays (counted; from
  //    the camera rays' hits, depth 0, a coherent batch, from a bounce's a
  //    divergent one), and the direct light they sum to, blocked[i] for
  //    sample i;
  void lightSamples(const SurfacePoint& s, const glm::vec3& toEye, Pcg32& rng, std::vector<LightSample>& out) const;
  void shadowRaysBlocked(std::span<const Ray> rays, std::span<std::uint8_t> blocked, int depth) const;
  static glm::vec3 directLight(std::span<const LightSample> samples, std::span<const std::uint8_t> blocked);
  //  * one bounce of a path: a miss adds the background to `result` and
  //    ends the path; a hit adds its emitted, ambient and direct light and
  //    returns whether a mirror ray follows, `ray` then the mirror ray and
  //    `throughput` its weight (s: surfaceAt(ray, hit) for a hit);
  bool addBounce(const Hit& hit, const SurfacePoint& s, const glm::vec3& direct, int depth, Ray& ray,
                 glm::vec3& result, glm::vec3& throughput) const;
  //  * the closest hits of the mirror rays of a bounce (counted), as a
  //    divergent batch: in tile order, neighbours leave the same surface,
  //    in directions a curved one spreads apart.
  void mirrorHits(std::span<const Ray> rays, std::span<Hit> hits) const;

 private:
  // The bounces from `ray` on, depth `depth`, with what came before.
  glm::vec3 radianceFrom(Ray ray, int depth, glm::vec3 result, glm::vec3 throughput, Pcg32& rng) const;
  glm::vec3 directLight(const SurfacePoint& s, const glm::vec3& toEye, Pcg32& rng) const;
  // The sample of a light point `target` whose irradiance is intensity *
  // cos / d^2 (or intensity * cos without falloff): its shadow ray and its
  // diffuse + Phong radiance; none when the point is behind the surface.
  std::optional<LightSample> lightFrom(const SurfacePoint& s, const glm::vec3& origin, const glm::vec3& toEye,
                                       const glm::vec3& target, const glm::vec3& intensity, bool falloff) const;

  const Scene& m_scene;
  const SceneGeometryView& m_view;
  const Accelerator& m_accel;
  TraceOptions m_options;
};

}  // namespace hgrid
