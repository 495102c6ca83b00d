#include "scene/mesh_placeholder.h"

#include <memory>

#include "accel/bvh/mesh_blas.h"

namespace hgrid {

const MeshBlasPtr& placeholderMeshBlas() {
  static const MeshBlasPtr box = [] {
    MeshAsset mesh = makeBoxMesh(Aabb{glm::vec3(-0.5f), glm::vec3(0.5f)});
    mesh.name = "missing-mesh placeholder";
    return std::make_shared<const MeshBlas>(std::move(mesh));
  }();
  return box;
}

MeshResource missingMeshResource(std::string name, std::string path, std::string reason) {
  return {std::move(name), std::move(path), placeholderMeshBlas(), std::move(reason)};
}

}  // namespace hgrid
