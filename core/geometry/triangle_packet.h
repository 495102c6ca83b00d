// Four triangles tested against one ray at once, for the mesh BLAS's leaves
// (accel/bvh/mesh_blas.h): the width-generic watertight kernel of
// triangle_lanes.h at four SSE2 lanes, over triangles stored four to a
// packet. Each lane is bit for bit intersectTriangle (see triangle_lanes.h).
//
// SSE2 is the x86-64 baseline, so no runtime dispatch is needed (see
// accel/bvh/wide_bvh_traversal.h).
#pragma once

#include <cstdint>

#include "geometry/lanes_sse2.h"
#include "geometry/triangle.h"
#include "geometry/triangle_lanes.h"
#include "math/ray.h"

#if !defined(__SSE2__)
#error "triangle_packet.h needs SSE2 (the x86-64 baseline)"
#endif

namespace hgrid {

// Coordinates as v[vertex][axis][lane]; unused lanes repeat a real triangle.
struct alignas(16) TrianglePacket {
  static constexpr int kLanes = 4;
  float v[3][3][kLanes];

  void set(int lane, const Triangle& t) {
    for (int a = 0; a < 3; ++a) {
      v[0][a][lane] = t.v0[a];
      v[1][a][lane] = t.v1[a];
      v[2][a][lane] = t.v2[a];
    }
  }
  Triangle get(int lane) const {
    return {{v[0][0][lane], v[0][1][lane], v[0][2][lane]},
            {v[1][0][lane], v[1][1][lane], v[1][2][lane]},
            {v[2][0][lane], v[2][1][lane], v[2][2][lane]}};
  }
};
static_assert(sizeof(TrianglePacket) == 144);

using PacketRay = TriangleLanesRay<lanes_sse2::Lanes>;
using PacketHits = TriangleLanesHits<lanes_sse2::Lanes>;

// lanes: the bit mask of lanes holding real triangles.
inline void intersectTrianglePacket(const TrianglePacket& p, const PacketRay& r, float tMin, float tMax, int lanes,
                                    PacketHits& out) {
  using L = lanes_sse2::Lanes;
  const L::F v[3][3] = {{L::load(p.v[0][0]), L::load(p.v[0][1]), L::load(p.v[0][2])},
                        {L::load(p.v[1][0]), L::load(p.v[1][1]), L::load(p.v[1][2])},
                        {L::load(p.v[2][0]), L::load(p.v[2][1]), L::load(p.v[2][2])}};
  intersectTriangleLanes<L>(v, r, tMin, tMax, lanes, out);
}

// Whether a lane that hit within (tMin, tMax) still hits within (tMin,
// tBest) for a tBest <= tMax, decided as the scalar test decides it.
inline bool packetHitBefore(const PacketHits& h, int lane, float tBest) {
  return triangleLaneHitBefore(h, lane, tBest);
}

}  // namespace hgrid
