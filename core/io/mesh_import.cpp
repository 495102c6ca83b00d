#include "io/mesh_import.h"

#include "io/import_worker.h"

namespace hgrid {

MeshAsset importMesh(const std::filesystem::path& file, const ImportOptions& options) {
  return flattenImport(importScene(file, options));
}

MeshAsset importMeshFromMemory(std::span<const std::byte> bytes, const std::filesystem::path& file,
                               const ImportOptions& options) {
  return flattenImport(importSceneFromMemory(bytes, file, options));
}

}  // namespace hgrid
