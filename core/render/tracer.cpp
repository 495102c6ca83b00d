#include "render/tracer.h"

#include <cmath>
#include <variant>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "math/float_util.h"

namespace hgrid {

namespace {
thread_local std::uint64_t t_raysTraced = 0;
}  // namespace

std::uint64_t raysTracedOnThisThread() { return t_raysTraced; }

Tracer::Tracer(const Scene& scene, const SceneGeometryView& view, const Accelerator& accel, TraceOptions options)
    : m_scene(scene), m_view(view), m_accel(accel), m_options(options) {}

SurfacePoint Tracer::surfaceAt(const Ray& ray, const Hit& hit) const {
  SurfacePoint s;
  s.position = ray.at(hit.t);
  const Shape& shape = m_view.geometry.shape(hit.object);
  glm::vec3 n;
  if (const auto* sphere = std::get_if<Sphere>(&shape)) {
    n = (s.position - sphere->center) / sphere->radius;
  } else if (const auto* tri = std::get_if<Triangle>(&shape)) {
    n = tri->geometricNormal();
  } else {
    const auto& mesh = std::get<MeshInstance>(shape);
    n = mesh.normalToWorld * mesh.blas->mesh().triangle(hit.primitive).geometricNormal();
  }
  n = glm::normalize(n);
  // Turn the normal to the side the ray came from: shadow and mirror rays
  // leave from that side (there is no transmission).
  s.normal = glm::dot(n, ray.direction) > 0.0f ? -n : n;
  s.material = &m_scene.materials[m_scene.objects[m_view.objectIndex[hit.object]].material];
  return s;
}

std::optional<LightSample> Tracer::lightFrom(const SurfacePoint& s, const glm::vec3& origin, const glm::vec3& toEye,
                                             const glm::vec3& target, const glm::vec3& intensity,
                                             bool falloff) const {
  // Shade from the surface point itself; only the shadow ray starts at the
  // offset origin. Far from the world origin the offset spans many ulps of
  // each coordinate, which on a small object would skew the light direction.
  const glm::vec3 toLight = target - s.position;
  const float distance2 = glm::dot(toLight, toLight);
  if (!(distance2 > 0.0f)) return std::nullopt;
  const glm::vec3 wi = toLight / std::sqrt(distance2);
  const float cosTheta = glm::dot(s.normal, wi);
  if (cosTheta <= 0.0f) return std::nullopt;

  const Material& m = *s.material;
  const glm::vec3 irradiance = intensity * (falloff ? cosTheta / distance2 : cosTheta);
  float highlight = 0.0f;
  if (m.specular > 0.0f) {
    const glm::vec3 mirrored = 2.0f * cosTheta * s.normal - wi;
    const float rv = glm::dot(mirrored, toEye);
    if (rv > 0.0f) highlight = m.specular * std::pow(rv, m.phongExponent);
  }
  return LightSample{shadowRayTo(origin, target), (m.diffuse * m.baseColor + glm::vec3(highlight)) * irradiance};
}

void Tracer::lightSamples(const SurfacePoint& s, const glm::vec3& toEye, Pcg32& rng,
                          std::vector<LightSample>& out) const {
  const glm::vec3 origin = offsetRayOrigin(s.position, s.normal);
  std::uint32_t lightPoint = 0;
  const auto add = [&](std::optional<LightSample> sample) {
    if (sample) {
      sample->lightPoint = lightPoint;
      out.push_back(*sample);
    }
    ++lightPoint;
  };
  for (const PointLight& light : m_scene.pointLights)
    add(lightFrom(s, origin, toEye, light.position, light.intensity, light.falloff));

  // Stratified n x n jittered points on each parallelogram; each stands for
  // A/N of its area and radiates L cos(theta_l) towards the surface.
  const int n = m_options.areaLightSamplesPerAxis;
  const float invN = 1.0f / float(n);
  for (const AreaLight& light : m_scene.areaLights) {
    const glm::vec3 cross = glm::cross(light.edgeU, light.edgeV);
    const float area = glm::length(cross);
    if (!(area > 0.0f)) {
      lightPoint += std::uint32_t(n * n);
      continue;
    }
    const glm::vec3 lightNormal = cross / area;
    const float weight = area * invN * invN;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float su = (float(i) + rng.uniform()) * invN, sv = (float(j) + rng.uniform()) * invN;
        const glm::vec3 target = light.corner + su * light.edgeU + sv * light.edgeV;
        const float lightCos = glm::dot(lightNormal, glm::normalize(s.position - target));
        if (lightCos <= 0.0f) {  // the surface is behind the light
          ++lightPoint;
          continue;
        }
        add(lightFrom(s, origin, toEye, target, light.radiance * (lightCos * weight), true));
      }
  }
}

void Tracer::shadowRaysBlocked(std::span<const Ray> rays, std::span<std::uint8_t> blocked, int depth) const {
  t_raysTraced += rays.size();
  m_accel.occludedBatch(rays, blocked, depth == 0 ? RayCoherence::Coherent : RayCoherence::Divergent);
}

glm::vec3 Tracer::directLight(std::span<const LightSample> samples, std::span<const std::uint8_t> blocked) {
  // A blocked sample adds zero, as the sum over every light point did.
  glm::vec3 sum(0.0f);
  for (std::size_t i = 0; i < samples.size(); ++i) sum += blocked[i] ? glm::vec3(0.0f) : samples[i].radiance;
  return sum;
}

glm::vec3 Tracer::directLight(const SurfacePoint& s, const glm::vec3& toEye, Pcg32& rng) const {
  thread_local std::vector<LightSample> samples;
  samples.clear();
  lightSamples(s, toEye, rng, samples);
  glm::vec3 sum(0.0f);
  for (const LightSample& sample : samples) {
    ++t_raysTraced;
    sum += m_accel.occluded(sample.shadowRay) ? glm::vec3(0.0f) : sample.radiance;
  }
  return sum;
}

bool Tracer::addBounce(const Hit& hit, const SurfacePoint& s, const glm::vec3& direct, int depth, Ray& ray,
                       glm::vec3& result, glm::vec3& throughput) const {
  if (!hit.valid()) {
    result += throughput * m_scene.background;
    return false;
  }
  const Material& m = *s.material;
  result += throughput * (m.emission + m.ambient * m.baseColor + direct);
  if (m.mirror <= 0.0f || depth >= m_options.maxDepth) return false;
  throughput *= m.mirror;
  const glm::vec3 reflected = ray.direction - 2.0f * glm::dot(ray.direction, s.normal) * s.normal;
  ray = Ray{offsetRayOrigin(s.position, s.normal), glm::normalize(reflected)};
  return true;
}

glm::vec3 Tracer::radianceFrom(Ray ray, int depth, glm::vec3 result, glm::vec3 throughput, Pcg32& rng) const {
  // Mirror bounces as a loop with a throughput, not recursion.
  for (;; ++depth) {
    Hit hit;
    ++t_raysTraced;
    if (!m_accel.intersect(ray, hit)) hit = Hit{};
    const SurfacePoint s = hit.valid() ? surfaceAt(ray, hit) : SurfacePoint{};
    const glm::vec3 direct = hit.valid() ? directLight(s, -ray.direction, rng) : glm::vec3(0.0f);
    if (!addBounce(hit, s, direct, depth, ray, result, throughput)) return result;
  }
}

glm::vec3 Tracer::radiance(const Ray& primary, Pcg32& rng) const {
  return radianceFrom(primary, 0, glm::vec3(0.0f), glm::vec3(1.0f), rng);
}

void Tracer::primaryHits(std::span<const Ray> rays, std::span<Hit> hits) const {
  t_raysTraced += rays.size();
  m_accel.intersectBatch(rays, hits, RayCoherence::Coherent);
}

void Tracer::mirrorHits(std::span<const Ray> rays, std::span<Hit> hits) const {
  t_raysTraced += rays.size();
  m_accel.intersectBatch(rays, hits, RayCoherence::Divergent);
}

glm::vec3 Tracer::normalColor(const Ray& ray, const Hit& hit) const {
  if (!hit.valid()) return glm::vec3(0.0f);
  return 0.5f * (surfaceAt(ray, hit).normal + glm::vec3(1.0f));
}

glm::vec3 Tracer::normalColor(const Ray& ray) const {
  Hit hit;
  ++t_raysTraced;
  if (!m_accel.intersect(ray, hit)) hit = Hit{};
  return normalColor(ray, hit);
}

TraversalCounters Tracer::cost(const Ray& ray) const {
  TraversalCounters counters;
  Hit hit;
  ++t_raysTraced;
  m_accel.intersect(ray, hit, &counters);
  return counters;
}

}  // namespace hgrid
