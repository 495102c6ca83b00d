// The tracer against closed forms and oracles: the radiance of a diffuse
// sphere under one point light computed by hand, no shadow acne on a lit
// sphere far from the origin, the same image from every structure, and the
// cost and normals modes against what brute force and geometry dictate.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>

#include "render/heat_ramp.h"
#include "render/pinhole_camera.h"
#include "render/render_fixtures.h"
#include "render/tracer.h"

using namespace hgrid;
using hgrid::test::PreparedScene;

namespace {

// One diffuse sphere of radius 1 at the origin, camera on -Y looking at it
// with a 90 degree field of view, nothing else.
Scene lonelySphere(glm::vec3 centre = glm::vec3(0.0f), glm::vec3 cameraFrom = {0.0f, -5.0f, 0.0f}) {
  Scene scene;
  scene.materials[0] = {"white", {0.9f, 0.6f, 0.3f}, 0.0f, 0.7f, 0.0f, 1.0f, 0.0f, {}};
  SceneObject s;
  s.kind = ShapeKind::Sphere;
  s.transform.translation = centre;
  scene.add(s);
  scene.camera = {cameraFrom, centre, {0.0f, 0.0f, 1.0f}, 90.0f};
  return scene;
}

std::size_t countDiffering(const Image& a, const Image& b, float tolerance) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec3 d = glm::abs(a.pixels[i] - b.pixels[i]);
    if (std::max({d.x, d.y, d.z}) > tolerance) ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("a diffuse sphere under one point light has the analytic radiance", "[render]") {
  Scene scene = lonelySphere();
  const glm::vec3 lightPos{3.0f, -4.0f, 2.0f};
  const float intensity = 20.0f;
  scene.pointLights.push_back({lightPos, glm::vec3(intensity), true});
  PreparedScene p(scene, AccelKind::Brute);
  const Tracer tracer(p.scene, p.view, *p.accel);

  // Pixel (17, 14) of 32x32 at its centre, by hand: u = 2 * 17.5 / 32 - 1,
  // v = 1 - 2 * 14.5 / 32; forward +Y, right +X, up +Z, tan(45 deg) = 1.
  const float u = 2.0f * 17.5f / 32.0f - 1.0f, v = 1.0f - 2.0f * 14.5f / 32.0f;
  const glm::vec3 o{0.0f, -5.0f, 0.0f};
  const glm::vec3 d = glm::normalize(glm::vec3(u, 1.0f, v));
  const Ray camRay = PinholeCamera(scene.camera, 32, 32).ray(17.5f, 14.5f);
  REQUIRE(camRay.direction.x == Approx(d.x).margin(1e-6));
  REQUIRE(camRay.direction.y == Approx(d.y).margin(1e-6));
  REQUIRE(camRay.direction.z == Approx(d.z).margin(1e-6));

  // |o + t d| = 1: t = -(o.d) - sqrt((o.d)^2 - (o.o - 1)), in double.
  const double od = double(glm::dot(o, d)), oo = double(glm::dot(o, o));
  const double t = -od - std::sqrt(od * od - (oo - 1.0));
  const glm::dvec3 hit = glm::dvec3(o) + t * glm::dvec3(d);
  const glm::dvec3 n = hit;  // unit sphere at the origin
  const glm::dvec3 toLight = glm::dvec3(lightPos) - hit;
  const double r2 = glm::dot(toLight, toLight);
  const double cosTheta = glm::dot(n, toLight) / std::sqrt(r2);
  REQUIRE(cosTheta > 0.2);
  // Convention of tracer.h: L = kd * baseColor * I cos / r^2.
  const glm::dvec3 expected = 0.7 * glm::dvec3(0.9, 0.6, 0.3) * (double(intensity) * cosTheta / r2);

  Pcg32 rng(1, 1);
  const glm::vec3 got = tracer.radiance(Ray{o, d}, rng);
  for (int c = 0; c < 3; ++c) CHECK(double(got[c]) == Approx(expected[c]).epsilon(1e-4));

  // The same light without falloff: L = kd * baseColor * I cos.
  p.scene.pointLights.front().falloff = false;
  const Tracer flat(p.scene, p.view, *p.accel);
  const glm::vec3 gotFlat = flat.radiance(Ray{o, d}, rng);
  CHECK(double(gotFlat.x) == Approx(0.7 * 0.9 * intensity * cosTheta).epsilon(1e-4));
}

TEST_CASE("a lit sphere far from the origin shows no self-shadow acne", "[render]") {
  // Far from the origin a float ulp is large: a scene-epsilon offset tuned
  // for unit scenes would either leak or self-shadow here; ulps along the
  // normal do neither. Every pixel facing the light must be lit.
  const glm::vec3 centre{5000.0f, -3000.0f, 1200.0f};
  for (const float radius : {1.0f, 1e-2f}) {
    Scene scene = lonelySphere(centre, centre + glm::vec3(0.0f, -2.5f * radius, 1.0f * radius));
    scene.objects[0].transform.scale = glm::vec3(radius);
    const glm::vec3 lightPos = centre + radius * glm::vec3(30.0f, -50.0f, 40.0f);
    scene.pointLights.push_back({lightPos, glm::vec3(1.0f), false});
    const PreparedScene p(scene, AccelKind::HierarchicalGrid);
    const Tracer tracer(p.scene, p.view, *p.accel);
    const PinholeCamera camera(scene.camera, 48, 48);
    int litPixels = 0, dark = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) {
        const Ray ray = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
        Hit hit;
        if (!p.accel->intersect(ray, hit)) continue;
        const SurfacePoint s = tracer.surfaceAt(ray, hit);
        // Clear of the terminator, where the answer is legitimately close to 0.
        if (glm::dot(s.normal, glm::normalize(lightPos - s.position)) < 1e-2f) continue;
        ++litPixels;
        Pcg32 rng(7, 7);
        if (!(tracer.radiance(ray, rng).x > 0.0f)) ++dark;
      }
    INFO("radius " << radius);
    CHECK(litPixels > 100);
    CHECK(dark == 0);
  }
}

TEST_CASE("every structure renders the same image", "[render]") {
  RenderOptions options;
  options.width = options.height = 40;
  options.spp = 2;
  options.seed = 11;
  const Image reference = PreparedScene(test::mixedScene(), AccelKind::Brute).render(options);
  for (const AccelKind kind : {AccelKind::Grid, AccelKind::InteractiveGrid, AccelKind::HierarchicalGrid,
                               AccelKind::Bvh, AccelKind::Embree}) {
    INFO(accelName(kind));
    const Image image = PreparedScene(test::mixedScene(), kind).render(options);
    REQUIRE(image.pixels.size() == reference.pixels.size());
    if (kind != AccelKind::Embree) {
      // Same kernels, same closest hit: bit-identical.
      CHECK(std::memcmp(image.pixels.data(), reference.pixels.data(), image.pixels.size() * sizeof(glm::vec3)) == 0);
    } else {
      // Embree's own sphere and triangle kernels round differently, which can
      // move a hit point by an ulp and flip a grazing shadow ray: allow a few
      // pixels out of 1,600 to differ by more than 1e-3.
      CHECK(countDiffering(image, reference, 1e-3f) <= image.pixels.size() / 100);
    }
  }
}

TEST_CASE("cost mode counts what brute force tests", "[render]") {
  // Brute force tests every object for every ray and visits no cell: the raw
  // cost of each pixel is the object count, and the heat map is white.
  Scene scene = test::mixedScene();
  scene.objects.pop_back();  // the mesh instance would add its BVH's counts
  const PreparedScene p(scene, AccelKind::Brute);
  RenderOptions options;
  options.width = options.height = 16;
  options.spp = 1;
  options.mode = RenderMode::Cost;
  ProgressiveRenderer renderer(p.scene, p.view, *p.accel, options);
  while (!renderer.finished()) renderer.renderPass();
  const Image raw = renderer.rawImage();
  for (const glm::vec3& c : raw.pixels) {
    REQUIRE(c.x == 0.0f);
    REQUIRE(c.y == float(scene.objects.size()));
    REQUIRE(c.z == float(scene.objects.size()));
  }
  for (const glm::vec3& c : renderer.image().pixels) REQUIRE(c == glm::vec3(1.0f));
  CHECK(heatRamp(0.0f) == glm::vec3(0.0f));
  const glm::vec3 mid = heatRamp(0.5f);  // halfway from cyan (0.4) to green (0.6)
  CHECK(mid.x == 0.0f);
  CHECK(mid.y == 1.0f);
  CHECK(mid.z == Approx(0.5f));
  CHECK(heatRamp(2.0f) == glm::vec3(1.0f));
}

TEST_CASE("normals mode shows the facing normal", "[render]") {
  const PreparedScene p(lonelySphere(), AccelKind::Grid);
  const Tracer tracer(p.scene, p.view, *p.accel);
  // Straight at the sphere from -Y: normal (0, -1, 0) -> colour (0.5, 0, 0.5).
  const glm::vec3 c = tracer.normalColor(Ray{{0.0f, -5.0f, 0.0f}, {0.0f, 1.0f, 0.0f}});
  CHECK(c.x == Approx(0.5f));
  CHECK(c.y == Approx(0.0f).margin(1e-6));
  CHECK(c.z == Approx(0.5f));
  CHECK(tracer.normalColor(Ray{{0.0f, -5.0f, 0.0f}, {0.0f, -1.0f, 0.0f}}) == glm::vec3(0.0f));
}
