#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <glm/geometric.hpp>

#include "geometry/input_check.h"
#include "geometry/sphere.h"

using namespace hgrid;

TEST_CASE("Sphere: head-on hit at the analytic distance", "[geometry][sphere]") {
  const Sphere s = makeSphere({0, 0, 5}, 1.0f);
  float t;
  REQUIRE(intersectSphere(s, Ray{{0, 0, 0}, {0, 0, 1}}, 0.0f, kInfinity, t));
  CHECK(t == Approx(4.0f).epsilon(1e-6));
  // Non-unit direction: t scales inversely.
  REQUIRE(intersectSphere(s, Ray{{0, 0, 0}, {0, 0, 2}}, 0.0f, kInfinity, t));
  CHECK(t == Approx(2.0f).epsilon(1e-6));
}

TEST_CASE("Sphere: origin inside hits the far side", "[geometry][sphere][numerics]") {
  const Sphere s = makeSphere({1, 2, 3}, 2.0f);
  float t;
  REQUIRE(intersectSphere(s, Ray{{1, 2, 3}, {1, 0, 0}}, 0.0f, kInfinity, t));
  CHECK(t == Approx(2.0f).epsilon(1e-6));
}

TEST_CASE("Sphere: a tiny sphere 1e5 away is hit accurately", "[geometry][sphere][numerics]") {
  // The naive b^2 - 4ac loses every digit here; the robust form does not.
  const Sphere s = makeSphere({1e5f, 0, 0}, 1e-2f);
  float t;
  REQUIRE(intersectSphere(s, Ray{{0, 0, 0}, {1, 0, 0}}, 0.0f, kInfinity, t));
  CHECK(t == Approx(1e5f - 1e-2f).epsilon(1e-6));
  // Off-centre by 0.9 r: the chord's entry point is still exact to float precision.
  REQUIRE(intersectSphere(s, Ray{{0, 0.009f, 0}, {1, 0, 0}}, 0.0f, kInfinity, t));
  const double expected = 1e5 - std::sqrt(1e-4 - 0.009 * 0.009);
  CHECK(double(t) == Approx(expected).epsilon(1e-6));
}

TEST_CASE("Sphere: grazing rays hit just inside the silhouette and miss just outside", "[geometry][sphere][numerics]") {
  const Sphere s = makeSphere({0, 0, 0}, 1.0f);
  float t;
  CHECK(intersectSphere(s, Ray{{-5, 0.9999f, 0}, {1, 0, 0}}, 0.0f, kInfinity, t));
  CHECK(t == Approx(5.0f - std::sqrt(1.0f - 0.9999f * 0.9999f)).epsilon(1e-5));
  CHECK_FALSE(intersectSphere(s, Ray{{-5, 1.0001f, 0}, {1, 0, 0}}, 0.0f, kInfinity, t));
}

TEST_CASE("Sphere: the interval (tMin, tMax) is respected", "[geometry][sphere]") {
  const Sphere s = makeSphere({0, 0, 0}, 1.0f);
  float t;
  CHECK_FALSE(intersectSphere(s, Ray{{-5, 0, 0}, {1, 0, 0}}, 0.0f, 3.9f, t));
  REQUIRE(intersectSphere(s, Ray{{-5, 0, 0}, {1, 0, 0}}, 4.5f, kInfinity, t));  // far root
  CHECK(t == Approx(6.0f));
  CHECK_FALSE(intersectSphere(s, Ray{{5, 0, 0}, {1, 0, 0}}, 0.0f, kInfinity, t));  // behind
}

TEST_CASE("Sphere: NaN, Inf and non-positive radii are rejected at construction", "[geometry][sphere][input]") {
  const float nan = std::nanf("");
  CHECK_THROWS_AS(makeSphere({nan, 0, 0}, 1.0f), InvalidGeometry);
  CHECK_THROWS_AS(makeSphere({0, kInfinity, 0}, 1.0f), InvalidGeometry);
  CHECK_THROWS_AS(makeSphere({0, 0, 0}, nan), InvalidGeometry);
  CHECK_THROWS_AS(makeSphere({0, 0, 0}, 0.0f), InvalidGeometry);
  CHECK_THROWS_AS(makeSphere({0, 0, 0}, -1.0f), InvalidGeometry);
  CHECK_THROWS_WITH(makeSphere({0, 0, 0}, -1.0f), Catch::Contains("sphere radius"));
}

namespace {

// The nearest root in (0, inf) of |o + t d - c| = r, in long double from
// the float inputs: the oracle for the cases below. False for a miss, and
// `margin` is how far the line passes from the silhouette, relative to r.
bool referenceRoot(const glm::vec3& c, float r, const Ray& ray, long double& t, long double& margin) {
  long double f[3], d[3], a = 0, b = 0, ff = 0;
  for (int i = 0; i < 3; ++i) {
    f[i] = (long double)ray.origin[i] - c[i];
    d[i] = ray.direction[i];
    a += d[i] * d[i];
    b += f[i] * d[i];
    ff += f[i] * f[i];
  }
  const long double rr = (long double)r * r;
  const long double perp2 = ff - b * b / a;
  margin = std::fabs(std::sqrt(std::max(perp2, 0.0L)) - r) / r;
  const long double disc = b * b - a * (ff - rr);
  if (disc < 0) return false;
  const long double t0 = (-b - std::sqrt(disc)) / a, t1 = (-b + std::sqrt(disc)) / a;
  t = t0 > 0 ? t0 : t1;
  return t > 0;
}

}  // namespace

TEST_CASE("Sphere: inputs whose squares leave the float range are decided in double", "[geometry][sphere][numerics]") {
  float t = 0.0f;
  SECTION("a radius of 1e-38 (fuzz_edits): r * r was 0, and a ray passing 1.3 r away hit") {
    const Sphere s = makeSphere({1.0f, -3.5f, 1.62221808e-36f}, 9.99999935e-39f);
    CHECK_FALSE(intersectSphere(s, Ray{{0.99999994f, -3.5f, 1.63476456e-36f}, {0.373031318f, -9.9999461e-41f, -0.0f}},
                                0.0f, kInfinity, t));
    // Through the sphere, 0.3 r from its centre, at t = 1 exactly.
    REQUIRE(intersectSphere(s, Ray{{1.00000012f, -3.50000024f, 1.63584435e-36f}, {-1.1920929e-07f, 2.38418579e-07f, -1.06593747e-38f}},
                            0.0f, kInfinity, t));
    CHECK(t == Approx(1.0f).epsilon(1e-3));
  }
  SECTION("a radius of 2.5e14 and directions of 5e14 (fuzz_edits): the discriminant was infinite, every ray missed") {
    const Sphere s = makeSphere({0, 0, 1}, 2.47605703e+14f);
    const Ray outside{{-2.71962715e+14f, -2.70083079e+14f, -3.62384175e+13f}, {4.75671923e+14f, 2.55599191e+14f, -1.74511165e+14f}};
    const Ray inside{{7.20965961e+13f, 5.35410623e+13f, 1.39773033e+14f}, {-4.73246676e+12f, 8.24827162e+13f, 5.6778008e+13f}};
    for (const Ray& ray : {outside, inside}) {
      long double expected, margin;
      REQUIRE(referenceRoot(s.center, s.radius, ray, expected, margin));
      REQUIRE(intersectSphere(s, ray, 0.0f, kInfinity, t));
      CHECK(double(t) == Approx(double(expected)).epsilon(1e-6));
    }
  }
  SECTION("scaled copies of ordinary cases answer as the reference does, at every scale") {
    // The answer of a sphere and ray scaled together by s (t unchanged) or
    // of a direction scaled by k (t / k) is the unscaled one; at these
    // scales the float squares would underflow or overflow.
    std::mt19937_64 rng(77);
    std::uniform_real_distribution<float> u(-10.0f, 10.0f), radius(0.1f, 3.0f);
    int compared = 0, hits = 0;
    for (int i = 0; i < 400; ++i) {
      const glm::vec3 c(u(rng), u(rng), u(rng)), o(u(rng), u(rng), u(rng));
      const float r = radius(rng);
      const glm::vec3 d = c + glm::vec3(u(rng), u(rng), u(rng)) * (0.1f * r) - o;  // hits and misses
      for (const float s : {1e-30f, 1e-22f, 1e22f, 1e30f}) {
        for (const bool scaleSpace : {true, false}) {
          const Ray ray = scaleSpace ? Ray{o * s, d * s} : Ray{o, d * s};
          const glm::vec3 center = scaleSpace ? c * s : c;
          const float rs = scaleSpace ? r * s : r;
          long double expected, margin;
          const bool expectHit = referenceRoot(center, rs, ray, expected, margin);
          if (margin < 1e-3L) continue;  // grazing: a rounding decides it
          ++compared;
          INFO("case " << i << " scale " << s << (scaleSpace ? " (space)" : " (direction)"));
          REQUIRE(intersectSphere(center, rs, ray, 0.0f, kInfinity, t) == expectHit);
          if (!expectHit) continue;
          ++hits;
          CHECK(double(t) == Approx(double(expected)).epsilon(1e-5));
        }
      }
    }
    CHECK(compared > 2000);
    CHECK(hits > compared / 4);
    CHECK(hits < compared * 3 / 4);
  }
}

TEST_CASE("Sphere: every hit of a ray parallel to an axis lies within the sphere's bounds",
          "[geometry][sphere][numerics]") {
  // A box test along an axis the ray runs parallel to is exact, so the box
  // must hold every hit the kernel reports, those it rounds into a tangent
  // too. Found by fuzz_edits: a sphere of radius 7.8125 touching the plane
  // y = 0 and a ray along x two denormals below it, which hit.
  const float denorm = std::numeric_limits<float>::denorm_min();
  const Sphere fuzzed = makeSphere(glm::vec3(7.8125f), 7.8125f);
  float t;
  const Ray below{{-6.8451438f, -2.0f * denorm, 7.8125f}, {1, 0, 0}};
  if (intersectSphere(fuzzed, below, 0.0f, kInfinity, t)) CHECK(fuzzed.bounds().lo.y <= below.origin.y);

  std::mt19937 rng(43);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int hits = 0, rays = 0;
  for (int i = 0; i < 300; ++i) {
    const float scale = std::pow(10.0f, 3.0f * u(rng));
    const Sphere s = makeSphere(scale * glm::vec3(u(rng), u(rng), u(rng)), scale * (0.01f + std::fabs(u(rng))));
    const Aabb box = s.bounds();
    for (int a = 0; a < 3; ++a) {
      const int side = (a + 1) % 3;
      for (int step = -40; step <= 40; ++step) {
        // Along axis a, grazing the sphere's extreme on `side` by `step` ulps.
        glm::vec3 o = s.center;
        o[a] -= 2.0f * s.radius;
        float y = s.center[side] - s.radius;
        for (int k = 0; k < std::abs(step); ++k) y = step < 0 ? nextFloatDown(y) : nextFloatUp(y);
        o[side] = y;
        glm::vec3 d(0.0f);
        d[a] = 1.0f;
        ++rays;
        if (!intersectSphere(s, Ray{o, d}, 0.0f, kInfinity, t)) continue;
        ++hits;
        INFO("sphere " << i << " axis " << a << " step " << step);
        CHECK(box.lo[side] <= o[side]);
      }
    }
  }
  // Half the steps graze from inside: the rays do reach the silhouette.
  CHECK(hits > rays / 3);
}
