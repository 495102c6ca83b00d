#include "scene_loader.h"

#include <filesystem>
#include <memory>
#include <sstream>

#include <glm/geometric.hpp>

#include "cli_args.h"
#include "geometry/input_check.h"
#include "io/mesh_import.h"

namespace hgrid::cli {

namespace {

constexpr std::string_view kBuiltinPrefix = "builtin:";

LoadedScene fromBuiltin(std::string_view spec) {
  const std::string_view name = spec.substr(kBuiltinPrefix.size());
  BuiltinScene builtin = [&] {
    try {
      return makeBuiltinScene(name);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }();
  LoadedScene scene;
  scene.name = builtin.name;
  scene.camera = builtin.camera;
  for (Shape& shape : builtin.shapes) scene.geometry.add(std::move(shape));
  return scene;
}

LoadedScene fromMeshFile(const std::filesystem::path& file, const SceneLoadOptions& options) {
  MeshAsset mesh = [&] {
    try {
      return importMesh(file);
    } catch (const ImportError& e) {
      throw InputError(e.what());
    }
  }();
  LoadedScene scene;
  scene.name = file.filename().string();
  scene.camera = framingCamera(mesh.bounds());
  if (options.meshAsInstance) {
    scene.mesh = std::make_shared<const MeshBlas>(std::move(mesh));
    scene.geometry.add(makeMeshInstance(scene.mesh, glm::mat4(1.0f)));
  } else {
    for (std::size_t i = 0; i < mesh.triangleCount(); ++i) scene.geometry.add(mesh.triangle(i));
  }
  return scene;
}

}  // namespace

LoadedScene loadScene(std::string_view spec, const SceneLoadOptions& options) {
  if (spec.starts_with(kBuiltinPrefix)) {
    if (options.meshAsInstance) throw InputError(std::string(spec) + ": --as-instance applies to mesh files only");
    return fromBuiltin(spec);
  }
  const std::filesystem::path file{std::string(spec)};
  if (file.extension() == ".hgrid")
    throw InputError(file.string() + ": project files are not supported by this build yet");
  return fromMeshFile(file, options);
}

std::string describeContents(const SceneGeometry& geometry) {
  std::size_t spheres = 0, triangles = 0, meshes = 0;
  for (ObjectId id : geometry.liveIds()) {
    switch (geometry.kind(id)) {
      case ShapeKind::Sphere: ++spheres; break;
      case ShapeKind::Triangle: ++triangles; break;
      case ShapeKind::Mesh: ++meshes; break;
    }
  }
  std::ostringstream s;
  s << geometry.liveCount() << " objects: " << spheres << " spheres, " << triangles << " triangles, " << meshes
    << " mesh instances (" << geometry.triangleCount() - triangles << " triangles)";
  return s.str();
}

CameraPose framingCamera(const Aabb& bounds) {
  const glm::vec3 center = bounds.center();
  const float diagonal = std::max(bounds.diagonal(), 1e-6f);
  // The bounding sphere (radius diagonal / 2) fits a 45° view from
  // (diagonal / 2) / sin(22.5°) = 1.31 diagonals away; step back a little more.
  const glm::vec3 toEye = glm::normalize(glm::vec3(0.45f, 0.35f, 1.0f));
  return {center + 1.4f * diagonal * toEye, center, {0.0f, 1.0f, 0.0f}, 45.0f};
}

}  // namespace hgrid::cli
