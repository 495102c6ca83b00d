// Rejection of bad geometric input at construction time. Every shape, mesh and
// transform that enters the engine passes through here, so a NaN or an
// infinity is reported where it came from instead of being traced.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include <glm/vec3.hpp>

namespace hgrid {

// The one exception type for bad geometric input; the message names the field.
class InvalidGeometry : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

void requireFinite(const glm::vec3& v, std::string_view what);
void requireFinite(float v, std::string_view what);
void requirePositiveFinite(float v, std::string_view what);

}  // namespace hgrid
