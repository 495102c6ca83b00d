// The set-up of a packet's slice frame (packet_slice.h) from its rays in
// double: each ray clipped to the logical box, the frame's axes, mirrors and
// reference cell, and each ray's line and live segment in the frame.
//
// The per-ray work is plain loops over the rays' components, every lane
// computed and the lanes left out reset afterwards, with no branch in the
// loops, so the compiler vectorizes them; the template parameter only gives
// each table's file (tables_<isa>.cpp for the lane paths, packet_slice.cpp
// for the scalar one) a copy of its own, compiled for its instruction set.
// Every loop does the same IEEE double operations in the same order on
// every path; the sums that pick the dominant axis are sequential loops,
// and the minima and maxima do not depend on the order. So every path makes
// the same frame to the bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "accel/kernels/packet_slice.h"

namespace hgrid::packet_frame_detail {

template <class Tag>
FramedRays setUpFrame(const PacketDoubleRays& rays, const FrameLattice& g, PacketFrame& f) {
  constexpr int kMax = kMaxPacketRays;
  const int n = rays.count;
  const int lanes = PacketDoubleRays::lanesFor(n);

  // Each ray's interval clipped to the box, by the boundary expression the
  // 3D-DDA clips with, padded outward by a few ulps of double so the clip
  // can only add cells. The padding lanes (tMin 1, tMax 0) clip empty.
  alignas(64) double tEnter[kMax], tExit[kMax], inv[3][kMax];
  for (int r = 0; r < lanes; ++r) {
    double tIn = rays.tMin[r], tOut = rays.tMax[r];
    for (int a = 0; a < 3; ++a) {
      const double i = 1.0 / rays.d[a][r];
      inv[a][r] = i;
      const double tNear = (g.boxLo[a] - rays.o[a][r]) * i, tFar = (g.boxHi[a] - rays.o[a][r]) * i;
      tIn = std::max(tIn, std::min(tNear, tFar));
      tOut = std::min(tOut, std::max(tFar, tNear));
    }
    constexpr double kPad = 1e-9;
    tEnter[r] = tIn - std::fabs(tIn) * kPad;
    tExit[r] = tOut + std::fabs(tOut) * kPad;
  }
  RayMask inBox = 0;
  for (int r = 0; r < n; ++r) inBox |= RayMask(tEnter[r] <= tExit[r]) << r;

  // The axis the rays move most along, summed over them: the slices' axis.
  double sum[3] = {0.0, 0.0, 0.0};
  for (int a = 0; a < 3; ++a)
    for (int r = 0; r < n; ++r) sum[a] += std::fabs(rays.d[a][r]);
  f.lanes = lanes;
  f.k = sum[0] >= sum[1] ? (sum[0] >= sum[2] ? 0 : 2) : (sum[1] >= sum[2] ? 1 : 2);
  f.u = f.k == 0 ? 1 : 0;
  f.v = f.k == 2 ? 1 : 2;
  const int k = f.k, u = f.u, v = f.v;

  // Leaf cells, mirrored where the packet moves towards negative
  // coordinates, from a reference cell at or below every ray's entry and
  // aligned to the top level's cells.
  double sign[3], scale[3];
  for (int a = 0; a < 3; ++a) {
    f.flip[a] = rays.d[a][0] < 0.0 ? -1 : 0;
    sign[a] = f.flip[a] ? -1.0 : 1.0;
    scale[a] = sign[a] / g.cellSize[a];
  }
  // The lowest entry per axis over the rays in the box: in 8 lanes, then
  // across them (the least of some numbers does not depend on their order),
  // with no branch per ray.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  alignas(64) double entry[3][kMax];
  for (int a = 0; a < 3; ++a)
    for (int r = 0; r < lanes; ++r) {
      const double x = (rays.o[a][r] + tEnter[r] * rays.d[a][r] - g.origin[a]) * scale[a];
      entry[a][r] = tEnter[r] <= tExit[r] ? x : kInf;
    }
  for (int a = 0; a < 3; ++a) {
    double lowest[8] = {kInf, kInf, kInf, kInf, kInf, kInf, kInf, kInf};
    for (int first = 0; first < lanes; first += 8)
      for (int j = 0; j < 8; ++j) {
        const double e = entry[a][first + j];
        lowest[j] = e < lowest[j] ? e : lowest[j];
      }
    const double low = *std::min_element(lowest, lowest + 8);
    f.ref[a] = inBox ? (floorClamped(low, g.maxCell) >> g.topShift) << g.topShift : 0;
  }

  // Each ray's values in the frame are bounded by its magnitude: the sums
  // and products a slice forms, and the double rounding of its far origin.
  // A ray of magnitude past 2^16 cells (a far origin, a direction nearly
  // across the packet's axis) is answered alone, so the pad stays under a
  // quarter of a cell. Lanes left out hold kIn = +inf and kEnd = -inf.
  constexpr double kMaxMagnitude = 0x1p16;
  constexpr float kNever = std::numeric_limits<float>::infinity();
  const double ref[3] = {double(f.ref[0]), double(f.ref[1]), double(f.ref[2])};
  const double perKScale = g.cellSize[k] * sign[k];
  alignas(64) double magnitudes[kMax];
  alignas(64) std::int64_t framed[kMax];
  for (int r = 0; r < lanes; ++r) {
    const double ok = (rays.o[k][r] - g.origin[k]) * scale[k] - ref[k];
    const double ou = (rays.o[u][r] - g.origin[u]) * scale[u] - ref[u];
    const double ov = (rays.o[v][r] - g.origin[v]) * scale[v] - ref[v];
    const double dk = rays.d[k][r] * scale[k];  // > 0: the packet's rays share the octant
    const double perK = inv[k][r] * perKScale;  // 1 / dk, without a division
    const double su = rays.d[u][r] * scale[u] * perK, sv = rays.d[v][r] * scale[v] * perK;
    const double au = ou - ok * su, av = ov - ok * sv;
    const double kIn = ok + tEnter[r] * dk, kExit = ok + tExit[r] * dk;
    const double reach = std::fabs(kIn) + std::fabs(kExit);
    const double far = std::fabs(ou) + std::fabs(ov) + std::fabs(ok) * (1.0 + su + sv);
    const double m = std::fabs(au) + std::fabs(av) + reach * (1.0 + su + sv) + far * 0x1p-30;
    f.au[r] = float(au);
    f.su[r] = float(su);
    f.av[r] = float(av);
    f.sv[r] = float(sv);
    f.k0[r] = ok;
    f.dk[r] = dk;
    f.kIn[r] = float(kIn);
    f.kExit[r] = float(kExit);
    magnitudes[r] = m;
    framed[r] = (tEnter[r] <= tExit[r]) & (m <= kMaxMagnitude);
  }
  FramedRays out;
  double magnitude = 0.0;
  for (int r = 0; r < n; ++r) {
    magnitude = std::max(magnitude, framed[r] ? magnitudes[r] : 0.0);
    out.active |= RayMask(framed[r]) << r;
  }
  out.alone = inBox & ~out.active;
  forEachRay(firstRays(std::size_t(lanes)) & ~out.active, [&](int r) {
    f.au[r] = f.su[r] = f.av[r] = f.sv[r] = 0.0f;
    f.kIn[r] = kNever;
    f.kExit[r] = -kNever;
    f.k0[r] = f.dk[r] = 0.0;
  });

  // A thousandth of a leaf cell, and 32 ulps of the largest magnitude for
  // the rounding of the frame's floats and of the slices' products and sums.
  f.pad = float(0x1p-10 + magnitude * 0x1p-18);
  for (int r = 0; r < lanes; ++r) {
    f.kIn[r] -= f.pad;
    f.kExit[r] += f.pad;
    f.kEnd[r] = f.kExit[r];
  }
  return out;
}

}  // namespace hgrid::packet_frame_detail
