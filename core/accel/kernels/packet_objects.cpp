// The scalar table of packet_objects.h, and the choice among all four. The
// lane tables live in one file per instruction set with the batch kernels'
// (tables_sse2.cpp, tables_avx2.cpp, tables_avx512.cpp).
#include "accel/kernels/packet_objects.h"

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

const PacketObjectKernels& packetObjectKernels(SimdPath path) {
  return tableOf(path, kScalar, kPacketObjectsSse2, kPacketObjectsAvx2, kPacketObjectsAvx512);
}

const PacketObjectKernels& activePacketObjectKernels() { return packetObjectKernels(activeSimdPath()); }

}  // namespace hgrid
