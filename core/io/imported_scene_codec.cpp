#include "io/imported_scene_codec.h"

#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>
#include <vector>

#include "accel/bvh/mesh_blas.h"
#include "geometry/input_check.h"

namespace hgrid {

namespace {

// Both ends are the same build on the same machine (the worker is the
// studio's own executable), so values go in native byte order; the magic's
// version changes whenever the layout does.
constexpr std::string_view kMagic = "hgrid-imported-scene 1\n";

class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    m_bytes.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void putString(std::string_view s) {
    put(std::uint64_t(s.size()));
    m_bytes.append(s);
  }
  template <typename T>
  void putArray(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(std::uint64_t(values.size()));
    if (!values.empty()) m_bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  void putMagic() { m_bytes.append(kMagic); }
  std::string take() { return std::move(m_bytes); }

 private:
  std::string m_bytes;
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::filesystem::path& file) : m_rest(bytes), m_file(file) {}

  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T), "a value");
    T value;
    std::memcpy(&value, m_rest.data(), sizeof(T));
    m_rest.remove_prefix(sizeof(T));
    return value;
  }
  std::string getString() {
    const std::uint64_t size = get<std::uint64_t>();
    need(size, "a string");
    std::string s(m_rest.substr(0, size));
    m_rest.remove_prefix(size);
    return s;
  }
  template <typename T>
  std::vector<T> getArray() {
    const std::uint64_t count = get<std::uint64_t>();
    if (count > m_rest.size() / sizeof(T)) fail("an array of " + std::to_string(count) + " elements is cut short");
    std::vector<T> values(count);
    if (count > 0) std::memcpy(values.data(), m_rest.data(), count * sizeof(T));  // data() may be null
    m_rest.remove_prefix(count * sizeof(T));
    return values;
  }
  // A count of records of at least `minimumSize` bytes each.
  std::uint64_t getCount(std::size_t minimumSize) {
    const std::uint64_t count = get<std::uint64_t>();
    if (count > m_rest.size() / minimumSize) fail(std::to_string(count) + " records cannot fit in what is left");
    return count;
  }
  void expectMagic() {
    if (m_rest.substr(0, kMagic.size()) != kMagic) fail("it does not start with the expected header");
    m_rest.remove_prefix(kMagic.size());
  }
  void expectEnd() {
    if (!m_rest.empty()) fail(std::to_string(m_rest.size()) + " bytes after the end");
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw ImportError(m_file.string() + ": the import worker's answer is broken: " + why);
  }

 private:
  void need(std::uint64_t size, const char* what) const {
    if (size > m_rest.size()) fail(std::string(what) + " is cut short");
  }

  std::string_view m_rest;
  const std::filesystem::path& m_file;
};

void putMaterial(Writer& w, const Material& m) {
  w.putString(m.name);
  w.put(m.baseColor);
  w.put(m.ambient);
  w.put(m.diffuse);
  w.put(m.specular);
  w.put(m.phongExponent);
  w.put(m.mirror);
  w.put(m.emission);
}

Material getMaterial(Reader& r) {
  Material m;
  m.name = r.getString();
  m.baseColor = r.get<glm::vec3>();
  m.ambient = r.get<float>();
  m.diffuse = r.get<float>();
  m.specular = r.get<float>();
  m.phongExponent = r.get<float>();
  m.mirror = r.get<float>();
  m.emission = r.get<glm::vec3>();
  return m;
}

void putMesh(Writer& w, const MeshResource& resource) {
  const MeshAsset& mesh = resource.blas->mesh();
  w.putString(resource.name);
  w.putString(resource.path);
  w.putString(mesh.name);
  w.putArray(mesh.positions);
  w.putArray(mesh.indices);
  w.putArray(mesh.normals);
}

MeshResource getMesh(Reader& r, const std::filesystem::path& file) {
  MeshResource resource;
  resource.name = r.getString();
  resource.path = r.getString();
  MeshAsset mesh;
  mesh.name = r.getString();
  mesh.positions = r.getArray<glm::vec3>();
  mesh.indices = r.getArray<std::uint32_t>();
  mesh.normals = r.getArray<glm::vec3>();
  try {
    validateMesh(mesh);
  } catch (const InvalidGeometry& e) {
    throw ImportError(file.string() + ": the import worker's answer is broken: " + e.what());
  }
  resource.blas = std::make_shared<const MeshBlas>(std::move(mesh));
  return resource;
}

void putObject(Writer& w, const SceneObject& o) {
  w.putString(o.name);
  w.put(o.kind);
  w.put(o.transform.translation);
  w.put(o.transform.rotation);
  w.put(o.transform.scale);
  w.put(o.material);
  for (const glm::vec3& v : o.vertices) w.put(v);
  w.put(o.mesh);
}

SceneObject getObject(Reader& r) {
  SceneObject o;
  o.name = r.getString();
  o.kind = r.get<ShapeKind>();
  o.transform.translation = r.get<glm::vec3>();
  o.transform.rotation = r.get<glm::quat>();
  o.transform.scale = r.get<glm::vec3>();
  o.material = r.get<std::uint32_t>();
  for (glm::vec3& v : o.vertices) v = r.get<glm::vec3>();
  o.mesh = r.get<std::uint32_t>();
  return o;
}

}  // namespace

std::string encodeImportedScene(const ImportedScene& scene) {
  Writer w;
  w.putMagic();
  w.putString(scene.name);
  w.putString(scene.path);
  w.put(scene.metresPerUnit);
  w.put(std::uint64_t(scene.materials.size()));
  for (const Material& m : scene.materials) putMaterial(w, m);
  w.put(std::uint64_t(scene.meshes.size()));
  for (const MeshResource& m : scene.meshes) putMesh(w, m);
  w.put(std::uint64_t(scene.objects.size()));
  for (const SceneObject& o : scene.objects) putObject(w, o);
  return w.take();
}

ImportedScene decodeImportedScene(std::string_view bytes, const std::filesystem::path& file) {
  Reader r(bytes, file);
  r.expectMagic();
  ImportedScene scene;
  scene.name = r.getString();
  scene.path = r.getString();
  scene.metresPerUnit = r.get<float>();
  // The smallest record of each kind is its length-prefixed name alone.
  for (std::uint64_t n = r.getCount(sizeof(std::uint64_t)); n > 0; --n) scene.materials.push_back(getMaterial(r));
  for (std::uint64_t n = r.getCount(sizeof(std::uint64_t)); n > 0; --n) scene.meshes.push_back(getMesh(r, file));
  for (std::uint64_t n = r.getCount(sizeof(std::uint64_t)); n > 0; --n) {
    SceneObject o = getObject(r);
    if (o.kind != ShapeKind::Mesh || o.mesh >= scene.meshes.size() || o.material >= scene.materials.size())
      r.fail("object '" + o.name + "' names no mesh and material of the import");
    scene.objects.push_back(std::move(o));
  }
  r.expectEnd();
  return scene;
}

}  // namespace hgrid
