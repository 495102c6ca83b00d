// The hierarchical grid's resolution cost model (accel/grid/grid_cost_model.h).
// Its expectations are checked against what random lines really meet in a
// grid built at that resolution: isotropic lines meeting a convex box are
// exactly the measure Crofton's formula speaks of, so the counted objects
// and leaf steps per line must approach the predicted ones. The scene's
// objects are slivers (long, needle-thin triangles) and tiny spheres: their
// cells span every level, yet a line almost never hits one, so no walk is
// cut short by a hit and every cell on the line is counted.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "accel/grid/grid_cost_model.h"
#include "accel_oracle_check.h"
#include "grid_test_support.h"

namespace hgrid {
namespace {

SceneGeometry sliversAndSpecks(std::uint64_t seed) {
  SceneGeometry g;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const auto point = [&] { return 10.0f * glm::vec3(u(rng), u(rng), u(rng)); };
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 a = point();
    const glm::vec3 direction = glm::normalize(point() - glm::vec3(5.0f));
    const glm::vec3 b = a + (0.02f + 6.0f * u(rng) * u(rng)) * direction;
    g.add(makeTriangle(a, b, b + glm::vec3(1e-5f, 0.0f, 0.0f)));
  }
  for (int i = 0; i < 300; ++i) g.add(makeSphere(point(), 1e-4f));
  return g;
}

bool meetsBox(const Ray& ray, const Aabb& box) {
  float t0 = 0.0f, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const float inv = 1.0f / ray.direction[a];
    float n = (box.lo[a] - ray.origin[a]) * inv, f = (box.hi[a] - ray.origin[a]) * inv;
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f);
  }
  return t0 <= t1;
}

// Isotropic random lines meeting `box`: a uniform direction, a uniform point
// of the disc around the box's centre perpendicular to it, the origin far
// behind; those that miss the box are dropped.
std::vector<Ray> linesMeeting(const Aabb& box, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> gauss;
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const glm::vec3 centre = box.center();
  const float radius = 0.5f * glm::length(box.extent());
  std::vector<Ray> rays;
  while (rays.size() < count) {
    const glm::vec3 d = glm::normalize(glm::vec3(gauss(rng), gauss(rng), gauss(rng)));
    const glm::vec3 side = glm::normalize(glm::cross(d, std::fabs(d.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(d, side);
    const float r = radius * std::sqrt(u(rng)), phi = 6.2831853f * u(rng);
    const glm::vec3 p = centre + r * std::cos(phi) * side + r * std::sin(phi) * up;
    const Ray ray{p - 3.0f * radius * d, d};
    if (meetsBox(ray, box)) rays.push_back(ray);
  }
  return rays;
}

}  // namespace

TEST_CASE("grid cost model: predicted tests and leaf steps are what random lines meet", "[accel][hgrid][cost]") {
  const SceneGeometry g = sliversAndSpecks(7);
  std::vector<Aabb> boxes;
  for (GeometryId id : g.liveIds()) boxes.push_back(g.bounds(id));
  for (int branching : {2, 4})
    for (int resolution : {16, 64}) {
      DYNAMIC_SECTION("branching " << branching << ", " << resolution << " leaf cells a side") {
        AccelSettings settings = gridtest::pureGrid(branching);
        settings.resolution = resolution;
        HierarchicalGrid grid(settings);
        grid.build(g);
        const ResolutionCost predicted =
            resolutionCost(boxes, g.sceneBounds(),
                           {.shiftPerLevel = branching == 2 ? 1 : 2, .cellsPerAxis = settings.cellsPerAxis}, resolution);
        REQUIRE(predicted.leafCells == grid.grid().level(0).cellCount());

        const std::vector<Ray> lines = linesMeeting(grid.grid().physicalBounds(), 20000, 8);
        TraversalCounters counted;
        std::size_t hits = 0;
        for (const Ray& line : lines) {
          Hit hit;
          hits += grid.intersect(line, hit, &counted);
        }
        REQUIRE(hits < lines.size() / 1000);  // the walks ran to the end of the box
        const double n = double(lines.size());
        // The model counts each object once per line; the mailbox's evictions
        // (retests) are a cost of the mailbox, not of the resolution.
        const double tests = double(counted.objectsTested - counted.retests) / n;
        INFO("tests " << tests << " predicted " << predicted.objectTests);
        INFO("leaf steps " << double(counted.leafSteps) / n << " predicted " << predicted.leafSteps);
        CHECK(tests == Approx(predicted.objectTests).epsilon(0.03));
        CHECK(double(counted.leafSteps) / n == Approx(predicted.leafSteps).epsilon(0.03));
      }
    }
}

TEST_CASE("grid cost model: objects clustered on a wide floor get finer leaves than the same objects spread out",
          "[accel][hgrid][cost]") {
  // The sphereflake's shape: N small spheres in a unit cube on a floor 100
  // wide, against N spheres over the whole floor. The box and N are the
  // same, so the old rule (cells per object over the box) gave both the same
  // lattice.
  const auto scene = [](float spread) {
    SceneGeometry g;
    g.add(makeTriangle({-50.0f, 0.0f, -50.0f}, {50.0f, 0.0f, -50.0f}, {50.0f, 0.0f, 50.0f}));
    g.add(makeTriangle({-50.0f, 0.0f, -50.0f}, {50.0f, 0.0f, 50.0f}, {-50.0f, 0.0f, 50.0f}));
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<float> u(-0.5f, 0.5f);
    for (int i = 0; i < 3000; ++i)
      g.add(makeSphere({spread * u(rng), 0.5f + u(rng), spread * u(rng)}, 0.01f));
    return g;
  };
  const SceneGeometry cluster = scene(1.0f), spread = scene(99.0f);
  HierarchicalGrid clusterGrid({}), spreadGrid({});
  clusterGrid.build(cluster);
  spreadGrid.build(spread);
  const int clusterCells = clusterGrid.grid().level(0).resolution().x;
  const int spreadCells = spreadGrid.grid().level(0).resolution().x;
  INFO("leaf cells along x: cluster " << clusterCells << ", spread " << spreadCells);
  CHECK(clusterCells > spreadCells);
  // Both still find what brute force finds.
  for (const SceneGeometry* g : {&cluster, &spread}) {
    HierarchicalGrid grid({});
    grid.build(*g);
    test::requireMatchesBrute(*g, grid, 3000, 12, kBruteTolerance);
  }
}

}  // namespace hgrid
