// The scene model (design.md, "scene/"): plain data with stable object ids,
// and only what a scene needs. Objects are spheres, triangles and mesh
// instances, each with a name, a transform (translate + rotate + scale;
// spheres scale uniformly) and a material; lights are points and
// parallelograms (area lights, for soft shadows); one pinhole camera; the
// acceleration settings; and motion paths for the animated and expanding
// scenes of the paper's section 5. The engine's geometry (accel/) is derived
// from it by buildGeometry() (scene_shapes.h); edits go through applyEdit()
// (scene_edit.h), which checks their values (scene_checks.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "accel/accel_settings.h"
#include "accel/bvh/mesh_blas_ptr.h"
#include "geometry/shape_kind.h"

namespace hgrid {

using SceneObjectId = std::uint32_t;  // stable for the life of a scene, saved in projects

struct Transform {
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // w, x, y, z
  glm::vec3 scale{1.0f};                       // a sphere uses scale.x as its radius factor

  glm::mat4 matrix() const;  // translate * rotate * scale

  bool operator==(const Transform&) const = default;
};

// Whitted-style material: the SPD parameters (colour, ka, kd, ks, Phong).
struct Material {
  std::string name = "default";
  glm::vec3 baseColor{0.8f};
  float ambient = 0.0f;         // ka: fraction of baseColor lit by the ambient term
  float diffuse = 0.8f;         // kd
  float specular = 0.0f;        // Phong highlight strength
  float phongExponent = 32.0f;  // Phong highlight exponent
  float mirror = 0.0f;          // reflectance of the mirror ray (SPD ks)
  glm::vec3 emission{0.0f};     // radiance emitted (area light surfaces)

  bool operator==(const Material&) const = default;
};

// A mesh asset shared by any number of instances. `path` is where it came
// from (saved relative to the project file); empty for generated meshes.
struct MeshResource {
  std::string name;
  std::string path;
  MeshBlasPtr blas;
  // Why the file at `path` could not be read (naming it), or empty. A missing
  // mesh's blas is the placeholder box of scene/mesh_placeholder.h, never
  // the file's geometry: the project keeps only its name and path.
  std::string missing;

  bool isMissing() const { return !missing.empty(); }
  bool operator==(const MeshResource&) const = default;  // the blas by pointer: the same asset
};

struct SceneObject {
  SceneObjectId id = 0;
  std::string name;
  ShapeKind kind = ShapeKind::Sphere;
  Transform transform;
  std::uint32_t material = 0;  // index into Scene::materials
  // Sphere: radius 1 at the local origin. Triangle: these local vertices.
  // Mesh: the mesh index into Scene::meshes.
  glm::vec3 vertices[3]{};
  std::uint32_t mesh = 0;

  bool operator==(const SceneObject&) const = default;
};

struct PointLight {
  glm::vec3 position{0.0f};
  glm::vec3 intensity{1.0f};  // radiant intensity: irradiance = intensity * cos / r^2
  // false: irradiance = intensity * cos, no distance falloff. The SPD scenes
  // (sphereflake) define their lights that way, as NFF renderers shade them.
  bool falloff = true;

  bool operator==(const PointLight&) const = default;
};

// A parallelogram light: corner + s*edgeU + t*edgeV for s, t in [0, 1],
// emitting `radiance` from the side edgeU x edgeV points to.
struct AreaLight {
  glm::vec3 corner{0.0f};
  glm::vec3 edgeU{1.0f, 0.0f, 0.0f};
  glm::vec3 edgeV{0.0f, 1.0f, 0.0f};
  glm::vec3 radiance{1.0f};

  bool operator==(const AreaLight&) const = default;
};

struct Camera {
  glm::vec3 from{0.0f, -5.0f, 0.0f};
  glm::vec3 at{0.0f};
  glm::vec3 up{0.0f, 0.0f, 1.0f};
  float fovDegrees = 45.0f;  // vertical

  bool operator==(const Camera&) const = default;
};

struct SceneSettings {
  AccelKind accel = AccelKind::HierarchicalGrid;
  AccelSettings accelSettings;  // resolution, levels, branching, rebuild threshold

  bool operator==(const SceneSettings&) const = default;
};

// Where an animated object is at time t (seconds):
// base + velocity * t + amplitude * sin(2 pi frequency t + phase), per axis.
struct MotionPath {
  SceneObjectId object = 0;
  glm::vec3 base{0.0f};
  glm::vec3 velocity{0.0f};
  glm::vec3 amplitude{0.0f};
  float frequency = 0.0f;
  float phase = 0.0f;

  glm::vec3 positionAt(float t) const;

  bool operator==(const MotionPath&) const = default;
};

struct Scene {
  std::string name;
  std::vector<Material> materials{Material{}};
  std::vector<MeshResource> meshes;
  std::vector<SceneObject> objects;
  std::vector<PointLight> pointLights;
  std::vector<AreaLight> areaLights;
  Camera camera;
  glm::vec3 background{0.0f};
  SceneSettings settings;
  std::vector<MotionPath> motions;
  SceneObjectId nextId = 0;  // the id the next added object gets

  // Appends with a fresh id; returns the id.
  SceneObjectId add(SceneObject object);
  const SceneObject* find(SceneObjectId id) const;

  bool operator==(const Scene&) const = default;
};

}  // namespace hgrid
