#include "io/project_file.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <utility>

#include "io/atomic_file.h"
#include "io/project_json.h"

namespace hgrid {

namespace fs = std::filesystem;
using project::Json;

namespace {

// The double whose shortest decimal form is the float's shortest form, so the
// file says 0.9, not 0.8999999761581421, and reads back as the same float.
double shortest(float f) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, f).ptr;
  double d = 0.0;
  std::from_chars(buffer, end, d);
  return d;
}

Json toJson(const glm::vec3& v) { return Json::array({shortest(v.x), shortest(v.y), shortest(v.z)}); }

Json toJson(const Material& m) {
  return {{"name", m.name},
          {"baseColor", toJson(m.baseColor)},
          {"ambient", shortest(m.ambient)},
          {"diffuse", shortest(m.diffuse)},
          {"specular", shortest(m.specular)},
          {"phongExponent", shortest(m.phongExponent)},
          {"mirror", shortest(m.mirror)},
          {"emission", toJson(m.emission)}};
}

Json toJson(const SceneObject& o) {
  const glm::quat& q = o.transform.rotation;
  Json j = {{"id", o.id},
            {"name", o.name},
            {"kind", project::kindName(o.kind)},
            {"transform",
             {{"translation", toJson(o.transform.translation)},
              {"rotation", Json::array({shortest(q.w), shortest(q.x), shortest(q.y), shortest(q.z)})},
              {"scale", toJson(o.transform.scale)}}},
            {"material", o.material}};
  if (o.kind == ShapeKind::Triangle)
    j["vertices"] = Json::array({toJson(o.vertices[0]), toJson(o.vertices[1]), toJson(o.vertices[2])});
  if (o.kind == ShapeKind::Mesh) j["mesh"] = o.mesh;
  return j;
}

// A mesh path relative to the project's folder, with '/' on every platform.
std::string relativeMeshPath(const MeshResource& mesh, const fs::path& projectDir, const fs::path& file) {
  if (mesh.path.empty())
    throw ProjectError(file.string() + ": mesh '" + mesh.name + "' was generated, not imported: it has no file to refer to");
  const fs::path absolute = fs::absolute(mesh.path).lexically_normal();
  const fs::path relative = absolute.lexically_relative(projectDir);
  return (relative.empty() ? absolute : relative).generic_string();
}

// The JSON path of the first number that is not finite, if any. JSON has no
// literal for it and nlohmann writes null, which would load as an error: a
// scene holding one is refused on save instead, before the old file is touched.
std::optional<std::string> firstNonFinite(const Json& value, const std::string& path = "") {
  if (value.is_number_float() && !std::isfinite(value.get<double>())) return path.empty() ? "/" : path;
  if (value.is_object())
    for (const auto& [key, member] : value.items())
      if (auto bad = firstNonFinite(member, path + "/" + key)) return bad;
  if (value.is_array())
    for (std::size_t i = 0; i < value.size(); ++i)
      if (auto bad = firstNonFinite(value[i], path + "/" + std::to_string(i))) return bad;
  return std::nullopt;
}

}  // namespace

std::string serializeProject(const Scene& scene, const fs::path& file) {
  // What could not be loaded again is not written.
  for (const auto& [name, count] : {std::pair<const char*, std::size_t>{"objects", scene.objects.size()},
                                    {"materials", scene.materials.size()}, {"meshes", scene.meshes.size()},
                                    {"pointLights", scene.pointLights.size()}, {"areaLights", scene.areaLights.size()},
                                    {"motions", scene.motions.size()}})
    if (count > kMaxProjectEntries)
      throw ProjectError(file.string() + ": cannot save: /" + name + ": " + std::to_string(count) + " entries, more than the " +
                         std::to_string(kMaxProjectEntries) + " a project holds");
  const fs::path dir = project::projectFolder(file);
  const AccelSettings& a = scene.settings.accelSettings;
  Json root = {{"format", kProjectFormat},
               {"version", kProjectVersion},
               {"name", scene.name},
               {"settings",
                {{"accel", accelName(scene.settings.accel)},
                 {"resolution", a.resolution},
                 {"levels", a.levels},
                 {"branching", a.branching},
                 {"cellsPerAxis", a.cellsPerAxis},
                 {"bricks", a.bricks},
                 {"rebuildThreshold", shortest(a.rebuildThreshold)}}},
               {"camera",
                {{"from", toJson(scene.camera.from)},
                 {"at", toJson(scene.camera.at)},
                 {"up", toJson(scene.camera.up)},
                 {"fov", shortest(scene.camera.fovDegrees)}}},
               {"background", toJson(scene.background)}};
  Json& materials = root["materials"] = Json::array();
  for (const Material& m : scene.materials) materials.push_back(toJson(m));
  Json& meshes = root["meshes"] = Json::array();
  for (const MeshResource& m : scene.meshes)
    meshes.push_back({{"name", m.name}, {"path", relativeMeshPath(m, dir, file)}});
  Json& objects = root["objects"] = Json::array();
  for (const SceneObject& o : scene.objects) objects.push_back(toJson(o));
  root["nextId"] = scene.nextId;
  Json& points = root["pointLights"] = Json::array();
  for (const PointLight& l : scene.pointLights)
    points.push_back({{"position", toJson(l.position)}, {"intensity", toJson(l.intensity)}, {"falloff", l.falloff}});
  Json& areas = root["areaLights"] = Json::array();
  for (const AreaLight& l : scene.areaLights)
    areas.push_back({{"corner", toJson(l.corner)},
                     {"edgeU", toJson(l.edgeU)},
                     {"edgeV", toJson(l.edgeV)},
                     {"radiance", toJson(l.radiance)}});
  Json& motions = root["motions"] = Json::array();
  for (const MotionPath& m : scene.motions)
    motions.push_back({{"object", m.object},
                       {"base", toJson(m.base)},
                       {"velocity", toJson(m.velocity)},
                       {"amplitude", toJson(m.amplitude)},
                       {"frequency", shortest(m.frequency)},
                       {"phase", shortest(m.phase)}});
  if (const auto bad = firstNonFinite(root)) throw ProjectError(file.string() + ": cannot save: " + *bad + ": not finite");
  return root.dump(2) + "\n";
}

void saveProject(const Scene& scene, const fs::path& file) {
  const std::string text = serializeProject(scene, file);
  try {
    writeFileAtomically(file, text);
  } catch (const AtomicWriteError& e) {
    throw ProjectError(file.string() + ": cannot save: " + e.what());
  }
}

}  // namespace hgrid
