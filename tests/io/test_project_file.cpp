#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <variant>

#include "accel/accelerator.h"
#include "io/import_worker.h"
#include "io/project_file.h"
#include "io/scene_import.h"
#include "render/progressive_renderer.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_shapes.h"
#include "temp_file.h"
#include "test_data.h"

using namespace hgrid;
namespace fs = std::filesystem;

namespace {

using test::readText;
using test::TempDir;
using test::writeText;

const fs::path kExample = fs::path(HGRID_RESOURCES_DIR) / "examples" / "two-spheres.hgrid";

// The oracle of a load: the engine's shapes, compared exactly.
void requireSameGeometry(const Scene& a, const Scene& b) {
  const SceneGeometryView ga = buildGeometry(a), gb = buildGeometry(b);
  REQUIRE(ga.geometry.liveCount() == gb.geometry.liveCount());
  for (GeometryId id : ga.geometry.liveIds()) {
    const Shape &sa = ga.geometry.shape(id), &sb = gb.geometry.shape(id);
    REQUIRE(sa.index() == sb.index());
    if (const auto* s = std::get_if<Sphere>(&sa)) {
      CHECK(s->center == std::get<Sphere>(sb).center);
      CHECK(s->radius == std::get<Sphere>(sb).radius);
    } else if (const auto* t = std::get_if<Triangle>(&sa)) {
      const Triangle& u = std::get<Triangle>(sb);
      CHECK((t->v0 == u.v0 && t->v1 == u.v1 && t->v2 == u.v2));
    } else {
      const auto& m = std::get<MeshInstance>(sa);
      const auto& n = std::get<MeshInstance>(sb);
      CHECK(m.objectToWorld == n.objectToWorld);
      CHECK(m.blas->mesh().positions == n.blas->mesh().positions);
      CHECK(m.blas->mesh().indices == n.blas->mesh().indices);
    }
  }
}

// A tetrahedron as OBJ text: a mesh file for the tests to refer to.
constexpr const char* kTetrahedronObj =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

}  // namespace

TEST_CASE("The README's example project loads", "[io][project]") {
  const Scene scene = loadProject(kExample);
  CHECK(scene.name == "two spheres");
  REQUIRE(scene.objects.size() == 3);
  CHECK(scene.objects[1].name == "mirror ball");
  CHECK(scene.objects[1].kind == ShapeKind::Sphere);
  CHECK(scene.objects[1].transform.scale == glm::vec3(0.75f));
  CHECK(scene.materials.size() == 3);
  CHECK(scene.materials[1].mirror == 0.7f);
  CHECK(scene.pointLights.size() == 1);
  CHECK(scene.nextId == 3);  // not given: one past the largest id
  CHECK(scene.settings.accel == AccelKind::HierarchicalGrid);
  CHECK(buildGeometry(scene).geometry.liveCount() == 3);
  // The README shows exactly this file.
  const std::string readme = readText(fs::path(HGRID_RESOURCES_DIR).parent_path() / "README.md");
  CHECK(readme.find("```json\n" + readText(kExample) + "```") != std::string::npos);
}

TEST_CASE("Projects round-trip: save, load, save is byte-identical and the geometry is the same", "[io][project]") {
  TempDir dir("roundtrip");
  for (const char* spec : {"sphereflake:2", "triangles-expanding", "cornell"}) {
    INFO(spec);
    Scene original = makeBuiltinScene(spec);
    original.objects[1].transform.rotation = glm::normalize(glm::quat(0.3f, 0.1f, -0.7f, 0.2f));
    const fs::path file = dir.path / "scene.hgrid";
    saveProject(original, file);
    const std::string first = readText(file);
    const Scene loaded = loadProject(file);
    saveProject(loaded, file);
    CHECK(readText(file) == first);
    requireSameGeometry(original, loaded);
    CHECK(loaded.motions.size() == original.motions.size());
    CHECK(loaded.pointLights.size() == original.pointLights.size());
    CHECK(loaded.areaLights.size() == original.areaLights.size());
    CHECK(loaded.nextId == original.nextId);
    CHECK(loaded.background == original.background);
  }
  // The structure's settings come back, a non-default homing rule and the
  // paper's pure grid (no bricks) included.
  Scene paper = makeBuiltinScene("sphereflake:1");
  paper.settings.accelSettings.cellsPerAxis = 2;
  paper.settings.accelSettings.bricks = false;
  paper.settings.accelSettings.branching = 4;
  saveProject(paper, dir.path / "paper.hgrid");
  CHECK(loadProject(dir.path / "paper.hgrid").settings == paper.settings);
  // The example, as a person wrote it, settles after one save.
  const Scene example = loadProject(kExample);
  saveProject(example, dir.path / "example.hgrid");
  const std::string first = readText(dir.path / "example.hgrid");
  saveProject(loadProject(dir.path / "example.hgrid"), dir.path / "example.hgrid");
  CHECK(readText(dir.path / "example.hgrid") == first);
  // Nothing but the projects is left in the folder: no temporary files.
  for (const auto& entry : fs::directory_iterator(dir.path)) CHECK(entry.path().extension() == ".hgrid");
}

TEST_CASE("Projects round-trip: the loaded project renders the same image", "[io][project][render]") {
  TempDir dir("roundtrip-render");
  const auto renderScene = [](const Scene& scene) {
    const SceneGeometryView view = buildGeometry(scene);
    auto accel = makeAccelerator(scene.settings.accel, scene.settings.accelSettings);
    accel->build(view.geometry);
    accel->commit();
    RenderOptions options;
    options.width = options.height = 32;
    options.spp = 2;
    return render(scene, view, *accel, options);
  };
  for (const char* spec : {"sphereflake:2", "cornell"}) {
    INFO(spec);
    const Scene original = makeBuiltinScene(spec);
    saveProject(original, dir.path / "scene.hgrid");
    const Image before = renderScene(original);
    const Image after = renderScene(loadProject(dir.path / "scene.hgrid"));
    REQUIRE(after.pixels.size() == before.pixels.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < before.pixels.size(); ++i) differing += before.pixels[i] != after.pixels[i];
    CHECK(differing == 0);
  }
}

TEST_CASE("Projects round-trip: a file of several meshes keeps each instance's own mesh", "[io][project][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  TempDir dir("multi-mesh");
  Scene original;
  appendImport(original, importScene(data / "CornellBox" / "CornellBox-Original.obj"));
  REQUIRE(original.meshes.size() > 1);
  saveProject(original, dir.path / "box.hgrid");
  const Scene loaded = loadProject(dir.path / "box.hgrid");
  REQUIRE(loaded.meshes.size() == original.meshes.size());
  for (std::size_t m = 0; m < original.meshes.size(); ++m) {
    INFO("mesh " << original.meshes[m].name);
    CHECK(loaded.meshes[m].blas->mesh().triangleCount() == original.meshes[m].blas->mesh().triangleCount());
    CHECK(loaded.meshes[m].blas->bounds().lo == original.meshes[m].blas->bounds().lo);
    CHECK(loaded.meshes[m].blas->bounds().hi == original.meshes[m].blas->bounds().hi);
  }
  requireSameGeometry(original, loaded);
}

TEST_CASE("Mesh paths are saved relative to the project and resolved against it", "[io][project]") {
  TempDir dir("meshes");
  writeText(dir.path / "meshes" / "tet.obj", kTetrahedronObj);
  const std::string project = R"({"format": "hgrid-project", "version": 1,
    "meshes": [{"name": "tet", "path": "meshes/tet.obj"}],
    "objects": [{"id": 4, "kind": "mesh", "mesh": 0,
                 "transform": {"translation": [1, 2, 3], "scale": [2, 2, 2]}}]})";
  writeText(dir.path / "p.hgrid", project);
  const Scene scene = loadProject(dir.path / "p.hgrid");
  REQUIRE(scene.meshes.size() == 1);
  CHECK(scene.meshes[0].blas->mesh().triangleCount() == 4);
  CHECK(scene.nextId == 5);
  // Saved from another folder, the path is relative to the new file.
  fs::create_directories(dir.path / "sub");
  saveProject(scene, dir.path / "sub" / "copy.hgrid");
  const std::string saved = readText(dir.path / "sub" / "copy.hgrid");
  CHECK(saved.find("\"path\": \"../meshes/tet.obj\"") != std::string::npos);
  const Scene copy = loadProject(dir.path / "sub" / "copy.hgrid");
  requireSameGeometry(scene, copy);
  saveProject(copy, dir.path / "sub" / "copy.hgrid");
  CHECK(readText(dir.path / "sub" / "copy.hgrid") == saved);
}

TEST_CASE("A failed save leaves the old project as it was", "[io][project][input]") {
  TempDir dir("atomic");
  const fs::path file = dir.path / "keep.hgrid";
  saveProject(makeSphereflakeScene(0), file);
  const std::string before = readText(file);
  Scene generated = makeSphereflakeScene(0);
  generated.meshes.push_back({"sphere", "", std::make_shared<const MeshBlas>(makeUvSphereMesh({}, 1.0f, 8, 8))});
  CHECK_THROWS_AS(saveProject(generated, file), ProjectError);
  CHECK(readText(file) == before);
  CHECK_THROWS_WITH(saveProject(generated, dir.path / "no-such-folder" / "x.hgrid"), Catch::Contains("x.hgrid"));
  CHECK_THROWS_AS(saveProject(makeSphereflakeScene(0), dir.path / "no-such-folder" / "x.hgrid"), ProjectError);
  for (const auto& entry : fs::directory_iterator(dir.path)) CHECK(entry.path().filename() == "keep.hgrid");
}

TEST_CASE("A bad project is an error naming the file and the JSON path", "[io][project][input]") {
  const std::string good = readText(kExample);
  REQUIRE(!good.empty());
  struct Case {
    const char* find;
    const char* replace;
    const char* expected;  // in the message, after the file name
  };
  const Case cases[] = {
      {R"("scale": [0.75, 0.75, 0.75])", R"("scale": "big")", "/objects/1/transform/scale: expected an array"},
      {R"("scale": [0.75, 0.75, 0.75])", R"("scale": [0.75, 0.75])", "/objects/1/transform/scale: expected 3"},
      {R"("kind": "sphere", "material": 0,)", R"("material": 0,)", "/objects/0/kind: missing"},
      {R"("kind": "triangle")", R"("kind": "cube")", "/objects/2/kind: unknown kind 'cube'"},
      {R"("accel": "hgrid")", R"("accel": "octree")", "/settings/accel: unknown structure 'octree'"},
      {R"("accel": "hgrid")", R"("accel": 7)", "/settings/accel: expected a string"},
      {R"("fov": 40)", R"("fov": 1e999)", "number overflow"},
      {R"("fov": 40)", R"("fov": 180)", "/camera: camera field of view (degrees) 180 is outside (0, 180)"},
      {R"("scale": [1, 1, 1] })", R"("scale": [1, 1, 1], "rotation": [2, 0, 0, 0] })",
       "/objects/0/transform/rotation: rotation is not a unit quaternion"},
      {R"("accel": "hgrid" })", R"("accel": "hgrid", "branching": 3 })", "/settings/branching: branching must be 2 or 4"},
      {R"("accel": "hgrid" })", R"("accel": "hgrid", "cellsPerAxis": 5 })", "/settings/cellsPerAxis: value 5 is outside"},
      {R"("accel": "hgrid" })", R"("accel": "hgrid", "bricks": 1 })", "/settings/bricks: expected true or false"},
      {R"("phongExponent": 40)", R"("phongExponent": 2e6)", "/materials/1/phongExponent: value"},
      {R"("translation": [-1, 0, 1])", R"("translation": [-1, 0, 1e39])",
       "/objects/0/transform/translation/2: number is not finite or out of float range"},
      {R"("material": 2,)", R"("material": 4000000000,)", "/objects/2/material: value 4000000000 is outside"},
      {R"("id": 1,)", R"("id": 0,)", "/objects/1/id: id 0 is used twice"},
      {R"("id": 2,)", R"("id": -2,)", "/objects/2/id: value -2 is outside"},
      {R"("version": 1,)", R"("version": 99,)", "/version: version 99 is newer"},
      {R"("version": 1,)", R"("version": "1",)", "/version: expected an integer"},
      {R"("format": "hgrid-project")", R"("format": "blender")", "/format: expected \"hgrid-project\""},
      {R"("objects": [)", R"("nextId": 1, "objects": [)", "/nextId: nextId 1 is not above every object id"},
      {R"([[-20, -20, 0], [20, -20, 0], [0, 20, 0]])", R"([[-20, -20, 0], [20, -20, 0]])",
       "/objects/2/vertices: expected 3 elements, got 2"},
      {R"("scale": [1, 1, 1])", R"("scale": [0, 0, 0])", "/objects/0: "},
      {R"("diffuse": 0.9 })", R"("diffuse": NaN })", "not valid JSON"},
      {R"("up": [0, 0, 1])", R"("up": [0, 6, -1.5])", "/camera: camera 'up' is zero or parallel"},
      {R"("translation": [-1, 0, 1], "scale": [1, 1, 1])", R"("translation": [-1, 0, 3e38], "scale": [1e38, 1, 1])",
       "exceed the float range"},
  };
  const fs::path name = "projects/bad.hgrid";
  for (const Case& c : cases) {
    std::string text = good;
    const auto at = text.find(c.find);
    REQUIRE(at != std::string::npos);
    text.replace(at, std::string_view(c.find).size(), c.replace);
    INFO(c.replace);
    CHECK_THROWS_AS(parseProject(text, name), ProjectError);
    CHECK_THROWS_WITH(parseProject(text, name), Catch::StartsWith(name.string() + ": ") && Catch::Contains(c.expected));
  }

  // No materials at all, while objects use material 0 by default.
  CHECK_THROWS_WITH(parseProject(R"({"format": "hgrid-project", "version": 1, "materials": [], "objects": []})", name),
                    Catch::Contains("/materials: a project needs at least one material"));

  // Absurd sizes: a vertex list of a thousand entries.
  std::string many = R"({"format": "hgrid-project", "version": 1, "objects": [{"id": 0, "kind": "triangle", "vertices": [)";
  for (int i = 0; i < 1000; ++i) many += std::string(i ? "," : "") + "[0,0,0]";
  many += "]}]}";
  CHECK_THROWS_WITH(parseProject(many, name), Catch::Contains("/objects/0/vertices: expected 3 elements, got 1000"));

  // Truncated JSON, at every length.
  for (std::size_t n = 0; n < good.size(); n += 37)
    CHECK_THROWS_WITH(parseProject(good.substr(0, n), name), Catch::StartsWith(name.string() + ": "));

  // The top level is not an object; a missing project; a missing mesh file.
  CHECK_THROWS_WITH(parseProject("[1, 2]", name), Catch::Contains(": /: expected an object"));
  CHECK_THROWS_WITH(loadProject("no-such-project.hgrid"), Catch::StartsWith("no-such-project.hgrid: cannot read"));
  const std::string missingMesh = R"({"format": "hgrid-project", "version": 1,
    "meshes": [{"path": "gone.obj"}], "objects": []})";
  CHECK_THROWS_WITH(parseProject(missingMesh, name), Catch::Contains("/meshes/0/path: no such mesh file") &&
                                                         Catch::Contains("gone.obj"));
}

TEST_CASE("A failed load leaves the caller's scene untouched", "[io][project][input]") {
  TempDir dir("untouched");
  writeText(dir.path / "bad.hgrid", R"({"format": "hgrid-project", "version": 1, "objects": [{"id": 0}]})");
  Scene scene = makeSphereflakeScene(1);
  CHECK_THROWS_WITH(scene = loadProject(dir.path / "bad.hgrid"), Catch::Contains("/objects/0/kind: missing"));
  CHECK(scene.objects.size() == 12);
  CHECK(scene.name == "sphereflake:1");
}

// ------------------------------------------------- missing mesh files

namespace {

// OBJ files of two meshes each: a (the tetrahedron) and c, or a and b.
const std::string kMeshesAC = std::string("o a\n") + kTetrahedronObj + "o c\nv 0 0 2\nv 1 0 2\nv 0 1 2\nf 5 6 7\n";
const std::string kMeshesAB = std::string("o a\n") + kTetrahedronObj + "o b\nv 0 0 3\nv 1 0 3\nv 0 1 3\nf 5 6 7\n";

// A folder with a project of five mesh entries, all present when it was
// saved (so the file is in the writer's own form), then: gone.obj deleted
// (two entries use it), broken.obj overwritten with garbage, two.obj left
// with meshes a and b but not the "c" an entry names. here.obj stays.
struct MissingMeshProject {
  TempDir dir{"missing-meshes"};
  fs::path file = dir.path / "p.hgrid";
  fs::path path(const char* name) const { return (dir.path / name).lexically_normal(); }

  MissingMeshProject() {
    writeText(dir.path / "here.obj", kTetrahedronObj);
    writeText(dir.path / "gone.obj", kTetrahedronObj);
    writeText(dir.path / "broken.obj", kTetrahedronObj);
    writeText(dir.path / "two.obj", kMeshesAC);
    writeText(file, R"({"format": "hgrid-project", "version": 1,
      "materials": [{"name": "grey"}, {"name": "red", "baseColor": [1, 0, 0]}],
      "meshes": [{"name": "here", "path": "here.obj"}, {"name": "gone", "path": "gone.obj"},
                 {"name": "broken", "path": "./broken.obj"}, {"name": "c", "path": "two.obj"},
                 {"name": "gone too", "path": "gone.obj"}],
      "objects": [{"id": 0, "kind": "sphere"},
                  {"id": 3, "kind": "mesh", "mesh": 0},
                  {"id": 5, "kind": "mesh", "mesh": 1, "material": 1,
                   "transform": {"translation": [2, 0, 0], "scale": [2, 3, 4]}},
                  {"id": 7, "kind": "mesh", "mesh": 2,
                   "transform": {"translation": [0, 5, 0], "rotation": [0.6, 0.8, 0, 0]}},
                  {"id": 9, "kind": "mesh", "mesh": 3}, {"id": 11, "kind": "mesh", "mesh": 4}]})");
    saveProject(loadProject(file), file);
    fs::remove(dir.path / "gone.obj");
    writeText(dir.path / "broken.obj", "this is not a mesh\n\x01\x02\x03 f 9 9 9\n");
    writeText(dir.path / "two.obj", kMeshesAB);
  }
};

}  // namespace

TEST_CASE("Missing mesh files: refused by default with the error they always gave", "[io][project][missing]") {
  MissingMeshProject p;
  const std::string expected = p.file.string() + ": /meshes/1/path: no such mesh file: " + p.path("gone.obj").string();
  CHECK_THROWS_AS(loadProject(p.file), ProjectError);
  CHECK_THROWS_WITH(loadProject(p.file), expected);
  CHECK_THROWS_WITH(loadProject(p.file, {.missingMeshes = MissingMeshes::Refuse}), expected);
  // A file that is there but broken is refused too, naming it.
  writeText(p.dir.path / "gone.obj", kTetrahedronObj);
  CHECK_THROWS_WITH(loadProject(p.file),
                    Catch::StartsWith(p.file.string() + ": /meshes/2/path: " + p.path("broken.obj").string()));
}

TEST_CASE("Missing mesh files: placeholders with one warning each, the entries saved back byte for byte",
          "[io][project][missing]") {
  MissingMeshProject p;
  const std::string original = readText(p.file);
  const LoadedProject loaded = loadProject(p.file, {.missingMeshes = MissingMeshes::Placeholder});
  const Scene& scene = loaded.scene;

  // One warning per entry that could not be read, in order, each naming the
  // project, the entry and the mesh file; the first is the default's error.
  REQUIRE(loaded.warnings.size() == 4);
  try {
    loadProject(p.file);
    FAIL("the default load accepted a missing mesh");
  } catch (const ProjectError& e) {
    CHECK(loaded.warnings[0] == e.what());
  }
  const char* const files[] = {"gone.obj", "broken.obj", "two.obj", "gone.obj"};
  for (std::size_t w = 0; w < 4; ++w) {
    const std::string entry = "/meshes/" + std::to_string(w + 1) + "/path: ";
    CHECK_THAT(loaded.warnings[w],
               Catch::StartsWith(p.file.string() + ": " + entry) && Catch::Contains(p.path(files[w]).string()));
  }
  CHECK_THAT(loaded.warnings[2], Catch::Contains("has no mesh named 'c'"));

  // The mesh that is there is the file's; the others keep name and path,
  // say why, and stand as the unit box.
  REQUIRE(scene.meshes.size() == 5);
  CHECK_FALSE(scene.meshes[0].isMissing());
  CHECK(scene.meshes[0].blas->mesh().triangleCount() == 4);
  const std::pair<const char*, const char*> entries[] = {
      {"gone", "gone.obj"}, {"broken", "broken.obj"}, {"c", "two.obj"}, {"gone too", "gone.obj"}};
  for (std::size_t m = 1; m < 5; ++m) {
    const MeshResource& mesh = scene.meshes[m];
    INFO(mesh.name);
    CHECK(mesh.isMissing());
    CHECK(mesh.name == entries[m - 1].first);
    CHECK(mesh.path == p.path(entries[m - 1].second).string());
    CHECK_THAT(mesh.missing, Catch::Contains(mesh.path));
    CHECK_THAT(loaded.warnings[m - 1], Catch::EndsWith(mesh.missing));
    REQUIRE(mesh.blas);
    CHECK(mesh.blas->mesh().triangleCount() == 12);
    CHECK(mesh.blas->mesh().bounds().lo == glm::vec3(-0.5f));
    CHECK(mesh.blas->mesh().bounds().hi == glm::vec3(0.5f));
  }

  // The instances keep their ids, transforms, materials and mesh indices.
  const SceneObject* gone = scene.find(5);
  REQUIRE(gone);
  CHECK(gone->mesh == 1);
  CHECK(gone->material == 1);
  CHECK(gone->transform.translation == glm::vec3(2, 0, 0));
  CHECK(gone->transform.scale == glm::vec3(2, 3, 4));
  CHECK(scene.find(7)->transform.rotation == glm::quat(0.6f, 0.8f, 0.0f, 0.0f));
  CHECK(scene.objects.size() == 6);

  // Saved, the file is the one read, byte for byte: the mesh entries too.
  CHECK(serializeProject(scene, p.file) == original);
  const fs::path copy = p.dir.path / "copy.hgrid";
  saveProject(scene, copy);
  CHECK(readText(copy) == original);
  // Loaded again, the missing meshes are equal (the placeholder is one
  // asset; a file's mesh is a new one each load), and so are the objects.
  const Scene again = loadProject(copy, {.missingMeshes = MissingMeshes::Placeholder}).scene;
  for (std::size_t m = 1; m < 5; ++m) CHECK(again.meshes[m] == scene.meshes[m]);
  CHECK(again.objects == scene.objects);

  // The placeholder traces as the box: a ray along +y through the centre of
  // instance 5 (half-extent 1.5 in y) meets it at y = -1.5, t = 8.5.
  const SceneGeometryView view = buildGeometry(scene);
  auto brute = makeAccelerator(AccelKind::Brute);
  brute->build(view.geometry);
  brute->commit();
  Hit hit;
  REQUIRE(brute->intersect(Ray{{2.0f, -10.0f, 0.0f}, {0.0f, 1.0f, 0.0f}}, hit));
  CHECK(scene.objects[view.objectIndex[hit.object]].id == 5);
  CHECK(hit.t == Approx(8.5f));

  // With the files back, the same project loads whole and without warnings.
  writeText(p.dir.path / "gone.obj", kTetrahedronObj);
  writeText(p.dir.path / "broken.obj", kTetrahedronObj);
  writeText(p.dir.path / "two.obj", kMeshesAC);
  const LoadedProject whole = loadProject(copy, {.missingMeshes = MissingMeshes::Placeholder});
  CHECK(whole.warnings.empty());
  for (const MeshResource& mesh : whole.scene.meshes) CHECK_FALSE(mesh.isMissing());
  CHECK(whole.scene.meshes[1].blas->mesh().triangleCount() == 4);
  CHECK(whole.scene.meshes[3].blas->mesh().triangleCount() == 1);
  CHECK_FALSE(whole.scene.meshes[1] == scene.meshes[1]);
  CHECK(whole.scene.meshes[1].path == scene.meshes[1].path);
  CHECK(loadProject(copy).meshes.size() == 5);
}
