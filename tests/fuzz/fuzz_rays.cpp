// Fuzz target: the rays file of `hgrid check --rays-file` (app/rays_file.h),
// read from the bytes as a stream. A file is read or refused with an
// InputError; a ray it returns must keep the file's promises (finite origin
// and direction, a direction component of at least 1e-30, a finite
// 0 <= tmin <= tmax), or the target aborts.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <glm/common.hpp>

#include "cli_args.h"
#include "fuzz_support.h"
#include "rays_file.h"

namespace {

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hgrid::fuzz::setUpOnce();
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const std::vector<hgrid::Ray> rays = hgrid::cli::readRays(in, "fuzz.rays");
    for (const hgrid::Ray& r : rays) {
      if (!finite(r.origin) || !finite(r.direction)) hgrid::fuzz::fail("a ray with a non-finite origin or direction");
      const glm::vec3 d = glm::abs(r.direction);
      if (std::max({d.x, d.y, d.z}) < 1e-30f) hgrid::fuzz::fail("a ray with a negligible direction");
      if (!(r.tMin >= 0.0f && std::isfinite(r.tMin) && r.tMin <= r.tMax)) hgrid::fuzz::fail("a ray with a bad interval");
    }
  } catch (const hgrid::cli::InputError&) {
    // refused, with the file and the line: what a bad file gets
  }
  return 0;
}
