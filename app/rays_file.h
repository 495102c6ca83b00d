// The rays file of `hgrid check --rays-file`: one ray a line,
// `ox oy oz dx dy dz [tmin tmax]`, with blank lines and `#` comments (to the
// end of a line) allowed. It is how a mismatch found once (hit_check prints
// rays in this format) becomes a reproducible case. Bad input is rejected,
// never traced: a malformed line, a NaN or infinite origin or direction, a
// zero direction or a bad interval is an InputError naming file and line.
#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "math/ray.h"

namespace hgrid::cli {

// tmin defaults to 0 and tmax to infinity; tmax may be written "inf".
std::vector<Ray> readRaysFile(const std::filesystem::path& file);

// The same from a stream; `sourceName` is used in the messages.
std::vector<Ray> readRays(std::istream& in, const std::string& sourceName);

}  // namespace hgrid::cli
