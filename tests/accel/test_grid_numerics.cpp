// The hard numeric cases for each of the three grids, against brute force:
// geometry lying exactly on the grids' own cell planes with rays in those
// planes, along cell edges and through cell corners, direction components of
// 0, -0 and denormals, origins on cell boundaries and inside objects; and the
// degenerate scenes: empty, a single object, all objects in one cell, an
// object spanning the whole grid, huge and tiny objects together, a scene
// far from the origin.
#include <catch2/catch.hpp>

#include "grid_test_support.h"

using namespace hgrid;
using namespace hgrid::gridtest;

namespace {

constexpr const char* kTags = "[accel][grid][igrid][hgrid][numerics]";

// Two triangles making the axis-aligned square [lo, hi] in the plane
// axis = at.
void addSquare(SceneGeometry& g, int axis, float at, glm::vec2 lo, glm::vec2 hi) {
  const auto p = [&](float u, float v) {
    glm::vec3 q;
    q[axis] = at;
    q[(axis + 1) % 3] = u;
    q[(axis + 2) % 3] = v;
    return q;
  };
  g.add(makeTriangle(p(lo.x, lo.y), p(hi.x, lo.y), p(hi.x, hi.y)));
  g.add(makeTriangle(p(lo.x, lo.y), p(hi.x, hi.y), p(lo.x, hi.y)));
}

// Corner markers that fix the scene bounds to [0, 10]^3.
void addCornerMarkers(SceneGeometry& g) {
  for (int k = 0; k < 8; ++k) g.add(makeSphere(10.0f * glm::vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1), 0.02f));
}

}  // namespace

TEST_CASE("Grids: geometry on the cell planes, rays in planes, edges and corners", kTags) {
  for (const GridConfig& base : gridConfigs()) {
    DYNAMIC_SECTION(base.label) {
      GridConfig config = base;
      config.settings.resolution = 16;
      SceneGeometry g;
      addCornerMarkers(g);
      addRandomObjects(g, 100, {glm::vec3(1.0f), glm::vec3(9.0f)}, 1e-3f, 1.0f, 81);
      const auto accel = buildGrid(config, g);
      const GridLattice lattice = leafLattice(*accel);
      // Squares and cell-sized cubes whose faces lie exactly on cell planes
      // (as near as float gets), spheres centred on lattice corners.
      const auto plane = [&](int axis, int i) { return float(lattice.boundary(axis, i)); };
      const GeometryId firstNew = GeometryId(g.idCapacity());
      for (int axis = 0; axis < 3; ++axis)
        for (int i = 2; i < 15; i += 3)
          addSquare(g, axis, plane(axis, i), {plane((axis + 1) % 3, i - 1), plane((axis + 2) % 3, 3)},
                    {plane((axis + 1) % 3, i + 1), plane((axis + 2) % 3, 5)});
      for (int i = 4; i < 12; i += 2)
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side)
            addSquare(g, axis, plane(axis, i + side), {plane((axis + 1) % 3, i), plane((axis + 2) % 3, i)},
                      {plane((axis + 1) % 3, i + 1), plane((axis + 2) % 3, i + 1)});
      for (int i = 1; i < 16; i += 4)
        g.add(makeSphere({plane(0, i), plane(1, 15 - i), plane(2, i)}, 0.5f * float(lattice.cellSize().x)));
      for (GeometryId id = firstNew; id < g.idCapacity(); ++id) accel->insert(id);
      accel->commit();
      REQUIRE(leafLattice(*accel).resolution() == lattice.resolution());
      REQUIRE(leafLattice(*accel).origin() == lattice.origin());
      requireMatchesBrute(g, *accel, 4000, 82);
    }
  }
}

TEST_CASE("Grids: an empty scene, then a first object", kTags) {
  for (const GridConfig& config : gridConfigs()) {
    DYNAMIC_SECTION(config.label) {
      SceneGeometry g;
      const auto accel = buildGrid(config, g);
      CHECK(accel->stats().objects == 0);
      for (const Ray& r : randomRays({glm::vec3(-1.0f), glm::vec3(1.0f)}, 500, 83)) {
        Hit h;
        CHECK_FALSE(accel->intersect(r, h));
        CHECK_FALSE(accel->occluded(r));
      }
      accel->insert(g.add(makeSphere({3, -2, 7}, 0.5f)));
      accel->insert(g.add(makeTriangle({-5, -5, 0}, {5, -5, 0}, {0, 5, 0})));
      accel->commit();
      CHECK(accel->stats().objects == 2);
      requireMatchesBrute(g, *accel, 3000, 84);
    }
  }
}

TEST_CASE("Grids: a single object, hit at the closed-form distance", kTags) {
  for (const GridConfig& config : gridConfigs()) {
    DYNAMIC_SECTION(config.label) {
      SceneGeometry g;
      g.add(makeSphere({1, 2, 3}, 0.5f));
      const auto accel = buildGrid(config, g);
      Hit h;
      REQUIRE(accel->intersect(Ray{{1, 2, -7}, {0, 0, 1}}, h));
      CHECK(h.t == Approx(9.5f).epsilon(1e-6));
      // From the centre, inside the object, along -0 and denormal components.
      REQUIRE(accel->intersect(Ray{{1, 2, 3}, {-0.0f, 1e-40f, -1.0f}}, h));
      CHECK(h.t == Approx(0.5f).epsilon(1e-6));
      CHECK_FALSE(accel->intersect(Ray{{1, 2.51f, -7}, {0, 0, 1}}, h));
      requireMatchesBrute(g, *accel, 3000, 85);
    }
  }
}

TEST_CASE("Grids: every object in one cell", kTags) {
  for (const GridConfig& config : gridConfigs()) {
    DYNAMIC_SECTION(config.label) {
      SceneGeometry g;
      addRandomObjects(g, 300, {glm::vec3(0.0f), glm::vec3(1e-3f)}, 1e-5f, 1e-3f, 86);
      g.add(makeSphere({10, 10, 10}, 0.1f));
      const auto accel = buildGrid(config, g);
      std::vector<Ray> rays = allRays(*accel, g, 6000, 87);
      // Aimed into the cluster from all around.
      std::mt19937_64 rng(88);
      std::uniform_real_distribution<float> u(-1.0f, 1.0f);
      for (int k = 0; k < 4000; ++k) {
        const glm::vec3 from = glm::vec3(u(rng), u(rng), u(rng)) * 3.0f;
        rays.push_back({from, glm::vec3(5e-4f) + 5e-4f * glm::vec3(u(rng), u(rng), u(rng)) - from});
      }
      requireMatchesBrute(g, *accel, rays);
    }
  }
}

TEST_CASE("Grids: objects spanning the whole grid", kTags) {
  for (const GridConfig& config : gridConfigs()) {
    DYNAMIC_SECTION(config.label) {
      SceneGeometry g;
      addRandomObjects(g, 200, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 0.3f, 89);
      g.add(makeTriangle({-100, -100, 5}, {100, -100, 5}, {0, 150, 5}));  // a plane through everything
      g.add(makeSphere({5, 5, 5}, 50.0f));                              // every ray starts inside
      g.add(makeTriangle({-0.5f, -0.5f, 0}, {10.5f, -0.5f, 10}, {5, 10.5f, 5}));
      const auto accel = buildGrid(config, g);
      requireMatchesBrute(g, *accel, 8000, 90);
    }
  }
}

TEST_CASE("Grids: huge and tiny (1e-4 of the scene) objects together", kTags) {
  for (const GridConfig& config : gridConfigs()) {
    DYNAMIC_SECTION(config.label) {
      SceneGeometry g;
      addRandomObjects(g, 400, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 1e-3f, 91);  // 1e-4 of the scene
      addRandomObjects(g, 20, {glm::vec3(0.0f), glm::vec3(10.0f)}, 5.0f, 30.0f, 92);
      const auto accel = buildGrid(config, g);
      std::vector<Ray> rays = allRays(*accel, g, 6000, 93);
      // Aimed at the tiny ones.
      std::mt19937_64 rng(94);
      std::uniform_real_distribution<float> u(-5.0f, 15.0f);
      for (GeometryId id = 0; id < 400; ++id) {
        const glm::vec3 from(u(rng), u(rng), u(rng));
        rays.push_back({from, g.bounds(id).center() - from});
      }
      requireMatchesBrute(g, *accel, rays);
    }
  }
}

TEST_CASE("Grids: a scene 1e5 away from the origin", kTags) {
  for (const GridConfig& config : gridConfigs()) {
    DYNAMIC_SECTION(config.label) {
      SceneGeometry near;
      addRandomObjects(near, 300, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 1.0f, 95);
      SceneGeometry g;
      for (GeometryId id : near.liveIds()) g.add(movedBy(near.shape(id), {1e5f, -2e5f, 3e4f}));
      const auto accel = buildGrid(config, g);
      requireMatchesBrute(g, *accel, 6000, 96);
    }
  }
}
