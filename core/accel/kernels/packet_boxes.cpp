#include "accel/kernels/packet_boxes.h"

namespace hgrid {

extern const PacketBoxKernels kPacketBoxesSse2;
extern const PacketBoxKernels kPacketBoxesAvx2;
extern const PacketBoxKernels kPacketBoxesAvx512;

namespace {
constexpr PacketBoxKernels kScalar{SimdPath::Scalar, nullptr};
}  // namespace

void PacketBoxRays::set(const SpherePacketRays& rays, const float* rayTMin, int count) {
  lanes = (count + 15) & ~15;
  valid = count > 0;
  if (!valid) return;
  const float* const components[3] = {rays.dx, rays.dy, rays.dz};
  const float* const origins[3] = {rays.ox, rays.oy, rays.oz};
  for (int a = 0; a < 3; ++a) {
    // As WideRay decides the near plane: by the sign of the inverse.
    const bool negative = safeReciprocal(components[a][0]) < 0.0f;
    nearPlane[a] = negative ? 3 + a : a;
    farPlane[a] = negative ? a : 3 + a;
    // Every ray on the first one's side, and none with a negligible
    // component (its planes' t would overflow), or the per-ray walk.
    bool same = true;
    for (int r = 0; r < count; ++r) {
      const float d = components[a][r];
      inv[a][r] = safeReciprocal(d);
      origin[a][r] = origins[a][r];
      same &= ((inv[a][r] < 0.0f) == negative) & !isNegligibleDirection(d);
    }
    valid = valid && same;
    for (int r = count; r < lanes; ++r) origin[a][r] = inv[a][r] = 0.0f;
  }
  for (int r = 0; r < count; ++r) tMin[r] = rayTMin[r];
  for (int r = count; r < lanes; ++r) tMin[r] = kInfinity;  // padding: never enters
}

const PacketBoxKernels& packetBoxKernels(SimdPath path) {
  return tableOf(path, kScalar, kPacketBoxesSse2, kPacketBoxesAvx2, kPacketBoxesAvx512);
}

const PacketBoxKernels& activePacketBoxKernels() { return packetBoxKernels(activeSimdPath()); }

}  // namespace hgrid
