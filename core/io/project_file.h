// Project files (design.md, "Project file"): a scene saved as `.hgrid` JSON
// with "format": "hgrid-project" and an integer "version" (kProjectVersion;
// older versions are upgraded on load). Everything in the Scene is kept:
// objects with their stable ids, materials, lights, camera, background,
// settings, motion paths and nextId; meshes are referenced by path relative
// to the project file and imported again on load. Floats are written in their
// shortest round-trip form and keys in a fixed order, so save -> load -> save
// is byte-identical. Saving is atomic (a temporary file in the same folder,
// then a rename). A bad file is a ProjectError naming the file and the JSON
// path of the bad field (e.g. "/objects/3/transform/scale"), a number past
// the double range (1e999) and a JSON syntax error included; loading returns
// a new Scene, so the caller's scene is untouched on error. A mesh file that
// is missing or unreadable is such an error, unless the caller opts in to
// placeholders (MissingMeshes): then the mesh keeps its name and path, stands
// as a unit box, and saving writes its entry back as it was. The format is
// described in project-format.md. Read in project_reader.cpp, written in
// project_writer.cpp; what both need is project_json.h.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/scene_import.h"
#include "scene/scene.h"

namespace hgrid {

inline constexpr int kProjectVersion = 1;
inline constexpr std::string_view kProjectFormat = "hgrid-project";
// The most objects (or materials, meshes, lights, motions) a project holds:
// 2^20, above the largest built-in scene (sphereflake:6, 597,871 spheres). A
// larger file is refused by a first pass over its text, after this many
// entries, and a larger scene is not saved. (10^7 objects would take 80 s
// and 6 GB to load here; refused, they take 3 s.)
inline constexpr std::size_t kMaxProjectEntries = std::size_t(1) << 20;

// A project that cannot be read or written. The message starts with the file.
class ProjectError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a load does with a mesh whose file is missing, unreadable, broken or
// without the named mesh.
enum class MissingMeshes {
  Refuse,       // a ProjectError, like any bad field (hgrid render, info, check)
  Placeholder,  // the placeholder box of scene/mesh_placeholder.h and a warning (the studio)
};

struct ProjectLoadOptions {
  MissingMeshes missingMeshes = MissingMeshes::Refuse;
  // Where the mesh files are imported (ImportOptions::worker); nullopt: in this process.
  std::optional<ImportWorker> importWorker;
};

// A loaded project and one warning per mesh that stands as a placeholder:
// the message Refuse would have thrown ("FILE: /meshes/1/path: no such mesh
// file: /abs/gone.obj"), in the order of the entries.
struct LoadedProject {
  Scene scene;
  std::vector<std::string> warnings;
};

// Reads, upgrades, validates and imports the meshes of a project file; a
// mesh that cannot be read is an error.
Scene loadProject(const std::filesystem::path& file);
LoadedProject loadProject(const std::filesystem::path& file, const ProjectLoadOptions& options);

// The same from text; `file` names the project in messages and is where mesh
// paths are resolved from (its folder).
Scene parseProject(std::string_view text, const std::filesystem::path& file);
LoadedProject parseProject(std::string_view text, const std::filesystem::path& file, const ProjectLoadOptions& options);

// Writes atomically; throws ProjectError when the file cannot be written, a
// mesh has no file to refer to (a generated mesh) or a number is not finite
// (JSON cannot hold it), leaving any old file as it was (io/atomic_file.h).
void saveProject(const Scene& scene, const std::filesystem::path& file);

// The text saveProject writes, mesh paths made relative to `file`'s folder.
std::string serializeProject(const Scene& scene, const std::filesystem::path& file);

}  // namespace hgrid
