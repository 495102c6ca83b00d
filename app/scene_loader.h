// Turns a SCENE argument of the command line into the geometry the
// structures index and a camera to look at it with (DESIGN.md, "Command-line
// contract"): `builtin:NAME[:ARG]` (see scene/builtin_geometry.h) or a mesh
// file Assimp reads. A mesh file becomes one world object per triangle by
// default, so the grids are exercised on tens of thousands of objects; with
// `asInstance` it becomes ONE mesh instance holding its own BVH, the way the
// studio places imported meshes. Project files arrive with the project issue.
#pragma once

#include <string>
#include <string_view>

#include "accel/scene_geometry.h"
#include "scene/builtin_geometry.h"

namespace hgrid::cli {

struct SceneLoadOptions {
  bool meshAsInstance = false;
};

struct LoadedScene {
  std::string name;  // "sphereflake:4", "stanford-bunny.obj"
  SceneGeometry geometry;
  CameraPose camera;
  MeshBlasPtr mesh;  // the imported mesh when loaded as an instance, else null
};

// Throws InputError naming the scene and what is wrong with it.
LoadedScene loadScene(std::string_view spec, const SceneLoadOptions& options = {});

// "7381 spheres, 2 triangles, 0 meshes (0 triangles)": what the geometry holds.
std::string describeContents(const SceneGeometry& geometry);

// A camera that frames the box: looking at its centre from above and in
// front (+Y up, as most mesh files are), far enough for a 45° view.
CameraPose framingCamera(const Aabb& bounds);

}  // namespace hgrid::cli
