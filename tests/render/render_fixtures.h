// Small scenes for the renderer tests, built in code (no stored images): a
// mixed scene of spheres, triangles and a mesh instance under a point light
// and an area light with a mirror sphere, the structure that renders them,
// and random streams of scene edits as the studio's document makes them.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "accel/accelerator.h"
#include "render/progressive_renderer.h"
#include "scene/scene.h"
#include "scene/scene_edit.h"
#include "scene/scene_shapes.h"

namespace hgrid::test {

// Ground quad, three spheres (one a mirror), a tilted triangle, a UV-sphere
// mesh instance (rotated and scaled), one point light and one area light.
Scene mixedScene();

// A sphere object with a given id (the session tests post them as adds).
SceneObject sphereObject(SceneObjectId id, glm::vec3 centre, float radius, std::uint32_t material = 0);

// A scene, its geometry and a built structure over it, kept together
// because the tracer holds references to all three.
struct PreparedScene {
  Scene scene;
  SceneGeometryView view;
  std::unique_ptr<Accelerator> accel;

  PreparedScene(Scene s, AccelKind kind);
  Image render(const RenderOptions& options) const { return hgrid::render(scene, view, *accel, options); }
};

// Where two scenes differ first ("objects[3].transform", "camera", ...);
// empty when they are equal. For the messages of whole-scene comparisons.
std::string firstDifference(const Scene& a, const Scene& b);

// Random scene edits of every kind for a scene kept by applyEdit (the
// document's path): adds at random positions (an undone delete: the same id
// back), deletes of a selection from the last position down, moves, scales,
// rotations, renames, materials, cameras and structure switches. With
// `withBad`, also edits applyEdit refuses (NaN, infinity, sizes past the
// float range, a bad camera, a material or position past the end, an id in
// use, bad settings) or finds Missing (unknown and deleted ids).
class RandomSceneEdits {
 public:
  RandomSceneEdits(std::uint32_t seed, bool withBad) : m_rng(seed), m_withBad(withBad) {}

  // The next edits for `scene` as it is now: one, or a multi-delete, each
  // valid for the scene the ones before it leave (unless meant to be bad).
  std::vector<SceneEdit> next(const Scene& scene);

 private:
  SceneEdit bad(const Scene& scene, SceneObjectId any);
  float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(m_rng); }
  std::size_t below(std::size_t n) { return std::size_t(m_rng() % n); }

  std::mt19937 m_rng;
  bool m_withBad;
  std::vector<SceneObject> m_deleted;  // for the undo of a delete
};

}  // namespace hgrid::test
