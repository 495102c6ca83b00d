#include <catch2/catch.hpp>

#include <cstdint>
#include <fstream>
#include <cstddef>
#include <iterator>
#include <span>
#include <string>
#include <tuple>

#include "io/import_worker.h"
#include "io/mesh_import.h"
#include "io/scene_import.h"
#include "scene/scene_shapes.h"
#include "temp_file.h"
#include "test_data.h"

using namespace hgrid;

namespace {

using test::TempFile;

std::string readBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::size_t instancedTriangles(const ImportedScene& s) {
  std::size_t n = 0;
  for (const SceneObject& o : s.objects) n += s.meshes[o.mesh].blas->mesh().triangleCount();
  return n;
}

const SceneObject* findObject(const ImportedScene& s, const std::string& name) {
  for (const SceneObject& o : s.objects)
    if (o.name == name) return &o;
  return nullptr;
}

// An import that must fail with an ImportError whose message names the file.
void requireImportError(const std::filesystem::path& file) {
  CHECK_THROWS_AS(importScene(file), ImportError);
  CHECK_THROWS_WITH(importScene(file), Catch::Contains(file.string()));
}

}  // namespace

TEST_CASE("importScene keeps SOURCES.md's triangle counts as instances", "[io][import][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  const std::pair<const char*, std::size_t> expected[] = {
      {"stanford-bunny.obj", 69451},           {"stanford-bunny-binary.ply", 69451},
      {"bunny-decimated.off", 6966},           {"teapot.obj", 6320},
      {"suzanne.obj", 968},                    {"spider-binary.stl", 1368},
      {"BoxTextured.glb", 12},                 {"BoxTextured-glTF/BoxTextured.gltf", 12},
      {"CornellBox/CornellBox-Original.obj", 36}, {"CornellBox/CornellBox-Mirror.obj", 36},
      {"cornell_box_embree/cornell_box.obj", 36},
  };
  for (const auto& [file, triangles] : expected) {
    INFO(file);
    const ImportedScene s = importScene(dir / file);
    CHECK(instancedTriangles(s) == triangles);
    CHECK_FALSE(s.objects.empty());
    CHECK(s.metresPerUnit == 1.0f);
    // Every mesh carries unit normals, from the file or computed.
    for (const MeshResource& m : s.meshes) CHECK(m.blas->mesh().normals.size() == m.blas->mesh().positions.size());
  }
}

TEST_CASE("The Cornell box keeps its named groups and the light's Ke as emission", "[io][import][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  const ImportedScene s = importScene(dir / "CornellBox/CornellBox-Original.obj");
  // The file has 8 `g` groups, but it switches material (usemtl shortBox)
  // inside `g leftWall` and puts the tall box's faces under `g shortBox`,
  // leaving `g tallBox` empty. Assimp 5.2 keeps one mesh per group and
  // ignores the in-group switch, so 7 objects come out, named after the
  // groups that have faces (a known limitation, see the import report).
  CHECK(s.objects.size() == 7);
  for (const char* name : {"floor", "ceiling", "backWall", "rightWall", "leftWall", "shortBox", "light"}) {
    INFO(name);
    CHECK(findObject(s, name) != nullptr);
  }
  const SceneObject* light = findObject(s, "light");
  REQUIRE(light);
  CHECK(s.materials.at(light->material).emission == glm::vec3(17.0f, 12.0f, 4.0f));
  // The floor's Kd becomes its base colour; it does not glow.
  const Material& floor = s.materials.at(findObject(s, "floor")->material);
  CHECK(floor.emission == glm::vec3(0.0f));
  CHECK(floor.baseColor.x == Approx(0.725f));
}

TEST_CASE("The glTF box keeps its parent node's rotation as an instance transform", "[io][import][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  for (const char* file : {"BoxTextured.glb", "BoxTextured-glTF/BoxTextured.gltf"}) {
    INFO(file);
    const ImportedScene s = importScene(dir / file);
    REQUIRE(s.objects.size() == 1);
    // The parent matrix turns Y-up into Z-up: a quarter turn about X.
    const glm::quat q = s.objects[0].transform.rotation;
    CHECK(std::fabs(q.w) == Approx(std::sqrt(0.5f)).margin(1e-5));
    CHECK(std::fabs(q.x) == Approx(std::sqrt(0.5f)).margin(1e-5));
    CHECK(s.objects[0].transform.scale == glm::vec3(1.0f));
    // World bounds as SOURCES.md: [-0.5, 0.5]^3.
    const Aabb b = flattenImport(s).bounds();
    for (int a = 0; a < 3; ++a) {
      CHECK(b.lo[a] == Approx(-0.5f).margin(1e-6));
      CHECK(b.hi[a] == Approx(0.5f).margin(1e-6));
    }
  }
}

TEST_CASE("appendImport shifts indices and keeps names unique", "[io][import][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  const ImportedScene box = importScene(dir / "CornellBox/CornellBox-Original.obj");
  Scene scene;
  appendImport(scene, box);
  const std::vector<SceneObjectId> second = appendImport(scene, box);
  CHECK(second.size() == box.objects.size());
  CHECK(scene.objects.size() == 2 * box.objects.size());
  CHECK(scene.meshes.size() == 2 * box.meshes.size());
  CHECK(scene.find(second.back())->name == "light 2");
  const SceneObject& light2 = *scene.find(second.back());
  CHECK(scene.materials.at(light2.material).emission == glm::vec3(17.0f, 12.0f, 4.0f));
  CHECK(buildGeometry(scene).geometry.triangleCount() == 72);
}

TEST_CASE("Progress rises to 1, and a false from the callback cancels", "[io][import][data]") {
  HGRID_REQUIRE_DATA_DIR(dir);
  const std::filesystem::path bunny = dir / "stanford-bunny.obj";
  std::vector<float> seen;
  importScene(bunny, {[&](float f) { return seen.push_back(f), true; }});
  REQUIRE_FALSE(seen.empty());
  CHECK(std::is_sorted(seen.begin(), seen.end()));
  CHECK(seen.back() == 1.0f);

  SECTION("at the first call, while Assimp reads") {
    CHECK_THROWS_AS(importScene(bunny, {[](float) { return false; }}), ImportCancelled);
  }
  SECTION("while the meshes are built") {
    CHECK_THROWS_AS(importScene(bunny, {[](float f) { return f < 0.9f; }}), ImportCancelled);
  }
  SECTION("a cancel is not an ImportError") {
    CHECK_THROWS_WITH(importScene(bunny, {[](float) { return false; }}), Catch::Contains("cancelled"));
  }
}

TEST_CASE("Bad mesh files are ImportErrors naming the file", "[io][import][input]") {
  SECTION("a missing file") {
    const TempFile missing("hgrid-no-such-scene.glb");  // never written
    requireImportError(missing.path);
    CHECK_THROWS_WITH(importScene(missing.path), Catch::Contains("no such file"));
  }
  SECTION("NaN coordinates in an OBJ") {
    TempFile tmp("hgrid-nan.obj");
    std::ofstream(tmp.path) << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
    requireImportError(tmp.path);
  }
  SECTION("an OBJ cut off in the middle of its faces") {
    TempFile tmp("hgrid-cut.obj");
    std::ofstream(tmp.path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 9";
    requireImportError(tmp.path);
  }
  SECTION("real files truncated or with broken GLB chunks") {
    HGRID_REQUIRE_DATA_DIR(dir);
    {
      TempFile tmp("hgrid-truncated-teapot.obj");
      const std::string bytes = readBytes(dir / "teapot.obj");
      std::ofstream(tmp.path, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
      requireImportError(tmp.path);
    }
    const std::string glb = readBytes(dir / "BoxTextured.glb");
    REQUIRE(glb.size() > 28);
    // GLB: 12-byte header, then chunks of (length, type, data); the JSON
    // chunk's length is at byte 12 and the next chunk's type follows it.
    // The length is set past the end of the file, not to 2^31 - 1: Assimp
    // allocates and clears whatever length a chunk claims (2 GiB took a
    // minute and 2 GiB of memory, for the same refusal).
    const auto pastTheEnd = std::uint32_t(glb.size());
    std::string length(4, '\0');
    for (int b = 0; b < 4; ++b) length[std::size_t(b)] = char((pastTheEnd >> (8 * b)) & 0xff);
    for (const auto& [label, offset, bytes] : {std::tuple{"JSON chunk length", 12, length},
                                               std::tuple{"JSON chunk type", 16, std::string("\xff\xff\xff\x7f")}}) {
      INFO(label);
      std::string broken = glb;
      broken.replace(std::size_t(offset), 4, bytes);
      TempFile tmp(std::string("hgrid-broken-") + std::to_string(offset) + ".glb");
      std::ofstream(tmp.path, std::ios::binary) << broken;
      requireImportError(tmp.path);
    }
  }
}

namespace {
// A one-triangle ASCII FBX (7.4) whose GlobalSettings give UnitScaleFactor,
// the centimetres per file unit. Written here: no FBX ships in the data.
std::string oneTriangleFbx(const std::string& unitScaleFactor) {
  return "; FBX 7.4.0 project file\n"
         "FBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n"
         "GlobalSettings:  {\n\tVersion: 1000\n\tProperties70:  {\n"
         "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\"," + unitScaleFactor + "\n\t}\n}\n"
         "Objects:  {\n"
         "\tGeometry: 1000, \"Geometry::tri\", \"Mesh\" {\n"
         "\t\tVertices: *9 {\n\t\t\ta: 0,0,0,1,0,0,0,1,0\n\t\t}\n"
         "\t\tPolygonVertexIndex: *3 {\n\t\t\ta: 0,1,-3\n\t\t}\n"
         "\t\tGeometryVersion: 124\n\t}\n"
         "\tModel: 2000, \"Model::tri\", \"Mesh\" {\n\t\tVersion: 232\n\t}\n"
         "}\n"
         "Connections:  {\n\tC: \"OO\",2000,0\n\tC: \"OO\",1000,2000\n}\n";
}
}  // namespace

TEST_CASE("FBX units: UnitScaleFactor (cm per unit) becomes metres", "[io][import]") {
  TempFile tmp("hgrid-units.fbx");
  // Inches (2.54 cm), centimetres (1) and metres (100) per file unit.
  for (const auto& [factor, metres] : {std::pair{"2.54", 0.0254f}, std::pair{"1", 0.01f}, std::pair{"100", 1.0f}}) {
    INFO("UnitScaleFactor " << factor);
    std::ofstream(tmp.path) << oneTriangleFbx(factor);
    const ImportedScene imported = importScene(tmp.path);
    CHECK(imported.metresPerUnit == Approx(metres));
    // The unit edge of the file is `metres` long in the scene.
    const Aabb b = flattenImport(imported).bounds();
    CHECK(b.hi.x - b.lo.x == Approx(metres).epsilon(1e-5));
    CHECK(b.hi.y - b.lo.y == Approx(metres).epsilon(1e-5));
  }
}

namespace {
std::span<const std::byte> asBytes(const std::string& text) { return std::as_bytes(std::span(text)); }
}  // namespace

TEST_CASE("Import from memory reads the bytes a file would give, in the format of its extension", "[io][import]") {
  // Two named OBJ groups (a quad and a triangle) and an ASCII PLY triangle,
  // written here with the coordinates the import must give back.
  const std::string obj = "o quad\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n"
                          "o tri\nv 0 0 3\nv 1 0 3\nv 0 1 3\nf 5 6 7\n";
  TempFile file("hgrid-memory-import.obj");
  std::ofstream(file.path, std::ios::binary) << obj;
  const ImportedScene fromFile = importScene(file.path);
  const ImportedScene fromMemory = importSceneFromMemory(asBytes(obj), "in-memory.obj");
  CHECK(fromMemory.name == "in-memory.obj");
  CHECK(fromMemory.path == "in-memory.obj");
  REQUIRE(fromMemory.objects.size() == 2);
  REQUIRE(fromMemory.objects.size() == fromFile.objects.size());
  for (std::size_t i = 0; i < fromMemory.objects.size(); ++i) {
    CHECK(fromMemory.objects[i].name == fromFile.objects[i].name);
    CHECK(fromMemory.meshes[fromMemory.objects[i].mesh].blas->mesh().positions ==
          fromFile.meshes[fromFile.objects[i].mesh].blas->mesh().positions);
  }
  CHECK(findObject(fromMemory, "quad") != nullptr);
  CHECK(findObject(fromMemory, "tri") != nullptr);
  const MeshAsset flat = importMeshFromMemory(asBytes(obj), "in-memory.obj");
  CHECK(flat.triangleCount() == 3);  // the quad triangulated, and the triangle
  CHECK(flat.bounds().lo == glm::vec3(0.0f));
  CHECK(flat.bounds().hi == glm::vec3(2.0f, 1.0f, 3.0f));

  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                          "0 0 0\n4 0 0\n0 5 0\n3 0 1 2\n";
  const MeshAsset plyMesh = importMeshFromMemory(asBytes(ply), "tri.PLY");
  CHECK(plyMesh.triangleCount() == 1);
  CHECK(plyMesh.bounds().hi == glm::vec3(4.0f, 5.0f, 0.0f));
}

TEST_CASE("Bad bytes in memory are ImportErrors naming the file", "[io][import][input]") {
  const auto requireError = [](const std::string& bytes, const std::string& name) {
    INFO(name);
    CHECK_THROWS_AS(importSceneFromMemory(asBytes(bytes), name), ImportError);
    CHECK_THROWS_WITH(importSceneFromMemory(asBytes(bytes), name), Catch::StartsWith(name + ": "));
  };
  requireError("", "empty.obj");
  requireError("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj");
  requireError("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 9", "cut.obj");
  requireError("solid nothing\nendsolid nothing\n", "no-triangles.stl");
  requireError("\x01\x02 not a mesh at all", "garbage.off");
}
