// The bad-input matrix's edits: every float field of every
// SceneEdit kind, set to NaN, +inf and -inf in turn, each with the name of
// the field its refusal must carry. applyEdit's test (tests/io/
// test_bad_numbers.cpp) and the session's (tests/render/
// test_session_bad_input.cpp) share them. The visitor has no default case,
// so a new edit kind does not compile until it is listed here.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "scene/scene.h"
#include "scene/scene_edit.h"

namespace hgrid::test {

// The float fields of an edit, each with the name its refusal must carry.
struct FloatField {
  std::string name;
  float* value;
};

inline void addVec3(std::vector<FloatField>& out, const std::string& name, glm::vec3& v) {
  for (int i = 0; i < 3; ++i) out.push_back({name, &v[i]});
}
inline void addTransform(std::vector<FloatField>& out, Transform& t) {
  addVec3(out, "translation", t.translation);
  for (int i = 0; i < 4; ++i) out.push_back({"rotation", &t.rotation[i]});
  addVec3(out, "scale", t.scale);
}
inline void addMaterial(std::vector<FloatField>& out, Material& m) {
  addVec3(out, "baseColor", m.baseColor);
  out.push_back({"ambient", &m.ambient});
  out.push_back({"diffuse", &m.diffuse});
  out.push_back({"specular", &m.specular});
  out.push_back({"phongExponent", &m.phongExponent});
  out.push_back({"mirror", &m.mirror});
  addVec3(out, "emission", m.emission);
}

// Every float of the edit; none for the edits without one. No default case:
// a new SceneEdit kind does not compile until it is listed.
inline std::vector<FloatField> floatFields(SceneEdit& edit) {
  std::vector<FloatField> out;
  std::visit(Overloaded{
                 [&](edit::Add& e) {
                   addTransform(out, e.object.transform);
                   for (glm::vec3& v : e.object.vertices) addVec3(out, "vertex", v);
                 },
                 [&](edit::Move& e) { addVec3(out, "move", e.translation); },
                 [&](edit::Scale& e) { addVec3(out, "scale", e.scale); },
                 [&](edit::Rotate& e) {
                   for (int i = 0; i < 4; ++i) out.push_back({"rotation", &e.rotation[i]});
                 },
                 [&](edit::SetMaterial& e) { addMaterial(out, e.material); },
                 [&](edit::SetCamera& e) {
                   addVec3(out, "camera 'from'", e.camera.from);
                   addVec3(out, "camera 'at'", e.camera.at);
                   addVec3(out, "camera 'up'", e.camera.up);
                   out.push_back({"field of view", &e.camera.fovDegrees});
                 },
                 [&](edit::SwitchAccel& e) { out.push_back({"rebuildThreshold", &e.settings.rebuildThreshold}); },
                 [](edit::Delete&) {}, [](edit::Rename&) {}, [](edit::AssignMaterial&) {}, [](edit::AddMesh&) {},
                 [](edit::RemoveLastMesh&) {},
             },
             edit);
  return out;
}

// One valid edit of each kind that has floats, for test::mixedScene() (objects[0]
// a triangle, objects[2] a sphere, two materials at least): a
// triangle added (its vertices count), a sphere moved, scaled and rotated.
inline std::vector<SceneEdit> validFloatEdits(const Scene& scene) {
  const SceneObjectId sphere = scene.objects[2].id;
  SceneObject triangle = scene.objects[0];
  triangle.id = scene.nextId;
  return {edit::Add{triangle},
          edit::Move{sphere, {0.5f, 0.0f, 1.0f}},
          edit::Scale{sphere, glm::vec3(0.8f)},
          edit::Rotate{sphere, glm::angleAxis(0.3f, glm::vec3(0, 0, 1))},
          edit::SetMaterial{1, scene.materials[1]},
          edit::SetCamera{scene.camera},
          edit::SwitchAccel{scene.settings.accel, scene.settings.accelSettings}};
}

// Every float field of every kind set to NaN, +inf and -inf in turn.
inline std::vector<std::pair<SceneEdit, std::string>> nonFiniteEdits(const Scene& scene) {
  std::vector<std::pair<SceneEdit, std::string>> out;
  for (const SceneEdit& valid : validFloatEdits(scene)) {
    SceneEdit probe = valid;
    const std::size_t fields = floatFields(probe).size();
    for (std::size_t i = 0; i < fields; ++i)
      for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                        -std::numeric_limits<float>::infinity()}) {
        SceneEdit e = valid;
        FloatField field = floatFields(e)[i];
        *field.value = bad;
        out.emplace_back(std::move(e), field.name);
      }
  }
  return out;
}

}  // namespace hgrid::test
