#include "rays_file.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <glm/common.hpp>

#include "cli_args.h"

namespace hgrid::cli {

namespace {

[[noreturn]] void badLine(const std::string& source, std::size_t line, const std::string& why) {
  throw InputError(source + ":" + std::to_string(line) + ": " + why);
}

// One float, as from_chars reads it (which accepts "inf" and "nan"; the
// caller decides where those are allowed), plus an optional leading '+'.
bool parseFloat(std::string_view token, float& out) {
  if (token.starts_with('+')) token.remove_prefix(1);
  const auto [end, err] = std::from_chars(token.data(), token.data() + token.size(), out);
  return err == std::errc() && end == token.data() + token.size();
}

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

constexpr std::array<std::string_view, 8> kColumns{"ox", "oy", "oz", "dx", "dy", "dz", "tmin", "tmax"};

Ray parseRayLine(const std::string& text, const std::string& source, std::size_t line) {
  std::istringstream words(text);
  std::vector<float> values;
  std::string token;
  while (words >> token) {
    float v;
    const std::string column = values.size() < kColumns.size() ? " (" + std::string(kColumns[values.size()]) + ")" : "";
    if (!parseFloat(token, v)) {
      // from_chars refuses 1e999 (or 1e39, 1e-50) as out of range: named
      // as such, not as "not a number".
      const std::string_view digits = std::string_view(token).substr(token.starts_with('+') ? 1 : 0);
      double d;
      const auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), d);
      if (err == std::errc::result_out_of_range || (err == std::errc() && end == digits.data() + digits.size()))
        badLine(source, line, "'" + token + "'" + column + " is outside the float range");
      badLine(source, line, "'" + token + "'" + column + " is not a number");
    }
    values.push_back(v);
  }
  if (values.size() != 6 && values.size() != 8)
    badLine(source, line,
            "expected 6 or 8 numbers (ox oy oz dx dy dz [tmin tmax]), got " + std::to_string(values.size()));
  Ray ray{{values[0], values[1], values[2]}, {values[3], values[4], values[5]}};
  if (values.size() == 8) {
    ray.tMin = values[6];
    ray.tMax = values[7];
  }
  if (!finite(ray.origin)) badLine(source, line, "origin is not finite");
  if (!finite(ray.direction)) badLine(source, line, "direction is not finite");
  if (ray.direction == glm::vec3(0.0f)) badLine(source, line, "direction is zero");
  // Below this on every axis a ray moves less than 1e-30 per unit of t: the
  // t of anything it reaches is past 1e30 and the kernels' scale factors
  // (the triangle test's 1 / d) near float's end.
  const glm::vec3 d = glm::abs(ray.direction);
  if (std::max({d.x, d.y, d.z}) < 1e-30f) badLine(source, line, "direction is too small (every component below 1e-30)");
  if (!std::isfinite(ray.tMin) || ray.tMin < 0.0f) badLine(source, line, "tmin must be finite and >= 0");
  if (std::isnan(ray.tMax) || ray.tMax < ray.tMin) badLine(source, line, "tmax must be >= tmin (inf allowed)");
  return ray;
}

}  // namespace

std::vector<Ray> readRays(std::istream& in, const std::string& sourceName) {
  std::vector<Ray> rays;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    rays.push_back(parseRayLine(text, sourceName, line));
  }
  if (in.bad()) throw InputError(sourceName + ": read error");
  if (rays.empty()) throw InputError(sourceName + ": no rays in the file");
  return rays;
}

std::vector<Ray> readRaysFile(const std::filesystem::path& file) {
  // A folder opens as a stream that reads nothing: say what it is.
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec))
    throw InputError(file.string() + ": cannot open the rays file: not a regular file");
  errno = 0;
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open the rays file: " + std::strerror(errno));
  return readRays(in, file.string());
}

}  // namespace hgrid::cli
