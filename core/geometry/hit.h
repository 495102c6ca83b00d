// The result of a closest-hit query: distance along the ray, which object,
// which triangle within a mesh, and barycentrics. Plain data, shared by every
// geometry routine and acceleration structure.
#pragma once

#include <cstdint>

#include "math/float_util.h"

namespace hgrid {

// A geometry slot: an index into the structures' SceneGeometry, reused after
// compaction. Not a scene object's stable id (SceneObjectId, scene/scene.h).
using GeometryId = std::uint32_t;
inline constexpr GeometryId kInvalidGeometry = ~GeometryId(0);

struct Hit {
  float t = kInfinity;
  GeometryId object = kInvalidGeometry;
  std::uint32_t primitive = 0;  // triangle index inside a mesh, else 0
  float u = 0.0f, v = 0.0f;     // barycentrics of v1 and v2 (triangles)

  bool valid() const { return object != kInvalidGeometry; }
};

}  // namespace hgrid
