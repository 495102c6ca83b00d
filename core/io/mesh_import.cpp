#include "io/mesh_import.h"

namespace hgrid {

MeshAsset importMesh(const std::filesystem::path& file, const ImportOptions& options) {
  return flattenImport(importScene(file, options));
}

}  // namespace hgrid
