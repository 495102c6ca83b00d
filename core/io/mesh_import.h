// Mesh import as ONE concatenated MeshAsset, for `hgrid check` and the tests
// that want a file's triangles in world space: importScene (import_worker.h)
// followed by flattenImport, so there is one importer and one way to read a
// file. Failures are an ImportError naming the file and the reason, which the
// command line and the studio turn into a message, never a crash.
#pragma once

#include <filesystem>

#include "geometry/mesh_asset.h"
#include "io/scene_import.h"

namespace hgrid {

// Reads, triangulates and welds identical vertices, applies node transforms,
// drops point and line primitives, and validates the result. The mesh is
// named after the file.
MeshAsset importMesh(const std::filesystem::path& file, const ImportOptions& options = {});

// The same from bytes in memory (importSceneFromMemory): `file` names the
// mesh and its extension gives the format.
MeshAsset importMeshFromMemory(std::span<const std::byte> bytes, const std::filesystem::path& file,
                               const ImportOptions& options = {});

}  // namespace hgrid
