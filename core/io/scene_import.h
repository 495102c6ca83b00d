// Scene import through Assimp, in this process (design.md, "io/"): a
// file Assimp reads (OBJ with MTL, PLY, STL, OFF, glTF/GLB, FBX, ...) becomes
// a fragment of a Scene that keeps the file's node hierarchy as NAMED
// INSTANCES. Each Assimp mesh with triangles is one MeshResource (one shared
// MeshBlas); each use of a mesh by a node is one SceneObject of kind Mesh,
// named after the node, whose Transform is the node's accumulated matrix
// decomposed into translate/rotate/scale. A matrix that TRS cannot represent
// (shear, or a projective row) is baked into the vertices of a mesh copy for
// that one object, whose Transform is then the identity. Materials come from
// the file; FBX lengths are converted to metres. The progress callback lets
// the studio show a bar and cancel. Bad input is an ImportError naming the
// file; a cancel is an ImportCancelled, which is not an error. A file is
// imported by importScene (io/import_worker.h), which checks it and then
// runs this reader in a child process or here, as ImportOptions::worker says.
#pragma once

#include <filesystem>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/mesh_asset.h"
#include "scene/scene.h"

namespace hgrid {

// A mesh file that cannot be used: missing, unreadable, broken, or without
// triangles. The message starts with the file's path.
class ImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The progress callback returned false. Deliberately not an ImportError:
// the user asked for it, so nothing should report it as a broken file.
class ImportCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Called with a fraction in [0, 1] that never decreases, ending with 1; return
// false to cancel. Assimp's reading is the first 90 %, building the meshes
// the rest. It runs on the importing thread.
using ImportProgress = std::function<bool(float fraction)>;

// A child process to import in (io/import_worker.h): an executable whose
// main() answers runImportWorkerIfAsked.
struct ImportWorker {
  std::filesystem::path executable;
  std::vector<std::string> arguments;  // before kImportWorkerFlag and the file
};

struct ImportOptions {
  ImportProgress progress;
  // Fill MeshAsset::normals for meshes the file gives none (OpenMesh).
  bool computeMissingNormals = true;
  // Where importScene runs the import; nullopt: in this process. The
  // readers below run here whatever it says.
  std::optional<ImportWorker> worker;
};

struct ImportedScene {
  std::string name;       // the file name, "CornellBox-Original.obj"
  std::string path;       // as given, recorded in each MeshResource
  float metresPerUnit = 1.0f;  // FBX: the file's unit, already applied to the root transform
  std::vector<Material> materials;     // the file's, in its order
  std::vector<MeshResource> meshes;
  // Kind Mesh; `mesh` indexes `meshes`, `material` indexes `materials`;
  // names unique within the import; ids unset (appendImport assigns them).
  std::vector<SceneObject> objects;
};

// Whether Assimp has an importer for the file's extension (the file is not
// opened): what a file dialog's filter or a drop checks before importing.
bool hasMeshImporter(const std::filesystem::path& file);

// Reads a file with Assimp in this process; importScene (io/import_worker.h)
// has checked that it is there and can be opened. Throws ImportError (bad
// file) or ImportCancelled (the callback said stop).
ImportedScene importSceneInProcess(const std::filesystem::path& file, const ImportOptions& options = {});

// The same from the bytes of a file already in memory (a fuzz input, a
// download): `file` names the import in messages and in the result, and its
// extension tells Assimp the format to try first; it is not opened. Files
// the bytes refer to (an OBJ's MTL) are looked for by Assimp's file system,
// relative to the working folder, as their paths are written.
ImportedScene importSceneFromMemory(std::span<const std::byte> bytes, const std::filesystem::path& file,
                                    const ImportOptions& options = {});

// Appends the import to a scene: its materials and meshes after the scene's
// own (indices shifted), its objects with fresh ids and names made unique
// against the scene's ("tallBox" → "tallBox 2"). Returns the new ids.
std::vector<SceneObjectId> appendImport(Scene& scene, const ImportedScene& imported);

// All objects of the import as one world-space mesh (each instance's
// vertices and normals moved by its transform), named after the file.
MeshAsset flattenImport(const ImportedScene& imported);

}  // namespace hgrid
