#include "io/mesh_import.h"

#include <string>
#include <system_error>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "geometry/input_check.h"

namespace hgrid {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& reason) {
  throw ImportError(file.string() + ": " + reason);
}

// Appends the triangles of every mesh under `node`, positions moved to world
// space by the node's accumulated transform. A mesh that several nodes use is
// appended once per use, as a viewer would draw it.
void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parentToWorld, MeshAsset& out) {
  const aiMatrix4x4 toWorld = parentToWorld * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto base = std::uint32_t(out.positions.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = toWorld * mesh.mVertices[v];
      out.positions.emplace_back(p.x, p.y, p.z);
    }
    // After aiProcess_Triangulate a face is a triangle, a line or a point;
    // only triangles can be hit.
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.indices.insert(out.indices.end(),
                         {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) appendNode(scene, *node.mChildren[c], toWorld, out);
}

}  // namespace

MeshAsset importMesh(const std::filesystem::path& file) {
  // Assimp's own message for a missing file is vague; say it plainly.
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) fail(file, "no such file");
  if (!std::filesystem::is_regular_file(file, ec)) fail(file, "not a regular file");

  Assimp::Importer importer;
  // ValidateDataStructure rejects files whose indices or counts are broken
  // instead of handing us out-of-range data. Not PreTransformVertices: the
  // node walk below keeps the hierarchy's transforms under our control.
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure);
  if (!scene) fail(file, std::string("cannot import: ") + importer.GetErrorString());
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode)
    fail(file, "the file is incomplete (no geometry Assimp could use)");

  MeshAsset mesh;
  mesh.name = file.filename().string();
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), mesh);
  if (mesh.triangleCount() == 0) fail(file, "contains no triangles");
  try {
    validateMesh(mesh);
  } catch (const InvalidGeometry& e) {
    fail(file, e.what());
  }
  return mesh;
}

}  // namespace hgrid
