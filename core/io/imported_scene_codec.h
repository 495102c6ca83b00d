// An ImportedScene as bytes, so an import done in a child process (the
// import worker, io/import_worker.h) can hand its result to the parent.
// Little-endian, a magic and a version first, every string and array
// prefixed by its length. The reader trusts nothing: a count past the bytes
// that are left, a truncated stream, a mesh whose indices are out of range or
// whose positions are not finite, or an object naming a mesh or material
// that is not there is an ImportError naming the file, never a wild read. It
// builds each mesh's MeshBlas itself, from validated data.
//
// Everything importScene fills is carried: the name, path and unit, the
// materials, the meshes (name, path, positions, indices, normals) and the
// objects (name, kind, transform, material, vertices, mesh; ids unset).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "io/scene_import.h"

namespace hgrid {

std::string encodeImportedScene(const ImportedScene& scene);

// `file` names the mesh file in messages.
ImportedScene decodeImportedScene(std::string_view bytes, const std::filesystem::path& file);

}  // namespace hgrid
