// The slice kernels of coherent grid packets (accel/kernels/packet_slice.h)
// against two oracles: the scalar table, which every SIMD path the CPU has
// must equal to the bit (which rays are in the slice and past it, each
// ray's padded ranges, the packet's rectangle, and the rays over a column),
// and the exact line in double, whose u and v over the ray's part of the
// slice must lie inside its padded float ranges.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <random>

#include "accel/kernels/packet_slice.h"

using namespace hgrid;

namespace {

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

// A packet of `rays` rays in a frame: random offsets and slopes (some
// steep), entries and ends spread over the slices, the pad the grid would
// give them; a few lanes miss the box.
PacketFrame randomFrame(std::mt19937_64& rng, int rays) {
  std::uniform_real_distribution<double> offset(-8.0, 40.0), slope(0.0, 1.0), start(0.0, 30.0), length(0.0, 40.0);
  std::bernoulli_distribution steep(0.1), misses(0.05);
  PacketFrame f;
  f.lanes = (rays + 15) & ~15;
  f.pad = 0x1p-10f + 80.0f * 0x1p-18f;
  for (int r = 0; r < f.lanes; ++r) {
    if (r >= rays || misses(rng)) {
      f.au[r] = f.su[r] = f.av[r] = f.sv[r] = 0.0f;
      f.kIn[r] = std::numeric_limits<float>::infinity();
      f.kEnd[r] = f.kExit[r] = -std::numeric_limits<float>::infinity();
      continue;
    }
    f.au[r] = float(offset(rng));
    f.av[r] = float(offset(rng));
    f.su[r] = float(steep(rng) ? 4.0 * slope(rng) : slope(rng));
    f.sv[r] = float(slope(rng));
    f.kIn[r] = float(start(rng)) - f.pad;
    f.kEnd[r] = f.kExit[r] = f.kIn[r] + float(length(rng)) + 2.0f * f.pad;
  }
  return f;
}

}  // namespace

TEST_CASE("Packet slices: every SIMD path equals the scalar kernels to the bit", "[accel][simd][packets]") {
  const PacketSliceKernels& scalar = packetSliceKernels(SimdPath::Scalar);
  std::mt19937_64 rng(2406);
  std::uniform_int_distribution<int> rayCount(1, kMaxPacketRays), sliceStart(-2, 70);
  std::uniform_int_distribution<RayMask> anyMask;
  for (SimdPath path : availableSimdPaths()) {
    if (path == SimdPath::Scalar) continue;
    INFO("path: " << simdPathName(path));
    const PacketSliceKernels& lanes = packetSliceKernels(path);
    REQUIRE(lanes.path == path);
    std::size_t wrong = 0, inSlice = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const int rays = rayCount(rng);
      PacketFrame a = randomFrame(rng, rays);
      PacketFrame b = a;
      const RayMask candidates = (trial % 3 == 0 ? ~RayMask(0) : anyMask(rng)) & firstRays(std::size_t(rays));
      const float size = float(1 << (trial % 4));
      const float kLo = float(sliceStart(rng)) * size;
      const SliceRays s = scalar.slice(a, kLo, kLo + size, candidates);
      const SliceRays l = lanes.slice(b, kLo, kLo + size, candidates);
      wrong += s.inSlice != l.inSlice || s.past != l.past;
      if (s.inSlice != 0)
        wrong += bits(s.uLo) != bits(l.uLo) || bits(s.uHi) != bits(l.uHi) || bits(s.vLo) != bits(l.vLo) ||
                 bits(s.vHi) != bits(l.vHi);
      forEachRay(s.inSlice, [&](int r) {
        wrong += bits(a.uLo[r]) != bits(b.uLo[r]) || bits(a.uHi[r]) != bits(b.uHi[r]) ||
                 bits(a.vLo[r]) != bits(b.vLo[r]) || bits(a.vHi[r]) != bits(b.vHi[r]);
      });
      inSlice += std::size_t(std::popcount(s.inSlice));
      for (float c = std::floor(s.uLo) - 1.0f; s.inSlice != 0 && c <= s.uHi + 1.0f; c += size)
        wrong += (scalar.over(a.uLo, a.uHi, a.lanes, c, c + size) & s.inSlice) !=
                 (lanes.over(b.uLo, b.uHi, b.lanes, c, c + size) & s.inSlice);
    }
    INFO(inSlice << " rays in their slices");
    CHECK(inSlice > 3000);
    CHECK(wrong == 0);
  }
}

TEST_CASE("Packet slices: a ray's padded ranges hold its exact line over its part of the slice",
          "[accel][packets][numerics]") {
  const PacketSliceKernels& kernels = activePacketSliceKernels();
  std::mt19937_64 rng(77);
  std::uniform_int_distribution<int> sliceStart(-2, 70);
  std::size_t checked = 0, outside = 0, lost = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    PacketFrame f = randomFrame(rng, kMaxPacketRays);
    const float kLo = float(sliceStart(rng));
    const SliceRays s = kernels.slice(f, kLo, kLo + 1.0f, ~RayMask(0));
    for (int r = 0; r < kMaxPacketRays; ++r) {
      if (!std::isfinite(f.kIn[r])) continue;
      // The exact part of the ray in the slice, from the unpadded ends.
      const double ka = std::max(double(f.kIn[r]) + f.pad, double(kLo));
      const double kb = std::min(double(f.kEnd[r]) - f.pad, double(kLo) + 1.0);
      if (ka > kb) continue;
      ++checked;
      if (!(s.inSlice >> r & 1)) {
        ++lost;
        continue;
      }
      for (double k : {ka, kb}) {
        const double u = double(f.au[r]) + k * double(f.su[r]), v = double(f.av[r]) + k * double(f.sv[r]);
        outside += u < f.uLo[r] || u > f.uHi[r] || v < f.vLo[r] || v > f.vHi[r];
        outside += u < s.uLo || u > s.uHi || v < s.vLo || v > s.vHi;
      }
    }
  }
  INFO(checked << " rays in their slices");
  CHECK(checked > 10000);
  CHECK(lost == 0);
  CHECK(outside == 0);
}
