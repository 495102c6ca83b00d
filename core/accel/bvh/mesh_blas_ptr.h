// The handle by which scenes and structures share a mesh asset's BLAS
// (mesh_blas.h), without that header: the scene model (scene/scene.h) holds
// meshes by it and stays plain data, free of the wide-BVH traversal and the
// SIMD kernels the full type brings in.
#pragma once

#include <memory>

namespace hgrid {

class MeshBlas;
using MeshBlasPtr = std::shared_ptr<const MeshBlas>;

}  // namespace hgrid
