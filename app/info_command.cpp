#include "info_command.h"

#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "accel/accelerator.h"
#include "cli_args.h"
#include "io/mesh_checks.h"
#include "scene/scene_shapes.h"
#include "scene_loader.h"

namespace hgrid::cli {

namespace {

using Json = nlohmann::ordered_json;  // keys in the order written, for people reading it

constexpr OptionSpec kOptions[] = {
    {"--accel", "A", "the structure whose statistics are shown (default hgrid)"},
    {"--json", "", "print one JSON object instead of text"},
    {"--help", "", "this text"},
};

Json toJson(const glm::vec3& v) { return Json::array({v.x, v.y, v.z}); }

Json countObjects(const Scene& scene) {
  std::uint64_t spheres = 0, triangles = 0, instances = 0, instancedTriangles = 0, meshTriangles = 0;
  for (const SceneObject& o : scene.objects) {
    switch (o.kind) {
      case ShapeKind::Sphere: ++spheres; break;
      case ShapeKind::Triangle: ++triangles; break;
      case ShapeKind::Mesh:
        ++instances;
        instancedTriangles += scene.meshes.at(o.mesh).blas->mesh().triangleCount();
        break;
    }
  }
  for (const MeshResource& m : scene.meshes) meshTriangles += m.blas->mesh().triangleCount();
  return {{"objects", scene.objects.size()},
          {"spheres", spheres},
          {"triangles", triangles},
          {"mesh_instances", instances},
          {"meshes", scene.meshes.size()},
          // unique: each mesh once; instanced: each mesh once per instance.
          {"unique_triangles", triangles + meshTriangles},
          {"instanced_triangles", triangles + instancedTriangles}};
}

Json describeAccel(AccelKind kind, const Scene& scene, const SceneGeometry& geometry) {
  auto accel = makeAccelerator(kind, scene.settings.accelSettings);
  accel->build(geometry);
  const AccelStats s = accel->stats();
  Json levels = Json::array();
  for (const LevelStats& l : s.levels)
    levels.push_back({{"level", l.level},
                      {"cells", l.cells},
                      {"occupied_cells", l.occupiedCells},
                      {"occupancy", l.cells ? double(l.occupiedCells) / double(l.cells) : 0.0},
                      {"references", l.references},
                      {"objects", l.objects},
                      {"cell_size", l.cellSize}});
  Json out = {{"name", accelName(kind)}, {"objects", s.objects},          {"cells", s.cells},
              {"references", s.references}, {"memory_bytes", s.memoryBytes}, {"levels", levels}};
  if (s.bricks > 0)
    out["bricks"] = {{"count", s.bricks}, {"objects", s.brickObjects}, {"largest", s.largestBrick}};
  return out;
}

Json describeMeshes(const Scene& scene) {
  Json meshes = Json::array();
  for (const MeshResource& m : scene.meshes) {
    const MeshReport r = checkMesh(m.blas->mesh());
    meshes.push_back({{"name", m.name},
                      {"path", m.path},
                      {"vertices", r.vertices},
                      {"triangles", r.faces},
                      {"has_normals", !m.blas->mesh().normals.empty()},
                      {"memory_bytes", m.blas->memoryBytes()},
                      {"degenerate_faces", r.degenerateFaces},
                      {"boundary_edges", r.boundaryEdges},
                      {"non_manifold_edges", r.nonManifoldEdges},
                      {"non_manifold_vertices", r.nonManifoldVertices},
                      {"refused_faces", r.refusedFaces},
                      {"watertight", r.watertight()}});
  }
  return meshes;
}

Json describeScene(const Scene& scene, AccelKind kind) {
  const SceneGeometryView view = buildGeometry(scene);
  const Aabb bounds = view.geometry.sceneBounds();
  Json info = {{"scene", scene.name}, {"counts", countObjects(scene)}};
  info["bounds"] = {{"min", toJson(bounds.lo)}, {"max", toJson(bounds.hi)}, {"diagonal", bounds.diagonal()}};
  info["accel"] = describeAccel(kind, scene, view.geometry);
  info["meshes"] = describeMeshes(scene);
  std::uint64_t meshBytes = 0;
  for (const Json& m : info["meshes"]) meshBytes += m["memory_bytes"].get<std::uint64_t>();
  info["memory_bytes"] = {{"accel", info["accel"]["memory_bytes"]}, {"meshes", meshBytes}};
  return info;
}

std::string vec(const Json& v) {
  std::ostringstream s;
  s << "(" << v[0].get<float>() << ", " << v[1].get<float>() << ", " << v[2].get<float>() << ")";
  return s.str();
}

// The text form reads the JSON, so the two cannot say different things.
void printText(const Json& info, std::ostream& out) {
  const Json& c = info["counts"];
  out << "scene " << info["scene"].get<std::string>() << "\n"
      << "objects: " << c["objects"] << " (" << c["spheres"] << " spheres, " << c["triangles"] << " triangles, "
      << c["mesh_instances"] << " mesh instances of " << c["meshes"] << " meshes)\n"
      << "triangles: " << c["unique_triangles"] << " unique, " << c["instanced_triangles"] << " instanced\n"
      << "bounds: " << vec(info["bounds"]["min"]) << " .. " << vec(info["bounds"]["max"]) << ", diagonal "
      << info["bounds"]["diagonal"].get<float>() << "\n";
  const Json& a = info["accel"];
  out << "accel " << a["name"].get<std::string>() << ": " << a["cells"] << " cells, " << a["references"]
      << " references, " << a["memory_bytes"] << " bytes\n";
  for (const Json& l : a["levels"])
    out << "  level " << l["level"] << ": " << l["occupied_cells"] << " of " << l["cells"] << " cells occupied ("
        << 100.0 * l["occupancy"].get<double>() << " %), " << l["references"] << " references, " << l["objects"]
        << " objects, cell size " << l["cell_size"].get<float>() << "\n";
  if (a.contains("bricks"))
    out << "  bricks: " << a["bricks"]["count"] << ", holding " << a["bricks"]["objects"]
        << " of the leaf level's objects, at most " << a["bricks"]["largest"] << " each\n";
  for (const Json& m : info["meshes"])
    out << "mesh " << m["name"].get<std::string>() << ": " << m["vertices"] << " vertices, " << m["triangles"]
        << " triangles, " << m["degenerate_faces"] << " degenerate, " << m["boundary_edges"] << " boundary edges, "
        << m["non_manifold_edges"] << " non-manifold edges, " << m["non_manifold_vertices"]
        << " non-manifold vertices, " << m["refused_faces"] << " refused faces"
        << (m["watertight"].get<bool>() ? " (watertight)" : "") << "\n";
  out << "memory: " << info["memory_bytes"]["accel"] << " bytes accel + " << info["memory_bytes"]["meshes"]
      << " bytes meshes\n";
}

}  // namespace

void printInfoUsage(std::ostream& out) {
  out << "usage: hgrid info SCENE [options]\n"
         "  Object and triangle counts (unique and instanced), bounds, the grid levels and\n"
         "  their occupancy, memory, and a validation report per mesh (degenerate faces,\n"
         "  boundary and non-manifold edges). Exit 0, or 2 on bad arguments or input.\n"
         "options:\n";
  printOptions(out, kOptions);
}

int runInfoCommand(std::span<const std::string> args) {
  const ParsedArgs parsed = parseArgs(args, kOptions);
  if (parsed.has("--help")) {
    printInfoUsage(std::cout);
    return kExitOk;
  }
  if (parsed.positional.size() != 1)
    throw InputError("expected one SCENE, got " + std::to_string(parsed.positional.size()) + " arguments");
  const std::string& spec = parsed.positional.front();
  const std::string accel = parsed.valueOr("--accel", "hgrid");
  const std::optional<AccelKind> kind = parseAccelKind(accel);
  if (!kind) throw InputError("--accel: unknown structure '" + accel + "'");

  // A mesh file is loaded as instances, the way the studio places it, so its
  // meshes have validation reports.
  const Scene scene = loadSceneSpec(spec, {isMeshFileSpec(spec)});
  const Json info = describeScene(scene, *kind);
  if (parsed.has("--json"))
    std::cout << info.dump(2) << "\n";
  else
    printText(info, std::cout);
  return kExitOk;
}

}  // namespace hgrid::cli
