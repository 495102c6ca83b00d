#include <catch2/catch.hpp>

#include <cmath>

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
