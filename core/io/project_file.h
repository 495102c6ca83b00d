// Project files (DESIGN.md, "Project file"): a scene saved as `.hgrid` JSON
// with "format": "hgrid-project" and an integer "version" (kProjectVersion;
// older versions are upgraded on load). Everything in the Scene is kept:
// objects with their stable ids, materials, lights, camera, background,
// settings, motion paths and nextId; meshes are referenced by path relative
// to the project file and imported again on load. Floats are written in their
// shortest round-trip form and keys in a fixed order, so save -> load -> save
// is byte-identical. Saving is atomic (a temporary file in the same folder,
// then a rename). A bad file is a ProjectError naming the file and the JSON
// path of the bad field (e.g. "/objects/3/transform/scale"); loading returns
// a new Scene, so the caller's scene is untouched on error. The format is
// described in README.md, "Project files".
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "scene/scene.h"

namespace hgrid {

inline constexpr int kProjectVersion = 1;
inline constexpr std::string_view kProjectFormat = "hgrid-project";

// A project that cannot be read or written. The message starts with the file.
class ProjectError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads, upgrades, validates and imports the meshes of a project file.
Scene loadProject(const std::filesystem::path& file);

// The same from text; `file` names the project in messages and is where mesh
// paths are resolved from (its folder).
Scene parseProject(std::string_view text, const std::filesystem::path& file);

// Writes atomically; throws ProjectError when the file cannot be written or a
// mesh has no file to refer to (a generated mesh), leaving any old file as it was.
void saveProject(const Scene& scene, const std::filesystem::path& file);

// The text saveProject writes, mesh paths made relative to `file`'s folder.
std::string serializeProject(const Scene& scene, const std::filesystem::path& file);

}  // namespace hgrid
