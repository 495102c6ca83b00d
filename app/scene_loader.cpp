#include "scene_loader.h"

#include <filesystem>
#include <memory>
#include <sstream>

#include <glm/geometric.hpp>

#include "cli_args.h"
#include "io/import_worker.h"
#include "io/project_file.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_shapes.h"

namespace hgrid::cli {

namespace {

constexpr std::string_view kBuiltinPrefix = "builtin:";

Scene fromBuiltin(std::string_view spec) {
  try {
    return makeBuiltinScene(spec.substr(kBuiltinPrefix.size()));
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

LoadedProject fromProject(const std::filesystem::path& file, MissingMeshes missingMeshes,
                          const std::optional<ImportWorker>& importWorker) {
  try {
    return loadProject(file, {.missingMeshes = missingMeshes, .importWorker = importWorker});
  } catch (const ProjectError& e) {
    throw InputError(e.what());
  }
}

Scene fromMeshFile(const std::filesystem::path& file, const SceneLoadOptions& options) {
  const ImportedScene imported = [&] {
    try {
      return importScene(file, {.worker = options.importWorker});
    } catch (const ImportError& e) {
      throw InputError(e.what());
    }
  }();
  const MeshAsset flat = flattenImport(imported);
  Scene scene;
  scene.name = file.filename().string();
  scene.materials.front().name = "mesh";
  const Aabb bounds = flat.bounds();
  if (options.meshAsInstance) {
    // The file's node hierarchy as named instances, with its materials.
    appendImport(scene, imported);
  } else {
    addTriangleObjects(scene, flat);
  }
  // A light above and beside the camera, bright enough for an irradiance of
  // about 1 at the centre of the mesh.
  scene.camera = framingCamera(bounds);
  const glm::vec3 offset = scene.camera.from - scene.camera.at;
  const glm::vec3 light = scene.camera.at + offset + 0.5f * glm::length(offset) * scene.camera.up;
  const glm::vec3 toCentre = light - bounds.center();
  scene.pointLights.push_back({light, glm::vec3(glm::dot(toCentre, toCentre)), true});
  scene.background = {0.3f, 0.32f, 0.36f};
  return scene;
}

}  // namespace

bool isMeshFileSpec(std::string_view spec) {
  return !spec.starts_with(kBuiltinPrefix) && std::filesystem::path(std::string(spec)).extension() != ".hgrid";
}

Scene loadSceneSpec(std::string_view spec, const SceneLoadOptions& options) {
  if (isMeshFileSpec(spec)) return fromMeshFile(std::filesystem::path(std::string(spec)), options);
  if (options.meshAsInstance) throw InputError(std::string(spec) + ": --as-instance applies to mesh files only");
  if (spec.starts_with(kBuiltinPrefix)) return fromBuiltin(spec);
  return fromProject(std::filesystem::path(std::string(spec)), MissingMeshes::Refuse, options.importWorker).scene;
}

EditableScene loadSceneForEditing(std::string_view spec, const std::optional<ImportWorker>& importWorker) {
  if (isMeshFileSpec(spec) || spec.starts_with(kBuiltinPrefix))
    return {loadSceneSpec(spec, {.meshAsInstance = isMeshFileSpec(spec), .importWorker = importWorker}), {}};
  LoadedProject loaded =
      fromProject(std::filesystem::path(std::string(spec)), MissingMeshes::Placeholder, importWorker);
  return {std::move(loaded.scene), std::move(loaded.warnings)};
}

std::string describeContents(const SceneGeometry& geometry) {
  std::size_t spheres = 0, triangles = 0, meshes = 0;
  for (GeometryId id : geometry.liveIds()) {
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

Camera framingCamera(const Aabb& bounds) {
  const glm::vec3 center = bounds.center();
  const float diagonal = std::max(bounds.diagonal(), 1e-6f);
  // The bounding sphere (radius diagonal / 2) fits a 45° view from
  // (diagonal / 2) / sin(22.5°) = 1.31 diagonals away; step back a little more.
  const glm::vec3 toEye = glm::normalize(glm::vec3(0.45f, 0.35f, 1.0f));
  return {center + 1.4f * diagonal * toEye, center, {0.0f, 1.0f, 0.0f}, 45.0f};
}

}  // namespace hgrid::cli
