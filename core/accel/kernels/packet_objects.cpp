// The scalar table of packet_objects.h, and the choice among all four. The
// lane tables live in one file per instruction set with the batch kernels'
// (tables_sse2.cpp, tables_avx2.cpp, tables_avx512.cpp).
#include "accel/kernels/packet_objects.h"

#include <bit>
#include <cmath>
#include <cstdint>

#include "geometry/sphere.h"

namespace hgrid {

extern const PacketObjectKernels kPacketObjectsSse2;
extern const PacketObjectKernels kPacketObjectsAvx2;
extern const PacketObjectKernels kPacketObjectsAvx512;

namespace {

// Ray by ray, the reference every lane kernel equals.
void sphereScalar(const SpherePacketRays& packet, const float* sphere, RayMask rays, const float* tMin,
                  const float* tMax, PacketObjectHits& out) {
  out.hit = 0;
  out.fallback = 0;
  const glm::vec3 center(sphere[0], sphere[1], sphere[2]);
  forEachRay(rays, [&](int r) {
    const Ray ray{{packet.ox[r], packet.oy[r], packet.oz[r]}, {packet.dx[r], packet.dy[r], packet.dz[r]}};
    if (intersectSphere(center, sphere[3], ray, tMin[r], tMax[r], out.t[r])) out.hit |= RayMask(1) << r;
  });
}

// Every ray to the caller's scalar test.
void triangleScalar(const TrianglePacketRays&, const float*, RayMask rays, const float*, const float*,
                    PacketObjectHits& out) {
  out.hit = 0;
  out.fallback = rays;
}

constexpr PacketObjectKernels kScalar{SimdPath::Scalar, sphereScalar, triangleScalar};

}  // namespace

void PacketObjectRays::finish() {
  const int n = m_count;
  SpherePacketRays& c = spheres;
  TrianglePacketRays& t = triangles;
  // Per ray, with selects for its axes rather than branches: the sphere
  // kernel's dot(d, d), added as glm::dot adds, and the watertight shear,
  // in makeWatertightShear's operations (ray.h).
  for (int r = 0; r < n; ++r) {
    const float dx = c.dx[r], dy = c.dy[r], dz = c.dz[r];
    c.a[r] = dx * dx + dy * dy + dz * dz;
    const float ax = std::fabs(dx), ay = std::fabs(dy), az = std::fabs(dz);
    // Axes by arithmetic on the comparisons, every one made (a compare on
    // one branch only could trap, and the compiler would keep the branch).
    const int xBiggest = (ax > ay) & (ax > az), yBiggest = !(ax > ay) & (ay > az);
    const int kz = 2 - 2 * xBiggest - yBiggest;
    const int x0 = kz + 1 - 3 * (kz == 2);
    const int y0 = x0 + 1 - 3 * (x0 == 2);
    // Component k of (x, y, z), by masks on the bits: a chain of selects
    // becomes a branch again in the compiler's hands.
    const auto pick = [](int k, float x, float y, float z) {
      const auto bits = [](float f) { return std::bit_cast<std::uint32_t>(f); };
      const std::uint32_t mx = 0u - std::uint32_t(k == 0), my = 0u - std::uint32_t(k == 1),
                          mz = 0u - std::uint32_t(k == 2);
      return std::bit_cast<float>((bits(x) & mx) | (bits(y) & my) | (bits(z) & mz));
    };
    const float dkz = pick(kz, dx, dy, dz);
    // Swapped to keep the winding when the dominant component is negative.
    const int negative = dkz < 0.0f;
    const int kx = x0 + negative * (y0 - x0), ky = y0 + negative * (x0 - y0);
    t.sx[r] = pick(kx, dx, dy, dz) / dkz;
    t.sy[r] = pick(ky, dx, dy, dz) / dkz;
    t.sz[r] = 1.0f / dkz;
    t.o[0][r] = pick(kx, c.ox[r], c.oy[r], c.oz[r]);
    t.o[1][r] = pick(ky, c.ox[r], c.oy[r], c.oz[r]);
    t.o[2][r] = pick(kz, c.ox[r], c.oy[r], c.oz[r]);
    t.axis[0][r] = std::int8_t(kx);
    t.axis[1][r] = std::int8_t(ky);
    t.axis[2][r] = std::int8_t(kz);
  }
  for (int r = n; r % 16 != 0; ++r) {
    c.setComponents(r, ray(0));
    c.a[r] = c.a[0];
    tMin[r] = tMin[0];
    tMax[r] = tMax[0];
  }
  t.finish(n);
}

void PacketObjectRays::makeTrace() const {
  m_trace.clear();
  for (int r = 0; r < m_count; ++r) m_trace.emplace_back(ray(r));
  m_traceReady = true;
}

const PacketObjectKernels& packetObjectKernels(SimdPath path) {
  return tableOf(path, kScalar, kPacketObjectsSse2, kPacketObjectsAvx2, kPacketObjectsAvx512);
}

const PacketObjectKernels& activePacketObjectKernels() { return packetObjectKernels(activeSimdPath()); }

}  // namespace hgrid
