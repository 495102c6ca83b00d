// Helpers of the grid tests (test_static_grid.cpp, test_interactive_grid.cpp,
// test_hierarchical_grid.cpp, test_grid_numerics.cpp, test_grid_lattice.cpp):
// the grid configurations under test, access to a grid's leaf lattice, scenes
// of triangles and spheres, rays laid on a grid's own cell planes, edges and
// corners (where a DDA goes wrong), and the assertion every test ends in:
// agreement with brute force ray by ray.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "accel/brute_force.h"
#include "accel/grid/hierarchical_grid.h"
#include "check/hit_check.h"
#include "accel/grid/interactive_grid.h"
#include "check/ray_families.h"
#include "accel/grid/static_grid.h"

namespace hgrid::gridtest {

struct GridConfig {
  AccelKind kind;
  AccelSettings settings;
  std::string label;
};

inline AccelSettings withBranching(int branching) {
  AccelSettings s;
  s.branching = branching;
  return s;
}

// The paper's pure hgrid: every object in the cells, none in bricks.
inline AccelSettings pureGrid(int branching) {
  AccelSettings s = withBranching(branching);
  s.bricks = false;
  return s;
}

// hgrid under the paper's rule, pure: objects overlap at most 2 cells per
// axis.
inline AccelSettings paperHoming(int branching) {
  AccelSettings s = pureGrid(branching);
  s.cellsPerAxis = 2;
  return s;
}

// The three grids; hgrid with both branching factors, with bricks (the
// default) and pure, homing objects by our default rule and by the paper's.
inline std::vector<GridConfig> gridConfigs() {
  return {{AccelKind::Grid, {}, "grid"},
          {AccelKind::InteractiveGrid, {}, "igrid"},
          {AccelKind::HierarchicalGrid, withBranching(2), "hgrid b2"},
          {AccelKind::HierarchicalGrid, withBranching(4), "hgrid b4"},
          {AccelKind::HierarchicalGrid, pureGrid(2), "hgrid b2 pure"},
          {AccelKind::HierarchicalGrid, paperHoming(2), "hgrid b2 paper homing"},
          {AccelKind::HierarchicalGrid, paperHoming(4), "hgrid b4 paper homing"}};
}

// The dynamic grids only (wrap-around, logical bounds, rebuilds).
inline std::vector<GridConfig> wrappedGridConfigs() {
  auto all = gridConfigs();
  all.erase(all.begin());
  return all;
}

inline std::unique_ptr<Accelerator> buildGrid(const GridConfig& config, const SceneGeometry& geometry) {
  auto accel = makeAccelerator(config.kind, config.settings);
  accel->build(geometry);
  accel->commit();
  return accel;
}

// The leaf lattice of any of the three grids.
inline const GridLattice& leafLattice(const Accelerator& accel) {
  if (const auto* g = dynamic_cast<const StaticGrid*>(&accel)) return g->lattice();
  if (const auto* g = dynamic_cast<const InteractiveGrid*>(&accel)) return g->grid().level(0);
  return dynamic_cast<const HierarchicalGrid&>(accel).grid().level(0);
}

inline const WrappedGrid& wrappedGrid(const Accelerator& accel) {
  if (const auto* g = dynamic_cast<const InteractiveGrid*>(&accel)) return g->grid();
  return dynamic_cast<const HierarchicalGrid&>(accel).grid();
}

// Random triangles and spheres with centres in the region, sizes log-uniform
// in [minSize, maxSize].
inline void addRandomObjects(SceneGeometry& g, std::size_t count, const Aabb& region, float minSize, float maxSize,
                             std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < count; ++i) {
    const glm::vec3 c = region.lo + region.extent() * glm::vec3(u(rng), u(rng), u(rng));
    const float size = minSize * std::pow(maxSize / minSize, u(rng));
    if (i % 2 == 0) {
      g.add(makeSphere(c, 0.5f * size));
    } else {
      const auto corner = [&] { return c + size * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f); };
      g.add(makeTriangle(corner(), corner(), corner()));
    }
  }
}

// Rays built on the grid's own lattice: origins on cell planes, along cell
// edges and through cell corners; direction components 0, -0 and denormal;
// rays lying exactly in a plane; origins at object centres (inside objects).
inline std::vector<Ray> latticeRays(const GridLattice& lattice, const SceneGeometry& g, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::ivec3 n = lattice.resolution();
  const auto plane = [&](int axis, int i) { return float(lattice.boundary(axis, i)); };
  const auto randomPlane = [&](int axis) {
    return plane(axis, int(u(rng) * float(n[axis] + 1)) % (n[axis] + 1));
  };
  const auto inside = [&](int axis) {
    return float(lattice.boundary(axis, 0) + double(u(rng)) * double(n[axis]) * lattice.cellSize()[axis]);
  };
  const float tiny[] = {0.0f, -0.0f, 1e-40f, -1e-40f, 1e-30f};
  std::vector<Ray> rays;
  for (int k = 0; k < 600; ++k) {
    const int a = k % 3, b = (a + 1) % 3, c = (a + 2) % 3;
    const float sign = (k / 3) % 2 ? -1.0f : 1.0f;
    const float t0 = tiny[(k / 6) % 5], t1 = tiny[(k / 30) % 5];
    Ray r;
    // Along a cell edge: two coordinates on planes, travelling the third axis.
    r.origin[a] = sign > 0 ? plane(a, -1) : plane(a, n[a] + 1);
    r.origin[b] = randomPlane(b);
    r.origin[c] = randomPlane(c);
    r.direction = glm::vec3(0.0f);
    r.direction[a] = sign;
    r.direction[b] = t0;
    r.direction[c] = t1;
    rays.push_back(r);
    // In a cell plane, diagonally across it.
    r.origin[c] = inside(c);
    r.direction[b] = sign * (0.2f + u(rng));
    rays.push_back(r);
    // Through cell corners: from one lattice point towards another.
    glm::vec3 from, to;
    for (int ax = 0; ax < 3; ++ax) {
      from[ax] = randomPlane(ax);
      to[ax] = randomPlane(ax);
    }
    if (from != to) rays.push_back({from, to - from});
    // From a lattice point inside the box, in a random direction.
    rays.push_back({from, glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f)});
  }
  // From inside objects (their centres) and from their bounds' corners.
  const std::vector<GeometryId> ids = g.liveIds();
  for (std::size_t k = 0; k < std::min<std::size_t>(ids.size(), 300); ++k) {
    const Aabb& b = g.bounds(ids[k]);
    const glm::vec3 d(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f);
    rays.push_back({b.center(), d});
    rays.push_back({b.lo, d});
    rays.push_back({b.hi, -d});
  }
  return rays;
}

// Random rays over (and around) the bounds, the lead's hard-case families,
// and this grid's lattice rays.
inline std::vector<Ray> allRays(const Accelerator& accel, const SceneGeometry& g, std::size_t randomCount,
                                std::uint64_t seed) {
  Aabb bounds = g.sceneBounds();
  if (bounds.isEmpty()) bounds = {glm::vec3(-1.0f), glm::vec3(1.0f)};
  std::vector<Ray> rays = randomRays(bounds, randomCount, seed);
  const auto hard = hardCaseRays(g, seed + 1);
  rays.insert(rays.end(), hard.begin(), hard.end());
  const auto lattice = latticeRays(leafLattice(accel), g, seed + 2);
  rays.insert(rays.end(), lattice.begin(), lattice.end());
  return rays;
}

// The assertion: no closest-hit or any-hit disagreement with brute force.
inline void requireMatchesBrute(const SceneGeometry& g, const Accelerator& accel, const std::vector<Ray>& rays) {
  BruteForce oracle;
  oracle.build(g);
  const CheckReport report = checkAgainstOracle(g, oracle, accel, rays, kBruteTolerance);
  for (const std::string& e : report.examples) UNSCOPED_INFO(e);
  CHECK(report.rays == rays.size());
  CHECK(report.mismatches == 0);
  CHECK(report.occlusionMismatches == 0);
}

inline void requireMatchesBrute(const SceneGeometry& g, const Accelerator& accel, std::size_t randomCount,
                                std::uint64_t seed) {
  requireMatchesBrute(g, accel, allRays(accel, g, randomCount, seed));
}

// Translate a sphere or triangle.
inline Shape movedBy(const Shape& shape, const glm::vec3& offset) {
  if (const auto* s = std::get_if<Sphere>(&shape)) return makeSphere(s->center + offset, s->radius);
  const auto& t = std::get<Triangle>(shape);
  return makeTriangle(t.v0 + offset, t.v1 + offset, t.v2 + offset);
}

}  // namespace hgrid::gridtest
