// Randomised scenes for the accel tests: spheres, triangles and mesh
// instances with sizes log-uniform over a chosen range of the scene's extent,
// and the list of structure configurations every test runs over.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "accel/accelerator.h"
#include "check/hit_check.h"

namespace hgrid::test {

enum class ShapeMix { Spheres, Triangles, Meshes, Mixed };

struct SceneSpec {
  ShapeMix mix = ShapeMix::Mixed;
  std::size_t count = 300;
  float extent = 10.0f;          // centres are placed in [0, extent]^3
  float minRelativeSize = 1e-4f;  // object diagonal / extent, log-uniform
  float maxRelativeSize = 1e3f;
  std::uint64_t seed = 1;
};

void populate(SceneGeometry& geometry, const SceneSpec& spec);

// A structure under test: its kind, settings and a readable label.
struct AccelConfig {
  AccelKind kind;
  AccelSettings settings;
  std::string label;
};

// Every non-oracle structure: hgrid with both branching factors, Embree in
// each of its edit modes and in its two static builds (single rays; the
// streams are checked against these in test_batch_queries.cpp).
std::vector<AccelConfig> structuresUnderTest();

Tolerance toleranceFor(AccelKind kind);

}  // namespace hgrid::test
