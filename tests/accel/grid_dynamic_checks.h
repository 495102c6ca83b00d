// Checks of the wrap-around machinery the interactive and hierarchical grids
// share (paper, section 3), run by test_interactive_grid.cpp and
// test_hierarchical_grid.cpp for their configurations: the rebuild happens
// exactly when logical / physical diagonal passes the threshold, far moves on
// every side keep every answer exact, and outside tags keep wrapped objects
// out of the cells they are not in.
#pragma once

#include <glm/geometric.hpp>

#include "grid_test_support.h"

namespace hgrid::gridtest {

// A small sphere is moved outward cell by cell along x and y, its leading box
// faces always in the middle of a cell, so the expected logical box is plain
// box arithmetic on the physical box and the cell size.
inline void checkRebuildAtThreshold(const GridConfig& base, float threshold, float direction) {
  GridConfig config = base;
  config.settings.rebuildThreshold = threshold;
  SceneGeometry g;
  addRandomObjects(g, 200, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-2f, 0.3f, 31);
  const GeometryId mover = g.add(makeSphere({5.0f, 5.0f, 5.0f}, 0.05f));
  const auto accel = buildGrid(config, g);
  const WrappedGrid& grid = wrappedGrid(*accel);
  const Aabb physical = grid.physicalBounds();
  const glm::dvec3 lo(physical.lo), hi(physical.hi);
  const glm::dvec3 cell = grid.level(0).cellSize();
  const glm::ivec3 n = grid.level(0).resolution();
  const double physicalDiagonal = glm::length(hi - lo);
  REQUIRE(accel->stats().rebuilds == 0);
  REQUIRE(accel->stats().logicalOverPhysicalDiagonal == Approx(1.0f));

  bool crossed = false;
  for (int j = 1; j < 400 && !crossed; ++j) {
    // Leading face in the middle of the j-th cell beyond the physical box.
    glm::dvec3 face, logicalLo = lo, logicalHi = hi;
    face.z = 0.5 * (lo.z + hi.z);
    for (int a = 0; a < 2; ++a) {
      if (direction > 0) {
        face[a] = lo[a] + (double(n[a] + j - 1) + 0.5) * cell[a];
        logicalHi[a] = lo[a] + double(n[a] + j) * cell[a];
      } else {
        face[a] = lo[a] - (double(j) - 0.5) * cell[a];
        logicalLo[a] = lo[a] - double(j) * cell[a];
      }
    }
    const float r = 0.05f;
    const glm::vec3 centre = glm::vec3(face) - direction * glm::vec3(r, r, 0.0f);
    g.set(mover, makeSphere(centre, r));
    accel->update(mover);
    accel->commit();
    const double expected = glm::length(logicalHi - logicalLo) / physicalDiagonal;
    INFO("step " << j << ", expected ratio " << expected);
    if (std::fabs(expected - double(threshold)) < 1e-9) continue;  // too close to call in float
    const AccelStats s = accel->stats();
    if (expected <= double(threshold)) {
      CHECK(s.rebuilds == 0);
      CHECK(s.logicalOverPhysicalDiagonal == Approx(expected).epsilon(1e-6));
    } else {
      crossed = true;
      CHECK(s.rebuilds == 1);
      // Rebuilt: the new physical box holds the mover, logical = physical.
      CHECK(s.logicalOverPhysicalDiagonal == Approx(1.0f));
      CHECK(grid.physicalBounds().contains(g.bounds(mover)));
      CHECK_FALSE(grid.isOutside(mover));
    }
  }
  CHECK(crossed);
  requireMatchesBrute(g, *accel, 3000, 32);
}

// Objects moved far outside the physical box on every side, several grid
// extents away (negative logical coordinates, several wraps), big and tiny,
// with rebuilds disabled: every one of more than 10,000 rays must match.
inline void checkWrapAround(const GridConfig& base) {
  GridConfig config = base;
  config.settings.rebuildThreshold = 1e30f;
  SceneGeometry g;
  addRandomObjects(g, 300, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-4f, 2.0f, 41);
  const auto accel = buildGrid(config, g);
  const WrappedGrid& grid = wrappedGrid(*accel);
  const Aabb physical = grid.physicalBounds();

  std::mt19937_64 rng(42);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float offsets[] = {-37.3f, -21.1f, -10.6f, -4.9f, 0.0f, 13.7f, 24.4f, 33.1f};
  std::vector<GeometryId> ids = g.liveIds();
  std::size_t movedOutside = 0;
  for (std::size_t k = 0; k < 120; ++k) {
    const GeometryId id = ids[k];
    glm::vec3 offset;
    for (int a = 0; a < 3; ++a) offset[a] = offsets[(k * (a + 3) + std::size_t(a)) % 8] + u(rng);
    if (offset == glm::vec3(0.0f)) offset.x = -25.0f;
    g.set(id, movedBy(g.shape(id), offset));
    accel->update(id);
    if (!physical.contains(g.bounds(id))) ++movedOutside;
  }
  // Big objects, bigger than the physical box, out there too.
  for (int k = 0; k < 6; ++k) {
    const float sign = k % 2 ? -1.0f : 1.0f;
    glm::vec3 c(5.0f);
    c[k % 3] += sign * 30.0f;
    accel->insert(g.add(makeSphere(c, 8.0f + float(k))));
    ++movedOutside;
  }
  // And a tiny one, far off in the negative octant.
  accel->insert(g.add(makeSphere({-41.0f, -33.0f, -27.0f}, 1e-3f)));
  ++movedOutside;
  accel->commit();

  const AccelStats s = accel->stats();
  CHECK(s.rebuilds == 0);
  CHECK(s.logicalOverPhysicalDiagonal > 5.0f);
  std::size_t tagged = 0;
  for (GeometryId id : g.liveIds()) tagged += grid.isOutside(id);
  CHECK(tagged >= movedOutside);
  CHECK(grid.logicalRange().lo.x < -2 * grid.level(0).resolution().x);  // several wraps, negative side
  CHECK(grid.logicalRange().hi.x > 3 * grid.level(0).resolution().x);
  CHECK(grid.logicalBounds().contains(g.sceneBounds()));

  std::vector<Ray> rays = randomRays(g.sceneBounds(), 12000, 43);
  // Rays aimed at the moved objects from around the physical box.
  for (std::size_t k = 0; k < 2000; ++k) {
    const glm::vec3 from = physical.lo + physical.extent() * glm::vec3(u(rng), u(rng), u(rng));
    rays.push_back({from, g.bounds(ids[k % 120]).center() - from});
  }
  const auto lattice = latticeRays(grid.level(0), g, 44);
  rays.insert(rays.end(), lattice.begin(), lattice.end());
  REQUIRE(rays.size() >= 10000);
  requireMatchesBrute(g, *accel, rays);
}

// One sphere inside, a copy moved exactly one physical period along x, so
// both land in the same physical cells. A ray through either is tested
// against that one sphere alone: the tag keeps the other out (and nothing
// else lies in that column of cells).
inline void checkOutsideTagsSkipWrappedObjects(const GridConfig& base) {
  GridConfig config = base;
  config.settings.rebuildThreshold = 1e30f;
  // Tiny spheres at the corners of [0, 10]^3 set the physical box.
  SceneGeometry g;
  for (int k = 0; k < 8; ++k) g.add(makeSphere(10.0f * glm::vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1), 0.01f));
  const auto accel = buildGrid(config, g);
  const WrappedGrid& grid = wrappedGrid(*accel);
  const GridLattice& leaf = grid.level(0);
  // Centre of cell (1, 1, 1) of the leaf lattice, and its image one period on.
  const glm::dvec3 c = leaf.origin() + 1.5 * leaf.cellSize();
  const float r = float(0.1 * std::min({leaf.cellSize().x, leaf.cellSize().y, leaf.cellSize().z}));
  const GeometryId inside = g.add(makeSphere(glm::vec3(c), r));
  accel->insert(inside);
  const double period = double(leaf.resolution().x) * leaf.cellSize().x;
  const GeometryId outside = g.add(makeSphere(glm::vec3(c + glm::dvec3(period, 0, 0)), r));
  accel->insert(outside);
  accel->commit();
  REQUIRE_FALSE(grid.isOutside(inside));
  REQUIRE(grid.isOutside(outside));
  for (GeometryId target : {inside, outside}) {
    const glm::vec3 centre = g.bounds(target).center();
    // Straight down the z axis of that column of cells, from below the box.
    const Ray ray{{centre.x, centre.y, float(leaf.boundary(2, -1))}, {0.0f, 0.0f, 1.0f}};
    TraversalCounters counters;
    Hit hit;
    REQUIRE(accel->intersect(ray, hit, &counters));
    CHECK(hit.object == target);
    CHECK(counters.objectsTested == 1);
  }
  requireMatchesBrute(g, *accel, 2000, 52);
}

}  // namespace hgrid::gridtest
