// Turns a SCENE argument of the command line into a full scene model
// (design.md, "Command-line contract"): `builtin:NAME[:ARG]` (see
// scene/builtin_scenes.h), a `.hgrid` project (io/project_file.h), or a mesh
// file Assimp reads. A mesh file becomes one triangle object per triangle by
// default, so the grids are exercised on tens of thousands of objects; with
// `meshAsInstance` it keeps the file's node hierarchy as named mesh
// instances, each holding its own BVH, with the file's materials: the way
// the studio places imported meshes. Either way it gets a camera that frames
// it and a light beside the camera, so it renders as is.
// Commands build the engine's geometry from the result with buildGeometry()
// (scene/scene_shapes.h).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "accel/scene_geometry.h"
#include "io/scene_import.h"
#include "scene/scene.h"

namespace hgrid::cli {

struct SceneLoadOptions {
  bool meshAsInstance = false;  // mesh files only; an error for other scenes
  // Where mesh files, a project's too, are imported (io/import_worker.h); nullopt: in this process.
  std::optional<ImportWorker> importWorker;
};

// True when SCENE names a mesh file (neither builtin:NAME nor a .hgrid project).
bool isMeshFileSpec(std::string_view spec);

// Throws InputError naming the scene and what is wrong with it. The scene's
// name is "sphereflake:4", the project's or the mesh file's name.
Scene loadSceneSpec(std::string_view spec, const SceneLoadOptions& options = {});

// What the studio opens, and what was wrong without stopping it.
struct EditableScene {
  Scene scene;
  std::vector<std::string> warnings;  // one per mesh of a project standing as a placeholder
};

// The studio's way to open SCENE: a mesh file as instances (meshAsInstance),
// a project whose mesh files are missing or unreadable with placeholders and
// a warning each (io/project_file.h, MissingMeshes::Placeholder); otherwise
// as loadSceneSpec, whose callers (the commands) keep refusing such projects.
// Mesh files are imported in `importWorker` (SceneLoadOptions::importWorker).
EditableScene loadSceneForEditing(std::string_view spec, const std::optional<ImportWorker>& importWorker);

// "7381 spheres, 2 triangles, 0 meshes (0 triangles)": what the geometry holds.
std::string describeContents(const SceneGeometry& geometry);

// A camera that frames the box: looking at its centre from above and in
// front (+Y up, as most mesh files are), far enough for a 45° view.
Camera framingCamera(const Aabb& bounds);

}  // namespace hgrid::cli
