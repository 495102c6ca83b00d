// Random numbers for the renderer: a PCG32 generator (O'Neill 2014) whose
// stream is seeded from (render seed, pixel, sample index, pass tag) by a
// 64-bit hash. Every sample of every pixel thus owns its own sequence, so an
// image depends only on the seed, never on which thread traced which tile or
// in what order: the renderer's determinism rests on this.
#pragma once

#include <cstdint>

namespace hgrid {

// SplitMix64's finaliser: a bijective 64-bit mix with full avalanche.
constexpr std::uint64_t mixBits(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

class Pcg32 {
 public:
  Pcg32(std::uint64_t seed, std::uint64_t stream) : m_inc((stream << 1u) | 1u) {
    next();
    m_state += seed;
    next();
  }

  std::uint32_t next() {
    const std::uint64_t old = m_state;
    m_state = old * 6364136223846793005ull + m_inc;
    const auto xorShifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
    const auto rot = std::uint32_t(old >> 59u);
    return (xorShifted >> rot) | (xorShifted << ((~rot + 1u) & 31u));
  }

  // Uniform in [0, 1): 24 random bits, so 1 is never returned.
  float uniform() { return float(next() >> 8) * 0x1p-24f; }

 private:
  std::uint64_t m_state = 0;
  std::uint64_t m_inc;
};

// The generator of one sample of one pixel. `tag` separates the progressive
// schedule's passes (previews use their block size, full passes 0).
inline Pcg32 sampleRng(std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample, std::uint64_t tag = 0) {
  const std::uint64_t key = mixBits(mixBits(mixBits(seed) ^ pixel) ^ (sample * 0x9e3779b97f4a7c15ull + tag));
  return Pcg32(key, mixBits(key ^ 0x5851f42d4c957f2dull));
}

}  // namespace hgrid
