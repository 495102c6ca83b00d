#include "accel/kernels/packet_boxes.h"

namespace hgrid {

extern const PacketBoxKernels kPacketBoxesSse2;
extern const PacketBoxKernels kPacketBoxesAvx2;
extern const PacketBoxKernels kPacketBoxesAvx512;

namespace {
constexpr PacketBoxKernels kScalar{SimdPath::Scalar, nullptr};
}  // namespace

void PacketBoxRays::set(std::span<const TraceRay> rays) {
  lanes = int((rays.size() + 15) & ~std::size_t(15));
  valid = !rays.empty();
  if (!valid) return;
  bool negative[3];
  for (int a = 0; a < 3; ++a) {
    negative[a] = rays[0].invDirection[a] < 0.0f;
    nearPlane[a] = negative[a] ? 3 + a : a;
    farPlane[a] = negative[a] ? a : 3 + a;
  }
  for (std::size_t r = 0; r < std::size_t(lanes); ++r) {
    if (r >= rays.size()) {  // padding: never enters (tMin = +inf)
      for (int a = 0; a < 3; ++a) origin[a][r] = inv[a][r] = 0.0f;
      tMin[r] = kInfinity;
      continue;
    }
    const TraceRay& ray = rays[r];
    for (int a = 0; a < 3; ++a) {
      origin[a][r] = ray.ray.origin[a];
      inv[a][r] = ray.invDirection[a];
      // As WideRay decides the near plane by the sign of the inverse.
      valid = valid && (ray.invDirection[a] < 0.0f) == negative[a] && !isNegligibleDirection(ray.ray.direction[a]);
    }
    tMin[r] = ray.ray.tMin;
  }
}

const PacketBoxKernels& packetBoxKernels(SimdPath path) {
  return tableOf(path, kScalar, kPacketBoxesSse2, kPacketBoxesAvx2, kPacketBoxesAvx512);
}

const PacketBoxKernels& activePacketBoxKernels() { return packetBoxKernels(activeSimdPath()); }

}  // namespace hgrid
