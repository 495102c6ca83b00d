#include "io/scene_import.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <unordered_set>

#include <assimp/Importer.hpp>
#include <assimp/ProgressHandler.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>

#include "accel/bvh/mesh_blas.h"
#include "geometry/input_check.h"
#include "io/mesh_checks.h"

namespace hgrid {

namespace {

constexpr float kReadShare = 0.9f;  // of the progress bar: Assimp's parsing; the rest is building meshes

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& reason) {
  throw ImportError(file.string() + ": " + reason);
}

// Forwards Assimp's progress to the user's callback, monotonic and scaled to
// [0, kReadShare]. Assimp ignores the return value of some of its own calls,
// so a cancel is also remembered and checked after ReadFile. Update() must
// not throw (Assimp's contract), so a throwing callback cancels and its
// exception is rethrown once Assimp has returned.
class ProgressBridge : public Assimp::ProgressHandler {
 public:
  explicit ProgressBridge(const ImportProgress& callback) : m_callback(callback) {}

  bool Update(float percentage) override { return report(kReadShare * std::clamp(percentage, 0.0f, 1.0f)); }

  bool report(float fraction) noexcept {
    if (m_cancelled) return false;
    m_last = std::max(m_last, fraction);
    if (!m_callback) return true;
    try {
      m_cancelled = !m_callback(m_last);
    } catch (...) {
      m_error = std::current_exception();
      m_cancelled = true;
    }
    return !m_cancelled;
  }

  // Throws what the callback threw, or ImportCancelled if it said stop.
  void throwIfStopped(const std::filesystem::path& file) const {
    if (m_error) std::rethrow_exception(m_error);
    if (m_cancelled) throw ImportCancelled(file.string() + ": import cancelled");
  }

 private:
  const ImportProgress& m_callback;
  float m_last = 0.0f;
  bool m_cancelled = false;
  std::exception_ptr m_error;
};

// The importer does not own a handler set by the caller only if it is reset
// before the importer dies ("release pointer in the possession of the caller").
struct HandlerGuard {
  Assimp::Importer& importer;
  ~HandlerGuard() { importer.SetProgressHandler(nullptr); }
};

glm::vec3 toVec(const aiVector3D& v) { return {v.x, v.y, v.z}; }
glm::vec3 toVec(const aiColor3D& c) { return {c.r, c.g, c.b}; }

glm::mat4 toGlm(const aiMatrix4x4& m) {
  glm::mat4 g;  // glm is column-major: g[column][row]; Assimp is row-major
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) g[c][r] = m[r][c];
  return g;
}

// OBJ/MTL: Kd → base colour (kd 1, the colour is the reflectance), Ks →
// Phong strength (its largest channel), Ns → exponent, Ke → emission.
// glTF: the base colour factor, which Assimp also reports as diffuse.
Material toMaterial(const aiMaterial& m, unsigned index) {
  Material out;
  aiString name;
  out.name = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0 ? name.C_Str()
                                                                        : "material " + std::to_string(index);
  aiColor4D base;
  aiColor3D colour;
  if (m.Get(AI_MATKEY_BASE_COLOR, base) == AI_SUCCESS) {
    out.baseColor = {base.r, base.g, base.b};
    out.diffuse = 1.0f;
  } else if (m.Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS) {
    out.baseColor = toVec(colour);
    out.diffuse = 1.0f;
  }
  if (m.Get(AI_MATKEY_COLOR_SPECULAR, colour) == AI_SUCCESS) out.specular = std::max({colour.r, colour.g, colour.b});
  float shininess = 0.0f;
  if (m.Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && shininess > 0.0f) out.phongExponent = shininess;
  if (m.Get(AI_MATKEY_COLOR_EMISSIVE, colour) == AI_SUCCESS) out.emission = toVec(colour);
  return out;
}

// Unit normals from the file, or none when it has none or any is unusable
// (zero or not finite), in which case they are computed.
std::vector<glm::vec3> fileNormals(const aiMesh& mesh) {
  if (!mesh.HasNormals()) return {};
  std::vector<glm::vec3> normals(mesh.mNumVertices);
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const glm::vec3 n = toVec(mesh.mNormals[v]);
    const float length = glm::length(n);
    if (!std::isfinite(length) || length == 0.0f) return {};
    normals[v] = n / length;
  }
  return normals;
}

// The triangles of one Assimp mesh; after aiProcess_Triangulate a face is a
// triangle, a line or a point, and only triangles can be hit. nullopt when
// it has none.
std::optional<MeshAsset> toMeshAsset(const std::filesystem::path& file, const aiMesh& in, unsigned index,
                                     const ImportOptions& options) {
  MeshAsset mesh;
  mesh.name = in.mName.length > 0 ? in.mName.C_Str() : "mesh " + std::to_string(index);
  for (unsigned f = 0; f < in.mNumFaces; ++f) {
    const aiFace& face = in.mFaces[f];
    if (face.mNumIndices == 3) mesh.indices.insert(mesh.indices.end(), face.mIndices, face.mIndices + 3);
  }
  if (mesh.indices.empty()) return std::nullopt;
  mesh.positions.reserve(in.mNumVertices);
  for (unsigned v = 0; v < in.mNumVertices; ++v) mesh.positions.push_back(toVec(in.mVertices[v]));
  try {
    validateMesh(mesh);  // positions first: normals of NaN vertices mean nothing
    mesh.normals = fileNormals(in);
    if (mesh.normals.empty() && options.computeMissingNormals) mesh.normals = computeVertexNormals(mesh);
    validateMesh(mesh);
  } catch (const InvalidGeometry& e) {
    fail(file, e.what());
  }
  return mesh;
}

// The mesh moved by a matrix: positions by it, normals by its inverse
// transpose (renormalised), as a new asset.
MeshAsset transformed(const MeshAsset& mesh, const glm::mat4& m, std::string name) {
  MeshAsset out;
  out.name = std::move(name);
  out.indices = mesh.indices;
  out.positions.reserve(mesh.positions.size());
  for (const glm::vec3& p : mesh.positions) out.positions.push_back(glm::vec3(m * glm::vec4(p, 1.0f)));
  const glm::mat3 normalMatrix = glm::inverseTranspose(glm::mat3(m));
  out.normals.reserve(mesh.normals.size());
  for (const glm::vec3& n : mesh.normals) {
    const glm::vec3 moved = normalMatrix * n;
    const float length = glm::length(moved);
    out.normals.push_back(length > 0.0f ? moved / length : glm::vec3(0.0f));
  }
  return out;
}

// TRS of a matrix, or nullopt when TRS cannot reproduce it (shear, a
// projective bottom row, or rounding beyond 1e-5 of the matrix's scale).
std::optional<Transform> decompose(const aiMatrix4x4& m) {
  aiVector3D scaling, position;
  aiQuaternion rotation;
  m.Decompose(scaling, rotation, position);
  Transform t;
  t.translation = toVec(position);
  t.rotation = glm::quat(rotation.w, rotation.x, rotation.y, rotation.z);
  t.scale = toVec(scaling);
  const glm::mat4 original = toGlm(m), recomposed = t.matrix();
  float magnitude = 1.0f, error = 0.0f;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      magnitude = std::max(magnitude, std::fabs(original[c][r]));
      error = std::max(error, std::fabs(original[c][r] - recomposed[c][r]));
    }
  if (!(error <= 1e-5f * magnitude)) return std::nullopt;  // also catches NaN
  return t;
}

// `base`, or "base 2", "base 3", ... : the first not in `used`, then taken.
std::string takeUniqueName(const std::string& base, std::unordered_set<std::string>& used) {
  std::string name = base;
  for (int n = 2; !used.insert(name).second; ++n) name = base + " " + std::to_string(n);
  return name;
}

// The extension without its dot and in lower case ("obj", "fbx"): how the
// format is known (and what Assimp's reading from memory is told).
std::string formatHint(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// FBX stores lengths in its UnitScaleFactor: centimetres per file unit.
// Other formats are taken as authored (glTF is metres by its spec; OBJ, PLY,
// STL and OFF have no unit).
float metresPerUnit(const std::filesystem::path& file, const aiScene& scene) {
  if (formatHint(file) != "fbx" || !scene.mMetaData) return 1.0f;
  double factor = 0.0;
  float factorFloat = 0.0f;
  if (!scene.mMetaData->Get("UnitScaleFactor", factor) && scene.mMetaData->Get("UnitScaleFactor", factorFloat))
    factor = factorFloat;
  return std::isfinite(factor) && factor > 0.0 ? float(factor / 100.0) : 1.0f;
}

// Walks the node tree: one object per (node, mesh) pair, named after the node.
struct NodeWalk {
  const std::filesystem::path& file;
  const aiScene& scene;
  const std::vector<int>& meshIndex;  // Assimp mesh → ImportedScene mesh, -1 for no triangles
  ImportedScene& out;
  std::unordered_set<std::string> usedNames;

  // Deeper than any real file; a hostile one must not overflow the stack.
  static constexpr int kMaxDepth = 1024;

  void visit(const aiNode& node, const aiMatrix4x4& parentToWorld, int depth = 0) {
    if (depth > kMaxDepth) fail(file, "node hierarchy deeper than " + std::to_string(kMaxDepth));
    const aiMatrix4x4 toWorld = parentToWorld * node.mTransformation;
    const std::string nodeName = node.mName.length > 0 ? node.mName.C_Str() : "object";
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const unsigned assimpMesh = node.mMeshes[k];
      if (meshIndex[assimpMesh] < 0) continue;
      const auto mesh = std::uint32_t(meshIndex[assimpMesh]);
      SceneObject object;
      object.kind = ShapeKind::Mesh;
      object.mesh = mesh;
      object.material = scene.mMeshes[assimpMesh]->mMaterialIndex;
      // A node with several meshes (one per material in OBJ) names each part.
      object.name = takeUniqueName(node.mNumMeshes == 1 ? nodeName : nodeName + "/" + out.meshes[mesh].name,
                                   usedNames);
      if (const std::optional<Transform> t = decompose(toWorld)) {
        object.transform = *t;
      } else {
        bakeInto(object, toGlm(toWorld));
      }
      out.objects.push_back(std::move(object));
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) visit(*node.mChildren[c], toWorld, depth + 1);
  }

  // A matrix TRS cannot hold goes into the vertices of a copy of the mesh
  // made for this object alone; its Transform stays the identity.
  void bakeInto(SceneObject& object, const glm::mat4& m) {
    const MeshResource& source = out.meshes[object.mesh];
    MeshAsset baked = transformed(source.blas->mesh(), m, source.name + " (baked for " + object.name + ")");
    try {
      validateMesh(baked);
      out.meshes.push_back({baked.name, out.path, std::make_shared<const MeshBlas>(std::move(baked))});
    } catch (const InvalidGeometry& e) {
      fail(file, "node '" + object.name + "': " + e.what());
    }
    object.mesh = std::uint32_t(out.meshes.size() - 1);
  }
};

// ValidateDataStructure rejects files whose indices or counts are broken
// instead of handing us out-of-range data. Not PreTransformVertices: the
// hierarchy is kept as instances.
constexpr unsigned kImportSteps =
    aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure;

// The one import, whether Assimp reads a file or bytes: `read(importer,
// steps)` is ReadFile or ReadFileFromMemory; everything after it is shared.
template <class Read>
ImportedScene importWith(const std::filesystem::path& file, const ImportOptions& options, const Read& read) {
  Assimp::Importer importer;
  ProgressBridge progress(options.progress);
  importer.SetProgressHandler(&progress);
  const HandlerGuard guard{importer};
  const aiScene* scene = read(importer, kImportSteps);
  progress.throwIfStopped(file);
  if (!scene) fail(file, std::string("cannot import: ") + importer.GetErrorString());
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode)
    fail(file, "the file is incomplete (no geometry Assimp could use)");

  ImportedScene out;
  out.name = file.filename().string();
  out.path = file.string();
  out.metresPerUnit = metresPerUnit(file, *scene);
  for (unsigned m = 0; m < scene->mNumMaterials; ++m) out.materials.push_back(toMaterial(*scene->mMaterials[m], m));
  if (out.materials.empty()) out.materials.push_back(Material{});

  std::vector<int> meshIndex(scene->mNumMeshes, -1);
  // Unique mesh names: a project finds a file's mesh again by its name.
  std::unordered_set<std::string> meshNames;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    if (!progress.report(kReadShare + (1.0f - kReadShare) * float(m) / float(scene->mNumMeshes)))
      progress.throwIfStopped(file);
    std::optional<MeshAsset> mesh = toMeshAsset(file, *scene->mMeshes[m], m, options);
    if (!mesh) continue;
    meshIndex[m] = int(out.meshes.size());
    std::string name = takeUniqueName(mesh->name, meshNames);
    out.meshes.push_back({std::move(name), out.path, std::make_shared<const MeshBlas>(std::move(*mesh))});
  }
  if (out.meshes.empty()) fail(file, "contains no triangles");

  aiMatrix4x4 units;
  aiMatrix4x4::Scaling(aiVector3D(out.metresPerUnit), units);
  NodeWalk{file, *scene, meshIndex, out, {}}.visit(*scene->mRootNode, units);
  if (out.objects.empty()) fail(file, "no node uses a mesh with triangles");
  for (SceneObject& object : out.objects)
    if (object.material >= out.materials.size()) object.material = 0;
  if (!progress.report(1.0f)) progress.throwIfStopped(file);
  return out;
}

}  // namespace

bool hasMeshImporter(const std::filesystem::path& file) {
  const std::string extension = file.extension().string();
  return extension.size() > 1 && Assimp::Importer().IsExtensionSupported(extension.c_str());
}

ImportedScene importSceneInProcess(const std::filesystem::path& file, const ImportOptions& options) {
  return importWith(file, options, [&](Assimp::Importer& importer, unsigned steps) {
    return importer.ReadFile(file.string(), steps);
  });
}

ImportedScene importSceneFromMemory(std::span<const std::byte> bytes, const std::filesystem::path& file,
                                    const ImportOptions& options) {
  // Assimp refuses an empty buffer with a message about its parameters.
  if (bytes.empty()) fail(file, "the file is empty");
  const std::string hint = formatHint(file);
  return importWith(file, options, [&](Assimp::Importer& importer, unsigned steps) {
    return importer.ReadFileFromMemory(bytes.data(), bytes.size(), steps, hint.c_str());
  });
}

std::vector<SceneObjectId> appendImport(Scene& scene, const ImportedScene& imported) {
  const auto materialBase = std::uint32_t(scene.materials.size());
  const auto meshBase = std::uint32_t(scene.meshes.size());
  scene.materials.insert(scene.materials.end(), imported.materials.begin(), imported.materials.end());
  scene.meshes.insert(scene.meshes.end(), imported.meshes.begin(), imported.meshes.end());
  std::unordered_set<std::string> used;
  for (const SceneObject& o : scene.objects) used.insert(o.name);
  std::vector<SceneObjectId> ids;
  for (SceneObject object : imported.objects) {
    object.material += materialBase;
    object.mesh += meshBase;
    object.name = takeUniqueName(object.name, used);
    ids.push_back(scene.add(std::move(object)));
  }
  return ids;
}

MeshAsset flattenImport(const ImportedScene& imported) {
  MeshAsset flat;
  flat.name = imported.name;
  // Normals survive only if every part has them; a partial array would not
  // line up with the positions.
  const bool allNormals = std::all_of(imported.objects.begin(), imported.objects.end(), [&](const SceneObject& o) {
    return !imported.meshes[o.mesh].blas->mesh().normals.empty();
  });
  for (const SceneObject& object : imported.objects) {
    const MeshAsset part = transformed(imported.meshes[object.mesh].blas->mesh(), object.transform.matrix(), {});
    const auto base = std::uint32_t(flat.positions.size());
    flat.positions.insert(flat.positions.end(), part.positions.begin(), part.positions.end());
    if (allNormals) flat.normals.insert(flat.normals.end(), part.normals.begin(), part.normals.end());
    for (const std::uint32_t i : part.indices) flat.indices.push_back(base + i);
  }
  try {
    validateMesh(flat);
  } catch (const InvalidGeometry& e) {
    throw ImportError(imported.path + ": " + e.what());
  }
  return flat;
}

}  // namespace hgrid
