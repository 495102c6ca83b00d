// Small scenes for the renderer tests, built in code (no stored images): a
// mixed scene of spheres, triangles and a mesh instance under a point light
// and an area light with a mirror sphere, and the structure that renders them.
#pragma once

#include <memory>

#include "accel/accelerator.h"
#include "render/progressive_renderer.h"
#include "scene/scene.h"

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

}  // namespace hgrid::test
