#include "io/project_file.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <unordered_set>

#include <glm/geometric.hpp>

#include "geometry/input_check.h"
#include "io/import_worker.h"
#include "io/project_json.h"
#include "scene/mesh_placeholder.h"
#include "scene/scene_checks.h"
#include "scene/scene_shapes.h"

namespace hgrid {

namespace fs = std::filesystem;
using project::Json;

namespace {

constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t(1) << 31;  // 2 GiB

// A value in the document with its JSON path, so that every complaint names
// the file and the field ("/objects/3/transform/scale").
class Node {
 public:
  Node(const Json& value, std::string path, const std::string& file)
      : m_value(value), m_path(std::move(path)), m_file(file) {}

  // "FILE: /JSON/PATH: why", the form of every complaint about the file.
  std::string message(const std::string& why) const {
    return m_file + ": " + (m_path.empty() ? "/" : m_path) + ": " + why;
  }
  [[noreturn]] void fail(const std::string& why) const { throw ProjectError(message(why)); }
  const std::string& path() const { return m_path; }

  bool has(const char* key) const { return object().contains(key); }
  Node operator[](const char* key) const {
    const Json& obj = object();
    const auto it = obj.find(key);
    if (it == obj.end()) Node(m_value, m_path + "/" + key, m_file).fail("missing");
    return {*it, m_path + "/" + key, m_file};
  }
  // Calls read(member) when the member is there: optional fields keep the
  // scene model's defaults.
  template <typename Read>
  void optional(const char* key, Read&& read) const {
    if (has(key)) read((*this)[key]);
  }

  // The elements of an array of at most maxLength (exactly `length` if given).
  std::vector<Node> elements(std::size_t maxLength = kMaxProjectEntries, std::size_t exactLength = 0) const {
    if (!m_value.is_array()) fail("expected an array, got " + typeName());
    const std::size_t n = m_value.size();
    if (exactLength != 0 && n != exactLength)
      fail("expected " + std::to_string(exactLength) + " elements, got " + std::to_string(n));
    if (n > maxLength) fail(std::to_string(n) + " elements is more than the limit " + std::to_string(maxLength));
    std::vector<Node> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) out.emplace_back(m_value[i], m_path + "/" + std::to_string(i), m_file);
    return out;
  }

  // A finite number that fits a float.
  float number() const {
    if (!m_value.is_number()) fail("expected a number, got " + typeName());
    const double d = m_value.get<double>();
    // Tested in double: converting a double past the float range is undefined.
    if (!std::isfinite(d) || std::fabs(d) > double(std::numeric_limits<float>::max()))
      fail("number is not finite or out of float range");
    return float(d);
  }
  float number(float lo, float hi) const {
    const float f = number();
    if (!(f >= lo && f <= hi))
      fail("value " + std::to_string(f) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return f;
  }
  std::uint64_t integer(std::uint64_t lo, std::uint64_t hi) const {
    if (!m_value.is_number_integer()) fail("expected an integer, got " + typeName());
    if (m_value.is_number_unsigned() || m_value.get<std::int64_t>() >= 0) {
      const std::uint64_t v = m_value.get<std::uint64_t>();
      if (v >= lo && v <= hi) return v;
    }
    fail("value " + m_value.dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  std::string string() const {
    if (!m_value.is_string()) fail("expected a string, got " + typeName());
    return m_value.get<std::string>();
  }
  bool boolean() const {
    if (!m_value.is_boolean()) fail("expected true or false, got " + typeName());
    return m_value.get<bool>();
  }
  glm::vec3 vec3() const {
    const std::vector<Node> e = elements(3, 3);
    return {e[0].number(), e[1].number(), e[2].number()};
  }

 private:
  const Json& object() const {
    if (!m_value.is_object()) fail("expected an object, got " + typeName());
    return m_value;
  }
  std::string typeName() const { return m_value.type_name(); }

  const Json& m_value;
  std::string m_path;
  const std::string& m_file;
};

// Runs one of scene_checks.h's checks, its complaint at the node's path.
template <typename Check>
void checked(const Node& node, Check&& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    node.fail(e.what());
  }
}

ShapeKind readKind(const Node& node) {
  const std::string name = node.string();
  if (const std::optional<ShapeKind> kind = project::kindNamed(name)) return *kind;
  node.fail("unknown kind '" + name + "' (known: sphere, triangle, mesh)");
}

AccelKind readAccel(const Node& node) {
  const std::string name = node.string();
  if (const auto kind = parseAccelKind(name)) return *kind;
  std::string known;
  for (AccelKind k : allAccelKinds()) known.append(known.empty() ? "" : ", ").append(accelName(k));
  node.fail("unknown structure '" + name + "' (known: " + known + ")");
}

Transform readTransform(const Node& node) {
  Transform t;
  node.optional("translation", [&](const Node& n) { t.translation = n.vec3(); });
  node.optional("rotation", [&](const Node& n) {
    const std::vector<Node> e = n.elements(4, 4);
    t.rotation = glm::quat(e[0].number(), e[1].number(), e[2].number(), e[3].number());
    checked(n, [&] { checkRotation(t.rotation, "rotation"); });
  });
  node.optional("scale", [&](const Node& n) { t.scale = n.vec3(); });
  return t;
}

Material readMaterial(const Node& node) {
  Material m;
  node.optional("name", [&](const Node& n) { m.name = n.string(); });
  node.optional("baseColor", [&](const Node& n) { m.baseColor = n.vec3(); });
  node.optional("ambient", [&](const Node& n) { m.ambient = n.number(); });
  node.optional("diffuse", [&](const Node& n) { m.diffuse = n.number(); });
  node.optional("specular", [&](const Node& n) { m.specular = n.number(); });
  node.optional("phongExponent", [&](const Node& n) { m.phongExponent = n.number(0.0f, kMaxPhongExponent); });
  node.optional("mirror", [&](const Node& n) { m.mirror = n.number(); });
  node.optional("emission", [&](const Node& n) { m.emission = n.vec3(); });
  checked(node, [&] { checkMaterial(m); });
  return m;
}

// How one load reads the project's meshes: each file imported once (a file
// may hold several meshes, each saved as its own entry; a file that fails
// fails once), what a mesh that cannot be read becomes, and the warnings.
struct MeshLoading {
  struct ImportedFile {
    std::optional<ImportedScene> scene;
    std::string error;  // why it could not be imported, when it could not
  };
  MissingMeshes missing = MissingMeshes::Refuse;
  std::optional<ImportWorker> worker;  // where the files are imported
  std::map<fs::path, ImportedFile> files;
  std::vector<std::string> warnings;

  const ImportedFile& import(const fs::path& file) {
    auto found = files.find(file);
    if (found != files.end()) return found->second;
    ImportedFile imported;
    std::error_code ec;
    if (!fs::exists(file, ec)) {  // a folder or an unreadable file: importScene says which
      imported.error = "no such mesh file: " + file.string();
    } else {
      try {
        imported.scene = importScene(file, {.worker = worker});
      } catch (const std::exception& e) {  // ImportError, InvalidGeometry
        imported.error = e.what();
      }
    }
    return files.emplace(file, std::move(imported)).first->second;
  }
};

// The mesh of that name in the file; no name, the file's own name, or a file
// of one mesh means the whole file as one flattened mesh, as a hand-written
// project expects. Null with `why` (naming the file) when it is not there.
MeshBlasPtr findMesh(const MeshLoading::ImportedFile& file, const fs::path& path, const std::string& name,
                     std::string& why) {
  if (!file.scene) {
    why = file.error;
    return nullptr;
  }
  const ImportedScene& imported = *file.scene;
  for (auto it = imported.meshes.rbegin(); it != imported.meshes.rend(); ++it)  // the last of a name, as ever
    if (it->name == name) return it->blas;
  if (name.empty() || name == path.filename().string() || imported.meshes.size() == 1) {
    try {
      return std::make_shared<const MeshBlas>(flattenImport(imported));
    } catch (const std::exception& e) {  // InvalidGeometry
      why = path.string() + ": " + e.what();
      return nullptr;
    }
  }
  why = path.string() + " has no mesh named '" + name + "'";
  return nullptr;
}

// Resolves the mesh's path against the project's folder and takes its mesh
// from the file. One that cannot be read is refused, or (MissingMeshes::
// Placeholder) becomes the placeholder box with a warning: the same message.
MeshResource readMesh(const Node& node, const fs::path& projectDir, MeshLoading& loading) {
  std::string name;
  node.optional("name", [&](const Node& n) { name = n.string(); });
  const Node pathNode = node["path"];
  const fs::path relative = fs::path(pathNode.string());
  if (relative.empty()) pathNode.fail("empty mesh path");
  const fs::path resolved = (projectDir / relative).lexically_normal();
  std::string why;
  MeshBlasPtr blas = findMesh(loading.import(resolved), resolved, name, why);
  if (name.empty()) name = resolved.filename().string();
  if (blas) return {std::move(name), resolved.string(), std::move(blas)};
  if (loading.missing == MissingMeshes::Refuse) pathNode.fail(why);
  loading.warnings.push_back(pathNode.message(why));
  return missingMeshResource(std::move(name), resolved.string(), std::move(why));
}

SceneObject readObject(const Node& node, const Scene& scene) {
  SceneObject o;
  o.id = SceneObjectId(node["id"].integer(0, std::numeric_limits<SceneObjectId>::max() - 1));
  node.optional("name", [&](const Node& n) { o.name = n.string(); });
  o.kind = readKind(node["kind"]);
  node.optional("transform", [&](const Node& n) { o.transform = readTransform(n); });
  node.optional("material", [&](const Node& n) {
    if (scene.materials.empty()) n.fail("the project has no materials");
    o.material = std::uint32_t(n.integer(0, scene.materials.size() - 1));
  });
  if (o.kind == ShapeKind::Triangle) {
    const std::vector<Node> v = node["vertices"].elements(3, 3);
    for (int k = 0; k < 3; ++k) o.vertices[k] = v[k].vec3();
  }
  if (o.kind == ShapeKind::Mesh) {
    const Node mesh = node["mesh"];
    if (scene.meshes.empty()) mesh.fail("the project has no meshes");
    o.mesh = std::uint32_t(mesh.integer(0, scene.meshes.size() - 1));
  }
  // The engine must accept the shape too (a zero scale, a degenerate
  // transform): reject the file now, not in the first render.
  try {
    shapeOf(scene, o);
  } catch (const InvalidGeometry& e) {
    node.fail(e.what());
  }
  return o;
}

MotionPath readMotion(const Node& node, const std::unordered_set<SceneObjectId>& ids) {
  MotionPath m;
  const Node object = node["object"];
  m.object = SceneObjectId(object.integer(0, std::numeric_limits<SceneObjectId>::max()));
  if (!ids.contains(m.object)) object.fail("no object has id " + std::to_string(m.object));
  node.optional("base", [&](const Node& n) { m.base = n.vec3(); });
  node.optional("velocity", [&](const Node& n) { m.velocity = n.vec3(); });
  node.optional("amplitude", [&](const Node& n) { m.amplitude = n.vec3(); });
  node.optional("frequency", [&](const Node& n) { m.frequency = n.number(); });
  node.optional("phase", [&](const Node& n) { m.phase = n.number(); });
  return m;
}

void readCamera(const Node& node, Camera& camera) {
  node.optional("from", [&](const Node& n) { camera.from = n.vec3(); });
  node.optional("at", [&](const Node& n) { camera.at = n.vec3(); });
  node.optional("up", [&](const Node& n) { camera.up = n.vec3(); });
  node.optional("fov", [&](const Node& n) { camera.fovDegrees = n.number(); });
  checked(node, [&] { checkCamera(camera); });
}

void readSettings(const Node& node, SceneSettings& settings) {
  AccelSettings& a = settings.accelSettings;
  node.optional("accel", [&](const Node& n) { settings.accel = readAccel(n); });
  // Field by field, for the JSON path, by scene_checks.h's limits.
  node.optional("resolution", [&](const Node& n) { a.resolution = int(n.integer(0, kMaxAccelResolution)); });
  node.optional("levels", [&](const Node& n) { a.levels = int(n.integer(0, kMaxAccelLevels)); });
  node.optional("branching", [&](const Node& n) {
    a.branching = int(n.integer(2, 4));
    if (!isValidBranching(a.branching)) n.fail("branching must be 2 or 4");
  });
  node.optional("cellsPerAxis",
                [&](const Node& n) { a.cellsPerAxis = int(n.integer(kMinCellsPerAxis, kMaxCellsPerAxis)); });
  node.optional("bricks", [&](const Node& n) { a.bricks = n.boolean(); });
  node.optional("rebuildThreshold", [&](const Node& n) {
    a.rebuildThreshold = n.number(kMinRebuildThreshold, kMaxRebuildThreshold);
  });
  checked(node, [&] { checkSceneSettings(settings); });  // the same rules whole
}

// Brings an older document up to kProjectVersion, one step per version: a
// change to the format bumps kProjectVersion and adds the step from the
// version before it here. Version 1 is the first, so there is none yet.
using UpgradeStep = void (*)(Json& document);
constexpr std::array<UpgradeStep, kProjectVersion - 1> kUpgradeSteps{};

void upgrade(Json& document, int version) {
  for (int v = version; v < kProjectVersion; ++v) kUpgradeSteps[std::size_t(v - 1)](document);
  document["version"] = kProjectVersion;
}

Scene readScene(const Node& root, const fs::path& projectDir, MeshLoading& meshes) {
  Scene scene;
  root.optional("name", [&](const Node& n) { scene.name = n.string(); });
  root.optional("settings", [&](const Node& n) { readSettings(n, scene.settings); });
  root.optional("camera", [&](const Node& n) { readCamera(n, scene.camera); });
  root.optional("background", [&](const Node& n) { scene.background = n.vec3(); });
  root.optional("materials", [&](const Node& n) {
    scene.materials.clear();
    for (const Node& m : n.elements()) scene.materials.push_back(readMaterial(m));
    // Objects without a "material" use material 0, so there must be one.
    if (scene.materials.empty()) n.fail("a project needs at least one material");
  });
  root.optional("meshes", [&](const Node& n) {
    for (const Node& m : n.elements()) scene.meshes.push_back(readMesh(m, projectDir, meshes));
  });
  std::unordered_set<SceneObjectId> ids;
  SceneObjectId maxId = 0;
  for (const Node& o : root["objects"].elements()) {
    SceneObject object = readObject(o, scene);
    if (!ids.insert(object.id).second) o["id"].fail("id " + std::to_string(object.id) + " is used twice");
    maxId = std::max(maxId, object.id);
    scene.objects.push_back(std::move(object));
  }
  scene.nextId = scene.objects.empty() ? 0 : maxId + 1;
  root.optional("nextId", [&](const Node& n) {
    const auto next = SceneObjectId(n.integer(0, std::numeric_limits<SceneObjectId>::max()));
    if (next < scene.nextId) n.fail("nextId " + std::to_string(next) + " is not above every object id");
    scene.nextId = next;
  });
  root.optional("pointLights", [&](const Node& n) {
    for (const Node& l : n.elements()) {
      PointLight light;
      light.position = l["position"].vec3();
      l.optional("intensity", [&](const Node& v) { light.intensity = v.vec3(); });
      l.optional("falloff", [&](const Node& v) { light.falloff = v.boolean(); });
      scene.pointLights.push_back(light);
    }
  });
  root.optional("areaLights", [&](const Node& n) {
    for (const Node& l : n.elements()) {
      AreaLight light;
      light.corner = l["corner"].vec3();
      light.edgeU = l["edgeU"].vec3();
      light.edgeV = l["edgeV"].vec3();
      l.optional("radiance", [&](const Node& v) { light.radiance = v.vec3(); });
      if (glm::length(glm::cross(light.edgeU, light.edgeV)) == 0.0f) l.fail("the light's edges span no area");
      scene.areaLights.push_back(light);
    }
  });
  root.optional("motions", [&](const Node& n) {
    for (const Node& m : n.elements()) scene.motions.push_back(readMotion(m, ids));
  });
  return scene;
}

// A first pass over the text, before the document is built: the DOM parser
// says only the byte where the text is bad, and a 10^7-object file would
// cost 80 s and 6 GB before its size could be refused. This SAX handler
// keeps the JSON path of the value being read, so a syntax error or a number
// past the double range (1e999: JSON has no NaN or infinity literal, so that
// is how a non-finite number reaches us) names its field, and it stops once
// a member of the root (objects, materials...) passes kMaxProjectEntries,
// after reading that many: seconds, not minutes. It allocates only the path;
// its cost is within the noise of a whole load (sphereflake:5, 28 MB: 0.9 to
// 1.4 s with it, 1.0 to 1.6 s without).
class ProjectPrescan final : public nlohmann::json_sax<Json> {
 public:
  // Runs the pass; throws ProjectError naming `file` for a bad or too large text.
  static void check(std::string_view text, const std::string& file) {
    ProjectPrescan prescan;
    if (Json::sax_parse(text.begin(), text.end(), &prescan)) return;
    if (prescan.m_tooLarge)
      throw ProjectError(file + ": /" + *prescan.m_tooLarge + ": more than " + std::to_string(kMaxProjectEntries) +
                         " entries, the most a project holds");
    throw ProjectError(file + ": " + prescan.path() + ": not valid JSON (byte " + std::to_string(prescan.m_errorByte) +
                       "): " + prescan.m_error);
  }

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& key) override {
    m_levels.back().key = key;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& e) override {
    m_errorByte = byte;
    m_error = e.what();  // "[json.exception.out_of_range.406] number overflow parsing '1e999'"
    return false;
  }

 private:
  struct Level {
    bool isArray = false;
    std::size_t count = 0;  // the values read so far: an array's next index
    std::string key;        // an object's member being read
  };
  std::string path() const {
    std::string out;
    for (const Level& level : m_levels) out += "/" + (level.isArray ? std::to_string(level.count) : level.key);
    return out.empty() ? "/" : out;
  }
  bool value() {
    if (m_levels.empty()) return true;
    if (++m_levels.back().count > kMaxProjectEntries && m_levels.size() == 2) {  // in a member of the root
      m_tooLarge = m_levels.front().key;
      return false;
    }
    return true;
  }
  bool open(bool isArray) {
    m_levels.push_back({isArray, 0, {}});
    return true;
  }
  bool close() {
    m_levels.pop_back();
    return value();
  }

  std::vector<Level> m_levels;
  std::optional<std::string> m_tooLarge;  // the member of the root past the limit
  std::size_t m_errorByte = 0;
  std::string m_error;
};

}  // namespace

LoadedProject parseProject(std::string_view text, const fs::path& file, const ProjectLoadOptions& options) {
  const std::string name = file.string();
  ProjectPrescan::check(text, name);
  Json document;
  try {
    document = Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {  // the prescan has found these; kept for safety
    throw ProjectError(name + ": not valid JSON: " + e.what());
  }
  const Node root(document, "", name);
  if (root["format"].string() != kProjectFormat)
    root["format"].fail("expected \"" + std::string(kProjectFormat) + "\"");
  const int version = int(root["version"].integer(1, std::numeric_limits<int>::max()));
  if (version > kProjectVersion)
    root["version"].fail("version " + std::to_string(version) + " is newer than this build reads (up to " +
                         std::to_string(kProjectVersion) + ")");
  upgrade(document, version);
  MeshLoading meshes{.missing = options.missingMeshes, .worker = options.importWorker};
  Scene scene = readScene(root, project::projectFolder(file), meshes);
  return {std::move(scene), std::move(meshes.warnings)};
}

LoadedProject loadProject(const fs::path& file, const ProjectLoadOptions& options) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw ProjectError(file.string() + ": cannot read: " + ec.message());
  if (size > kMaxFileBytes)
    throw ProjectError(file.string() + ": " + std::to_string(size) + " bytes is larger than a project can be");
  // Why, in the system's words ("Permission denied"): a stream says only that it failed.
  const auto cannotRead = [&] { return ProjectError(file.string() + ": cannot read: " + std::strerror(errno)); };
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw cannotRead();
  std::string text(size, '\0');
  if (!in.read(text.data(), std::streamsize(size))) throw cannotRead();
  return parseProject(text, file, options);
}

Scene parseProject(std::string_view text, const fs::path& file) { return parseProject(text, file, {}).scene; }

Scene loadProject(const fs::path& file) { return loadProject(file, {}).scene; }

}  // namespace hgrid
