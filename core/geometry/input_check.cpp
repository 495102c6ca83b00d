#include "geometry/input_check.h"

#include <cmath>
#include <sstream>

namespace hgrid {

namespace {
[[noreturn]] void fail(std::string_view what, const std::string& value, std::string_view rule) {
  std::ostringstream msg;
  msg << what << " must be " << rule << ", got " << value;
  throw InvalidGeometry(msg.str());
}

std::string show(const glm::vec3& v) {
  std::ostringstream s;
  s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}
}  // namespace

void requireFinite(const glm::vec3& v, std::string_view what) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) fail(what, show(v), "finite");
}

void requireFinite(float v, std::string_view what) {
  if (!std::isfinite(v)) fail(what, std::to_string(v), "finite");
}

void requirePositiveFinite(float v, std::string_view what) {
  if (!std::isfinite(v) || !(v > 0.0f)) fail(what, std::to_string(v), "positive and finite");
}

}  // namespace hgrid
