// How many random samples the heaviest tests draw. The sanitizer builds
// (ASan with UBSan, TSan) run 5 to 20 times slower than Release, and CI runs
// the whole suite in the address build too (.ci/bootstrap test): there these
// tests draw a quarter of their random rays (and of the random rays aimed at
// vertices and edges). The scenes, the structures, the edits and the fixed
// hard-case rays stay whole, so every kind of case is still checked; only the
// random sampling is thinner.
#pragma once

#include <algorithm>
#include <cstddef>

namespace hgrid::test {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif

inline constexpr std::size_t kSanitizedShare = 4;

// `count` random samples in Release, a quarter of them in a sanitizer build.
constexpr std::size_t randomSamples(std::size_t count) {
  return kSanitizedBuild ? std::max<std::size_t>(count / kSanitizedShare, 1) : count;
}

// The side of a square image of `side`² rays, halved in a sanitizer build
// (a quarter of the rays).
constexpr int imageSide(int side) { return kSanitizedBuild ? std::max(side / 2, 1) : side; }

}  // namespace hgrid::test
