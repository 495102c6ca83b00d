// One ray against one sphere per lane, written once for any lane width (the
// Lanes types of lanes_sse2.h, lanes_avx2.h, lanes_avx512.h). Each lane
// performs intersectSphere's (sphere.h) float operations in its order, with
// its comparisons' NaN rules, so every lane's answer is bit for bit the
// scalar one; the tests compare lane by lane at every width.
//
// Only templates here (always inlined: a call per chunk passing vectors
// through memory costs more than the chunk), and no include of a Lanes header: a file compiled for
// AVX2 includes this after its `#pragma GCC target`, so the instantiations
// it makes carry that target and inline the wide operations.
#pragma once

#include "geometry/sphere.h"
#include "math/ray.h"

namespace hgrid {

// The ray's components, broadcast once per ray.
template <class L>
struct SphereLanesRay {
  typename L::F ox, oy, oz, dx, dy, dz, a;
  Ray ray;                // for the lanes that take the double path
  bool aInWindow = true;  // dot(d, d) within sphere_detail's window

  explicit SphereLanesRay(const Ray& r)
      : SphereLanesRay(r, r.direction.x * r.direction.x + r.direction.y * r.direction.y +
                              r.direction.z * r.direction.z) {}

 private:
  SphereLanesRay(const Ray& r, float dd)
      : ox(L::set1(r.origin.x)),
        oy(L::set1(r.origin.y)),
        oz(L::set1(r.origin.z)),
        dx(L::set1(r.direction.x)),
        dy(L::set1(r.direction.y)),
        dz(L::set1(r.direction.z)),
        a(L::set1(dd)),  // glm::dot's order: (x*x + y*y) + z*z
        ray(r),
        aInWindow(dd >= sphere_detail::kWindowLow && dd <= sphere_detail::kWindowHigh) {}
};

// x*x' + y*y' + z*z', summed left to right as glm::dot does.
template <class L>
typename L::F dot3Lanes(typename L::F x, typename L::F y, typename L::F z, typename L::F x2, typename L::F y2,
                        typename L::F z2) {
  return L::add(L::add(L::mul(x, x2), L::mul(y, y2)), L::mul(z, z2));
}

// The lanes in `lanes` by intersectSphere's double path, one by one (rare:
// only spheres or rays outside the float window get here). Always inlined
// like the kernel, so no copy of it is compiled for one instruction set and
// linked into another's caller; the double path itself is out of line,
// compiled before any `#pragma GCC target`.
template <class L>
[[gnu::always_inline]] inline int sphereLanesInDouble(const SphereLanesRay<L>& ray, typename L::F cx, typename L::F cy,
                                          typename L::F cz, typename L::F r, int lanes, float tMin, float tMax,
                                          float* t) {
  alignas(64) float x[L::kWidth], y[L::kWidth], z[L::kWidth], radius[L::kWidth];
  L::store(x, cx);
  L::store(y, cy);
  L::store(z, cz);
  L::store(radius, r);
  int hits = 0;
  for (int i = 0; i < L::kWidth; ++i)
    if ((lanes >> i & 1) &&
        sphere_detail::intersectSphereInDouble({x[i], y[i], z[i]}, radius[i], ray.ray, tMin, tMax, t[i]))
      hits |= 1 << i;
  return hits;
}

// Lane i: the nearest root of the sphere (cx, cy, cz, r)[i] in (tMin, tMax),
// as intersectSphere gives it. Returns the bit mask of the lanes that hit;
// t[i] is set for those (t holds L::kWidth floats).
template <class L>
[[gnu::always_inline]] inline int intersectSphereLanes(const SphereLanesRay<L>& ray, typename L::F cx, typename L::F cy, typename L::F cz,
                         typename L::F r, float tMin, float tMax, float* t) {
  using F = typename L::F;
  using M = typename L::M;
  const F signBit = L::set1(-0.0f);
  const F fx = L::sub(ray.ox, cx), fy = L::sub(ray.oy, cy), fz = L::sub(ray.oz, cz);
  const F r2 = L::mul(r, r);
  const F ff = dot3Lanes<L>(fx, fy, fz, fx, fy, fz);
  // Lanes outside the float window (sphere.h, sphere_detail) take the scalar double path.
  const F low = L::set1(sphere_detail::kWindowLow), high = L::set1(sphere_detail::kWindowHigh);
  const int outside = ray.aInWindow ? L::bits(L::orMask(L::orMask(L::nge(r2, low), L::nle(r2, high)), L::nle(ff, high)))
                                    : (1 << L::kWidth) - 1;
  const F bHalf = L::xorBits(dot3Lanes<L>(fx, fy, fz, ray.dx, ray.dy, ray.dz), signBit);  // -b/2
  const F k = L::div(bHalf, ray.a);
  const F px = L::add(fx, L::mul(k, ray.dx)), py = L::add(fy, L::mul(k, ray.dy)), pz = L::add(fz, L::mul(k, ray.dz));
  const F disc = L::mul(ray.a, L::sub(r2, dot3Lanes<L>(px, py, pz, px, py, pz)));
  const M reaches = L::nlt(disc, L::zero());  // !(disc < 0), as the scalar test
  if ((L::bits(reaches) | outside) == 0) return 0;
  const F c = L::sub(ff, r2);
  const F q = L::add(bHalf, L::orBits(L::abs(L::sqrt(disc)), L::signBits(bHalf)));  // copysign
  const M qZero = L::eq(q, L::zero());
  const F t0 = L::zeroWhere(qZero, L::div(c, q));
  const F t1 = L::zeroWhere(qZero, L::div(q, ray.a));
  // if (t0 > t1) swap, as a select, so signed zeros and order match.
  const M swap = L::gt(t0, t1);
  const F lo = L::select(swap, t1, t0);
  const F hi = L::select(swap, t0, t1);
  const F vMin = L::set1(tMin), vMax = L::set1(tMax);
  const M loIn = L::andMask(L::gt(lo, vMin), L::lt(lo, vMax));
  const M hiIn = L::andMask(L::gt(hi, vMin), L::lt(hi, vMax));
  const M hit = L::andMask(reaches, L::orMask(loIn, hiIn));
  L::store(t, L::select(loIn, lo, hi));
  if (outside == 0) return L::bits(hit);
  return (L::bits(hit) & ~outside) | sphereLanesInDouble<L>(ray, cx, cy, cz, r, outside, tMin, tMax, t);
}

}  // namespace hgrid
