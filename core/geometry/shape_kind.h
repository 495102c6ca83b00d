// The kinds of object the engine holds: spheres, triangles and mesh
// instances. Plain enough for the scene model to name an object's kind
// without the geometry itself; the values are the alternatives' indices in
// accel/scene_geometry.h's Shape variant, so a shape's kind is its index.
#pragma once

#include <cstdint>

namespace hgrid {

enum class ShapeKind : std::uint8_t { Sphere = 0, Triangle = 1, Mesh = 2 };

}  // namespace hgrid
