// What the project reader and the writer (project_file.h) share: the JSON
// type, whose objects keep their keys in the order they were written so a
// saved text is deterministic ("format" and "version" first); the names of
// the shape kinds; and the folder mesh paths are relative to.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace hgrid::project {

using Json = nlohmann::ordered_json;

inline constexpr std::array<std::pair<ShapeKind, std::string_view>, 3> kKindNames{{
    {ShapeKind::Sphere, "sphere"},
    {ShapeKind::Triangle, "triangle"},
    {ShapeKind::Mesh, "mesh"},
}};

inline std::string_view kindName(ShapeKind kind) {
  for (const auto& [k, name] : kKindNames)
    if (k == kind) return name;
  return "?";
}

inline std::optional<ShapeKind> kindNamed(std::string_view name) {
  for (const auto& [k, n] : kKindNames)
    if (n == name) return k;
  return std::nullopt;
}

// The absolute folder of the project file.
inline std::filesystem::path projectFolder(const std::filesystem::path& file) {
  return std::filesystem::absolute(file).lexically_normal().parent_path();
}

}  // namespace hgrid::project
