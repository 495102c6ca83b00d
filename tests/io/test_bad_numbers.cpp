// The bad-input matrix, NaN and infinity: in every number of a
// project and in every float field of every scene edit. The project cases
// are generated from a valid project the writer wrote (so every field it
// writes is there) by walking its JSON and replacing each number in turn:
// a new field is covered without editing this file. JSON has no NaN or
// infinity literal, so the loader sees them as what a file can hold: a
// number past the double range (1e999, -1e999), one past the float range
// (1e300) and null (what nlohmann writes for a NaN). Each is a ProjectError
// naming the file and the JSON path of the number. The other way, a scene
// holding a NaN is refused on save with the path, the old file kept. The
// edit cases walk each SceneEdit kind's floats (a visitor without a default,
// so a new kind does not compile until it is listed here) through applyEdit,
// which must refuse each naming the edit and leave the scene as it was.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/project_file.h"
#include "render/render_fixtures.h"
#include "scene/scene_edit.h"
#include "scene/non_finite_edits.h"
#include "temp_file.h"

namespace hgrid {
namespace {

namespace fs = std::filesystem;
using test::readText;
using test::TempDir;
using test::writeText;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A project with every section the format has: two materials, a mesh file
// and an instance of it, a sphere and a triangle, both kinds of light, a
// motion path, the camera, the background and the structure's settings.
struct RichProject {
  TempDir dir{"bad-numbers"};
  fs::path file = dir.path / "rich.hgrid";
  Scene scene;

  RichProject() {
    writeText(dir.path / "tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    writeText(file, R"({"format": "hgrid-project", "version": 1, "name": "rich",
      "settings": {"accel": "hgrid", "resolution": 16, "levels": 3, "branching": 2, "cellsPerAxis": 3,
                   "rebuildThreshold": 2.5},
      "camera": {"from": [0, -6, 2], "at": [0, 0, 0.5], "up": [0, 0, 1], "fov": 45},
      "background": [0.1, 0.2, 0.3],
      "materials": [{"name": "grey"},
                    {"name": "shiny", "baseColor": [1, 0.5, 0.25], "ambient": 0.1, "diffuse": 0.7,
                     "specular": 0.3, "phongExponent": 20, "mirror": 0.2, "emission": [0.5, 0.5, 0.5]}],
      "meshes": [{"name": "tetra", "path": "tetra.obj"}],
      "objects": [{"id": 0, "kind": "sphere", "material": 1,
                   "transform": {"translation": [1, 2, 3], "rotation": [0.6, 0.8, 0, 0], "scale": [2, 2, 2]}},
                  {"id": 2, "kind": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]},
                  {"id": 5, "kind": "mesh", "mesh": 0, "transform": {"scale": [1, 2, 3]}}],
      "nextId": 7,
      "pointLights": [{"position": [4, -3, 5], "intensity": [30, 30, 30], "falloff": true}],
      "areaLights": [{"corner": [-1, -2, 4], "edgeU": [1, 0, 0], "edgeV": [0, -1, 0], "radiance": [4, 4, 4]}],
      "motions": [{"object": 0, "base": [1, 2, 3], "velocity": [0.5, 0, 0], "amplitude": [0, 0, 1],
                   "frequency": 0.25, "phase": 1.5}]})");
    scene = loadProject(file);
    saveProject(scene, file);  // in the writer's own form: every field it writes
  }
};

// The JSON pointer of every number in the document.
void collectNumbers(const nlohmann::json& value, const std::string& path, std::vector<std::string>& out) {
  if (value.is_number()) out.push_back(path);
  if (value.is_object())
    for (const auto& [key, member] : value.items()) collectNumbers(member, path + "/" + key, out);
  if (value.is_array())
    for (std::size_t i = 0; i < value.size(); ++i) collectNumbers(value[i], path + "/" + std::to_string(i), out);
}

// The document's text with the number at `pointer` written as `literal`.
std::string withNumberAs(const nlohmann::json& document, const std::string& pointer, const std::string& literal) {
  constexpr const char* kMarker = "@@the-bad-number@@";
  nlohmann::json copy = document;
  copy[nlohmann::json::json_pointer(pointer)] = kMarker;
  std::string text = copy.dump(2);
  const std::string quoted = std::string("\"") + kMarker + "\"";
  text.replace(text.find(quoted), quoted.size(), literal);
  return text;
}

}  // namespace

TEST_CASE("bad numbers: every number of a project as 1e999, -1e999, 1e300 or null is refused with its path",
          "[io][project][input][matrix]") {
  const RichProject project;
  const nlohmann::json document = nlohmann::json::parse(readText(project.file));
  std::vector<std::string> pointers;
  collectNumbers(document, "", pointers);
  REQUIRE(pointers.size() > 60);  // the walk found the fields
  // 1e999 and -1e999: what a non-finite number is in JSON (past the double
  // range); 1e300: a finite double past the float range; null: a NaN as written.
  for (const char* literal : {"1e999", "-1e999", "1e300", "null"}) {
    for (const std::string& pointer : pointers) {
      const std::string text = withNumberAs(document, pointer, literal);
      INFO(pointer << " = " << literal);
      CHECK_THROWS_WITH(parseProject(text, project.file),
                        Catch::StartsWith(project.file.string() + ": " + pointer + ": "));
    }
  }
  // The valid project itself loads, and saves back as the same bytes.
  CHECK(serializeProject(parseProject(readText(project.file), project.file), project.file) == readText(project.file));
}

TEST_CASE("bad numbers: a scene holding a NaN or an infinity is refused on save, naming the field, the old file kept",
          "[io][project][input][matrix]") {
  const RichProject project;
  const std::string before = readText(project.file);
  struct Case {
    const char* pointer;
    std::function<void(Scene&, float)> set;
  };
  const std::vector<Case> cases{
      {"/settings/rebuildThreshold", [](Scene& s, float v) { s.settings.accelSettings.rebuildThreshold = v; }},
      {"/camera/from/1", [](Scene& s, float v) { s.camera.from.y = v; }},
      {"/camera/fov", [](Scene& s, float v) { s.camera.fovDegrees = v; }},
      {"/background/2", [](Scene& s, float v) { s.background.z = v; }},
      {"/materials/1/diffuse", [](Scene& s, float v) { s.materials[1].diffuse = v; }},
      {"/materials/1/emission/0", [](Scene& s, float v) { s.materials[1].emission.x = v; }},
      {"/objects/0/transform/translation/0", [](Scene& s, float v) { s.objects[0].transform.translation.x = v; }},
      {"/objects/0/transform/rotation/0", [](Scene& s, float v) { s.objects[0].transform.rotation.w = v; }},
      {"/objects/2/transform/scale/2", [](Scene& s, float v) { s.objects[2].transform.scale.z = v; }},
      {"/objects/1/vertices/2/1", [](Scene& s, float v) { s.objects[1].vertices[2].y = v; }},
      {"/pointLights/0/intensity/1", [](Scene& s, float v) { s.pointLights[0].intensity.y = v; }},
      {"/areaLights/0/edgeV/1", [](Scene& s, float v) { s.areaLights[0].edgeV.y = v; }},
      {"/motions/0/phase", [](Scene& s, float v) { s.motions[0].phase = v; }},
  };
  for (const Case& c : cases) {
    for (float bad : {kNaN, kInf, -kInf}) {
      INFO(c.pointer << " = " << bad);
      Scene scene = project.scene;
      c.set(scene, bad);
      CHECK_THROWS_WITH(saveProject(scene, project.file),
                        Catch::StartsWith(project.file.string() + ": cannot save: " + std::string(c.pointer) + ": "));
      CHECK(readText(project.file) == before);
    }
  }
  for (const auto& entry : fs::directory_iterator(project.dir.path))  // no temporary left behind
    CHECK((entry.path().filename() == "rich.hgrid" || entry.path().filename() == "tetra.obj"));
}

TEST_CASE("bad numbers: NaN and infinity in every float of every edit kind are refused by applyEdit",
          "[scene][edit][input][matrix]") {
  const Scene start = test::mixedScene();
  for (const SceneEdit& valid : test::validFloatEdits(start)) {  // the base edits are good ones
    Scene scene = start;
    INFO(editName(valid));
    CHECK(applyEdit(scene, valid).applied());
  }
  const auto edits = test::nonFiniteEdits(start);
  CHECK(edits.size() == 3 * (19 + 3 + 3 + 4 + 11 + 10 + 1));
  for (const auto& [e, field] : edits) {
    INFO(editName(e) << ", field " << field);
    Scene scene = start;
    const EditResult result = applyEdit(scene, e);
    CHECK(result.status == EditResult::Status::Refused);
    CHECK_THAT(result.reason, Catch::Contains(field));
    CHECK(scene == start);
  }
}

}  // namespace hgrid
