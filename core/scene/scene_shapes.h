// From the scene model to the engine's geometry (design.md, "scene/"): the
// world-space shape of an object, and the whole scene as a SceneGeometry.
// Apart from scene.h so that the plain data does not pull in the geometry
// kernels; whatever the engine cannot hold (a zero scale, bounds past the
// float range) is refused here, by the one function every path calls.
#pragma once

#include <cstdint>
#include <vector>

#include "accel/scene_geometry.h"
#include "geometry/mesh_asset.h"
#include "scene/scene.h"

namespace hgrid {

// The world-space shape of an object (throws InvalidGeometry for a bad
// transform or a mesh index out of range).
Shape shapeOf(const Scene& scene, const SceneObject& object);

// The engine's view of a scene: geometry ids are assigned in object order,
// so objectIndex[geometry id] is the index into scene.objects.
struct SceneGeometryView {
  SceneGeometry geometry;
  std::vector<std::uint32_t> objectIndex;
};

SceneGeometryView buildGeometry(const Scene& scene);

// Every triangle of a mesh as one triangle object of the scene (the mesh
// flattened into what the grids index, as the bench and `hgrid check` load
// a mesh file), with the default material.
void addTriangleObjects(Scene& scene, const MeshAsset& mesh);

}  // namespace hgrid
