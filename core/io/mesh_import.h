// Mesh import through Assimp: any file Assimp reads (OBJ, PLY, STL, OFF,
// glTF/GLB, FBX, ...) becomes one MeshAsset. The file's node hierarchy is
// walked and each node's accumulated transform applied to its meshes, so a
// glTF whose parent node rotates Y-up to Z-up lands where a viewer shows it;
// all meshes are concatenated for now (named instances come with the scene
// model). Failures are an ImportError naming the file and the reason, which
// the command line and the studio turn into a message, never a crash.
#pragma once

#include <filesystem>
#include <stdexcept>

#include "geometry/mesh_asset.h"

namespace hgrid {

// A mesh file that cannot be used: missing, unreadable, broken, or without
// triangles. The message starts with the file's path.
class ImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads, triangulates and welds identical vertices (aiProcess_Triangulate |
// aiProcess_JoinIdenticalVertices), bakes node transforms into positions,
// drops point and line primitives, and validates the result (validateMesh).
// The mesh is named after the file.
MeshAsset importMesh(const std::filesystem::path& file);

}  // namespace hgrid
