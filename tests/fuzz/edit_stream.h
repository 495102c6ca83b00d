// The decoder of fuzz_edits: bytes become a stream of scene edits
// (scene/scene_edit.h) aimed at the objects of a scene, with the values that
// break code drawn often: NaN, infinities, denormals, zeros of both signs,
// values near the float range and tiny ones, beside ordinary small numbers.
// Each step reads an opcode byte, then the edit's own bytes; bytes past the
// end read as 0, so every input decodes to some stream (a mutation of any
// byte is still a stream, which keeps libFuzzer's search short). Ids are
// mostly those of live objects (so most edits land), sometimes an id that is
// not there or in use. The edit's meaning is applyEdit's; this file only
// chooses the values.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "scene/scene.h"
#include "scene/scene_checks.h"
#include "scene/scene_edit.h"

namespace hgrid::fuzz {

class ByteSource {
 public:
  ByteSource(const std::uint8_t* data, std::size_t size) : m_data(data), m_size(size) {}

  bool empty() const { return m_at >= m_size; }
  std::uint8_t byte() { return m_at < m_size ? m_data[m_at++] : 0; }

  // 3 in 8: a value that breaks code; else a small number in [-8, 8) on a
  // grid of 1/16, or (rarely) any float bit pattern.
  float value() {
    constexpr float kSpecial[] = {std::numeric_limits<float>::quiet_NaN(),
                                  std::numeric_limits<float>::infinity(),
                                  -std::numeric_limits<float>::infinity(),
                                  std::numeric_limits<float>::denorm_min(),
                                  -std::numeric_limits<float>::denorm_min(),
                                  0.0f,
                                  -0.0f,
                                  std::numeric_limits<float>::max(),
                                  -1e30f,
                                  1e20f,
                                  1e-30f,
                                  1e-38f};
    const std::uint8_t b = byte();
    if (b < 96) return kSpecial[b % std::size(kSpecial)];
    if (b < 104) {
      std::uint32_t bits = 0;
      for (int i = 0; i < 4; ++i) bits = bits << 8 | byte();
      return std::bit_cast<float>(bits);
    }
    return float(std::int8_t(byte())) / 16.0f;
  }
  glm::vec3 vec3() {
    const float x = value(), y = value();
    return {x, y, value()};
  }

 private:
  const std::uint8_t* m_data;
  std::size_t m_size;
  std::size_t m_at = 0;
};

// What a step decoded: an edit, or a request to flush and check the structures.
struct Step {
  std::optional<SceneEdit> edit;  // none: flush and check now
};

class EditStream {
 public:
  // `mesh`: the asset AddMesh appends (generated, no file).
  EditStream(ByteSource& bytes, MeshBlasPtr mesh) : m_bytes(bytes), m_mesh(std::move(mesh)) {}

  // The next step for `scene` as it is now (ids and counts are read from it).
  Step next(const Scene& scene) {
    switch (m_bytes.byte() % 14) {
      case 0: return {add(scene, ShapeKind::Sphere)};
      case 1: return {add(scene, ShapeKind::Triangle)};
      case 2: return {add(scene, ShapeKind::Mesh)};
      case 3: return {edit::Move{id(scene), m_bytes.vec3()}};
      case 4: return {edit::Scale{id(scene), scale()}};
      case 5: return {edit::Rotate{id(scene), rotation()}};
      case 6: return {remove(scene)};
      case 7: return {edit::SetMaterial{index(scene.materials.size()), material()}};
      case 8: return {edit::AssignMaterial{id(scene), index(scene.materials.size())}};
      case 9: return {edit::Rename{id(scene), "renamed " + std::to_string(m_bytes.byte())}};
      case 10: return {camera()};
      case 11: return {switchAccel()};
      case 12: return {m_bytes.byte() % 2 ? SceneEdit(edit::AddMesh{{"fuzz mesh", "", m_mesh, ""}})
                                          : SceneEdit(edit::RemoveLastMesh{})};
      default: return {std::nullopt};
    }
  }

 private:
  // Mostly a live object's id; 1 in 8 an id that is not there.
  SceneObjectId id(const Scene& scene) {
    const std::uint8_t b = m_bytes.byte();
    if (scene.objects.empty() || b % 8 == 7) return scene.nextId + b;
    return scene.objects[b % scene.objects.size()].id;
  }
  // An index in [0, count + 1]: the ones past the end are refused (or append, for SetMaterial).
  std::uint32_t index(std::size_t count) { return std::uint32_t(m_bytes.byte() % (count + 2)); }

  glm::vec3 scale() {
    const std::uint8_t b = m_bytes.byte();
    if (b % 4 == 0) return glm::vec3(m_bytes.value());  // uniform, as a sphere's
    return m_bytes.vec3();
  }
  // Mostly unit (normalised from the values, which may still make it NaN); 1 in 4 as drawn.
  glm::quat rotation() {
    const bool normalise = m_bytes.byte() % 4 != 0;
    const float w = m_bytes.value(), x = m_bytes.value(), y = m_bytes.value(), z = m_bytes.value();
    const glm::quat q(w, x, y, z);
    return normalise ? glm::normalize(q) : q;
  }

  SceneEdit add(const Scene& scene, ShapeKind kind) {
    edit::Add add;
    SceneObject& o = add.object;
    const std::uint8_t b = m_bytes.byte();
    o.id = b % 8 == 7 && !scene.objects.empty() ? scene.objects[b % scene.objects.size()].id  // in use
           : b % 8 == 6                        ? scene.nextId + b                              // a gap
                                               : scene.nextId;
    o.name = "fuzz " + std::to_string(o.id);
    o.kind = kind;
    o.transform.translation = m_bytes.vec3();
    if (m_bytes.byte() % 2) o.transform.scale = scale();
    if (m_bytes.byte() % 2) o.transform.rotation = rotation();
    o.material = index(scene.materials.size());
    if (kind == ShapeKind::Triangle)
      for (glm::vec3& v : o.vertices) v = m_bytes.vec3();
    if (kind == ShapeKind::Mesh) o.mesh = index(scene.meshes.size());
    if (const std::uint8_t at = m_bytes.byte(); at % 2) add.position = std::size_t(at / 2) % (scene.objects.size() + 2);
    return add;
  }

  SceneEdit remove(const Scene& scene) {
    edit::Delete d{id(scene), std::nullopt};
    if (const std::uint8_t b = m_bytes.byte(); b % 4 == 0) d.nextId = SceneObjectId(b / 4);
    return d;
  }

  Material material() {
    Material m;
    m.name = "fuzz material";
    m.baseColor = m_bytes.vec3();
    m.ambient = m_bytes.value();
    m.diffuse = m_bytes.value();
    m.specular = m_bytes.value();
    m.phongExponent = m_bytes.value();
    m.mirror = m_bytes.value();
    m.emission = m_bytes.vec3();
    return m;
  }

  SceneEdit camera() {
    Camera c;
    c.from = m_bytes.vec3();
    c.at = m_bytes.vec3();
    c.up = m_bytes.vec3();
    c.fovDegrees = m_bytes.value();
    return edit::SetCamera{c};
  }

  // The structure kind is each world's own (fuzz_edits.cpp sets it); only
  // the settings are drawn. Resolutions stay small (a valid huge one is an
  // allocation, not a bug); -1 and a few over the limit are refused.
  SceneEdit switchAccel() {
    AccelSettings s;
    const std::uint8_t r = m_bytes.byte();
    s.resolution = r < 240 ? int(r % 33) : r < 248 ? -int(r % 4) - 1 : kMaxAccelResolution + int(r % 8);
    s.levels = int(m_bytes.byte() % 8) - 1;
    s.branching = int(m_bytes.byte() % 5);
    s.cellsPerAxis = int(m_bytes.byte() % 6);
    s.rebuildThreshold = m_bytes.value();
    s.skipEmptySpace = m_bytes.byte() % 2;
    s.bricks = m_bytes.byte() % 2;
    return edit::SwitchAccel{AccelKind::HierarchicalGrid, s};
  }

  ByteSource& m_bytes;
  MeshBlasPtr m_mesh;
};

}  // namespace hgrid::fuzz
