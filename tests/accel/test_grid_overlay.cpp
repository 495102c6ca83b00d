// The grid overlay (accelerator.h, GridOverlay): the physical and logical
// boxes, per level the occupied cells as world boxes (capped, all counted)
// and the physical cells that hold the selected object. Checked against
// oracles built here from the lattices alone: the padded cells each object
// overlaps at its home level, wrapped by floor-mod per axis (clamped for the
// static grid), against stats(), and geometrically (a selected object's cells
// cover it; wrapped cells lie inside the physical box).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "grid_test_support.h"

using namespace hgrid;
using namespace hgrid::gridtest;

namespace {
constexpr std::size_t kNoCap = std::numeric_limits<std::size_t>::max();

// Physical cells of one level by linear index, with their coordinates.
using CellMap = std::map<std::uint32_t, glm::ivec3>;
using BoxKey = std::array<float, 6>;

bool isStatic(const GridConfig& config) { return config.kind == AccelKind::Grid; }

int shiftPerLevel(const GridConfig& config) {
  return config.kind == AccelKind::HierarchicalGrid && config.settings.branching == 4 ? 2 : 1;
}

const GridLattice& latticeOf(const Accelerator& accel, const GridConfig& config, int level) {
  return isStatic(config) ? leafLattice(accel) : wrappedGrid(accel).level(level);
}

int homeLevelOf(const Accelerator& accel, const GridConfig& config, GeometryId id) {
  return isStatic(config) ? 0 : wrappedGrid(accel).homeLevel(id);
}

// The physical cells an object's lists should be: its padded leaf cells,
// shifted up to its level, clamped to the box (static grid) or wrapped by
// floor-mod per axis, each physical cell once.
CellMap expectedCells(const Accelerator& accel, const GridConfig& config, const Aabb& bounds, int level) {
  const GridLattice& lattice = latticeOf(accel, config, level);
  const glm::ivec3 n = lattice.resolution();
  CellRange r = leafLattice(accel).cellsOverlapping(bounds).shifted(shiftPerLevel(config) * level);
  if (isStatic(config)) r = {glm::clamp(r.lo, glm::ivec3(0), n - 1), glm::clamp(r.hi, glm::ivec3(0), n - 1)};
  CellMap cells;
  for (int z = r.lo.z; z <= r.hi.z; ++z)
    for (int y = r.lo.y; y <= r.hi.y; ++y)
      for (int x = r.lo.x; x <= r.hi.x; ++x) {
        const glm::ivec3 p(floorMod(x, n.x), floorMod(y, n.y), floorMod(z, n.z));
        cells[std::uint32_t((p.z * n.y + p.y) * n.x + p.x)] = p;
      }
  return cells;
}

BoxKey keyOf(const Aabb& b) { return {b.lo.x, b.lo.y, b.lo.z, b.hi.x, b.hi.y, b.hi.z}; }

std::vector<BoxKey> keysOf(const std::vector<Aabb>& boxes) {
  std::vector<BoxKey> keys;
  for (const Aabb& b : boxes) keys.push_back(keyOf(b));
  return keys;
}

// The world boxes of the cells in linear-index order, at most `cap`.
std::vector<BoxKey> keysOf(const GridLattice& lattice, const CellMap& cells, std::size_t cap = kNoCap) {
  std::vector<BoxKey> keys;
  for (const auto& [index, p] : cells) {
    if (keys.size() == cap) break;
    keys.push_back(keyOf(lattice.boundsOf({p, p})));
  }
  return keys;
}

float longestEdge(const Aabb& b) {
  const glm::vec3 e = b.extent();
  return std::max({e.x, e.y, e.z});
}

bool sameBox(const Aabb& a, const Aabb& b) { return keyOf(a) == keyOf(b); }

// A cell of the level lies in the physical box, except along an axis where
// the level has a single cell: an hgrid level's cell is leaf * b^l wide, so
// once the count is clamped to 1 it starts at the box and may reach past it.
bool insidePhysical(const Aabb& cell, const Aabb& physical, const GridLattice& lattice) {
  for (int a = 0; a < 3; ++a) {
    const bool inside = lattice.resolution()[a] == 1
                            ? cell.lo[a] == physical.lo[a] && cell.hi[a] >= physical.hi[a]
                            : cell.lo[a] >= physical.lo[a] && cell.hi[a] <= physical.hi[a];
    if (!inside) return false;
  }
  return true;
}

// The box whose cells lead a ray to an object: its bounds, or, for an object
// in a brick of the hierarchical grid, the brick's (grid_bricks.h).
Aabb reachingBox(const Accelerator& accel, const GridConfig& config, const SceneGeometry& g, GeometryId id) {
  if (config.kind != AccelKind::HierarchicalGrid) return g.bounds(id);
  const GridBricks& bricks = wrappedGrid(accel).bricks();
  const std::uint32_t b = bricks.brickOf(id);
  return b == GridBricks::kNone ? g.bounds(id) : bricks.brick(b).bounds;
}

// The boxes, the occupied cells of every level against the union of the
// objects' expected cells and against stats().
void checkOccupied(const Accelerator& accel, const GridConfig& config, const SceneGeometry& g) {
  const std::optional<GridOverlay> overlay = accel.overlay(kNoCap);
  REQUIRE(overlay);
  const AccelStats s = accel.stats();
  REQUIRE(overlay->levels.size() == s.levels.size());
  const GridLattice& leaf = leafLattice(accel);
  const Aabb physical = leaf.boundsOf(leaf.physicalRange());
  CHECK(sameBox(overlay->physical, physical));
  if (isStatic(config)) {
    CHECK(overlay->levels.size() == 1);
    CHECK(sameBox(overlay->logical, overlay->physical));
  } else {
    const WrappedGrid& w = wrappedGrid(accel);
    CHECK(sameBox(overlay->logical, leaf.boundsOf(w.logicalRange())));
  }
  CHECK(overlay->logical.contains(overlay->physical));
  CHECK(overlay->logical.contains(g.sceneBounds()));
  CHECK(overlay->selectedLevel == -1);

  std::vector<CellMap> expected(overlay->levels.size());
  for (GeometryId id : g.liveIds()) {
    const int level = homeLevelOf(accel, config, id);
    REQUIRE(level >= 0);
    expected[std::size_t(level)].merge(expectedCells(accel, config, reachingBox(accel, config, g, id), level));
  }
  std::uint64_t occupied = 0;
  for (std::size_t l = 0; l < overlay->levels.size(); ++l) {
    INFO("level " << l);
    const GridOverlayLevel& level = overlay->levels[l];
    CHECK(level.level == int(l));
    CHECK(level.occupiedCount == s.levels[l].occupiedCells);
    CHECK(level.occupiedCount == expected[l].size());
    CHECK(level.occupiedCells.size() == level.occupiedCount);
    CHECK(level.cellSize == s.levels[l].cellSize);
    CHECK(level.selectedCells.empty());
    CHECK(keysOf(level.occupiedCells) == keysOf(latticeOf(accel, config, int(l)), expected[l]));
    for (const Aabb& box : level.occupiedCells) {
      CHECK(insidePhysical(box, physical, latticeOf(accel, config, int(l))));
      CHECK(longestEdge(box) == Approx(level.cellSize).epsilon(1e-4));
    }
    occupied += level.occupiedCount;
  }
  CHECK(occupied > 0);
}

// The selected object's cells: exactly its expected physical cells at its
// home level, each once, inside the physical box; for an object inside the
// box, cells that cover it and each overlap it.
void checkSelected(const Accelerator& accel, const GridConfig& config, const SceneGeometry& g, GeometryId id,
                   std::uint64_t seed) {
  const std::optional<GridOverlay> overlay = accel.overlay(kNoCap, id);
  REQUIRE(overlay);
  const int level = homeLevelOf(accel, config, id);
  REQUIRE(level >= 0);
  CHECK(overlay->selectedLevel == level);
  for (std::size_t l = 0; l < overlay->levels.size(); ++l)
    if (int(l) != level) CHECK(overlay->levels[l].selectedCells.empty());
  const std::vector<Aabb>& cells = overlay->levels[std::size_t(level)].selectedCells;
  const Aabb reaching = reachingBox(accel, config, g, id);
  const CellMap expected = expectedCells(accel, config, reaching, level);
  CHECK(cells.size() == expected.size());
  CHECK(keysOf(cells) == keysOf(latticeOf(accel, config, level), expected));
  const std::vector<BoxKey> keys = keysOf(cells);
  CHECK(std::set<BoxKey>(keys.begin(), keys.end()).size() == cells.size());
  for (const Aabb& cell : cells) CHECK(insidePhysical(cell, overlay->physical, latticeOf(accel, config, level)));

  const Aabb bounds = g.bounds(id);
  if (!overlay->physical.contains(bounds)) return;
  // Inside: every cell touches the (padded) object, and the cells cover it.
  const float margin = 1e-3f * overlay->levels[std::size_t(level)].cellSize;
  for (const Aabb& cell : cells) CHECK(cell.overlaps(reaching.padded(margin)));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int k = 0; k < 40; ++k) {
    const glm::vec3 p = bounds.lo + bounds.extent() * glm::vec3(u(rng), u(rng), u(rng));
    CHECK(std::any_of(cells.begin(), cells.end(), [&](const Aabb& c) { return c.contains(p); }));
  }
}

GridConfig keepingThePhysicalBox(GridConfig config) {
  config.settings.rebuildThreshold = 1e30f;
  return config;
}
}  // namespace

TEST_CASE("overlay: occupied and selected cells match the lattice oracle", "[accel][overlay]") {
  for (const GridConfig& base : gridConfigs())
    DYNAMIC_SECTION(base.label) {
      const GridConfig config = keepingThePhysicalBox(base);
      SceneGeometry g;
      addRandomObjects(g, 300, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 3.0f, 91);
      const auto accel = buildGrid(config, g);
      checkOccupied(*accel, config, g);
      const std::vector<GeometryId> ids = g.liveIds();
      for (std::size_t k = 0; k < ids.size(); k += 7) checkSelected(*accel, config, g, ids[k], 92 + k);

      // Removals empty cells; the overlay counts lists, before the flush too.
      for (std::size_t k = 0; k < ids.size(); k += 3) {
        accel->remove(ids[k]);
        g.remove(ids[k]);
      }
      if (!isStatic(config)) checkOccupied(*accel, config, g);
      accel->commit();
      checkOccupied(*accel, config, g);
    }
}

TEST_CASE("overlay: an object moved outside the physical box selects its wrapped cells", "[accel][overlay]") {
  for (const GridConfig& base : wrappedGridConfigs())
    DYNAMIC_SECTION(base.label) {
      const GridConfig config = keepingThePhysicalBox(base);
      SceneGeometry g;
      addRandomObjects(g, 300, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-3f, 2.0f, 93);
      const auto accel = buildGrid(config, g);
      const WrappedGrid& grid = wrappedGrid(*accel);
      const Aabb physical = grid.physicalBounds();
      const glm::vec3 extent = physical.extent();

      // Moves of one to a few box extents on each side, so the objects wrap
      // (and a big one wraps onto itself).
      std::mt19937_64 rng(94);
      std::uniform_real_distribution<float> u(0.0f, 1.0f);
      const float periods[] = {-2.6f, -1.3f, 1.2f, 2.7f, 0.0f};
      std::vector<GeometryId> moved;
      const std::vector<GeometryId> ids = g.liveIds();
      for (std::size_t k = 0; k < 60; ++k) {
        const GeometryId id = ids[k * 5];
        glm::vec3 offset;
        for (int a = 0; a < 3; ++a) offset[a] = extent[a] * (periods[(k + std::size_t(a) * 2) % 5] + 0.1f * u(rng));
        g.set(id, movedBy(g.shape(id), offset));
        accel->update(id);
        moved.push_back(id);
      }
      const GeometryId big = g.add(makeSphere(physical.center() + glm::vec3(2.2f * extent.x, 0.0f, 0.0f), 0.7f * extent.x));
      accel->insert(big);
      moved.push_back(big);
      accel->commit();
      REQUIRE(accel->stats().rebuilds == 0);

      checkOccupied(*accel, config, g);
      std::size_t outside = 0;
      for (std::size_t k = 0; k < moved.size(); ++k) {
        const GeometryId id = moved[k];
        if (physical.contains(g.bounds(id))) continue;
        ++outside;
        CHECK(grid.isOutside(id));
        checkSelected(*accel, config, g, id, 95 + k);
      }
      CHECK(outside > 40);
      // The big sphere spans more cells than its level has along x: they
      // wrap onto each other and are listed once.
      const int level = grid.homeLevel(big);
      const CellRange logical =
          grid.level(0).cellsOverlapping(g.bounds(big)).shifted(shiftPerLevel(config) * level);
      CHECK(logical.size().x > grid.level(level).resolution().x);
      CHECK(logical.lo.x >= grid.level(level).resolution().x);  // wholly outside along x
    }
}

TEST_CASE("overlay: the cap limits the listed cells, not the count", "[accel][overlay]") {
  for (const GridConfig& config : gridConfigs())
    DYNAMIC_SECTION(config.label) {
      SceneGeometry g;
      addRandomObjects(g, 200, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-2f, 2.0f, 96);
      const auto accel = buildGrid(config, g);
      const GeometryId selected = g.liveIds()[17];
      const std::optional<GridOverlay> full = accel->overlay(kNoCap, selected);
      REQUIRE(full);
      for (std::size_t cap : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(50)}) {
        INFO("cap " << cap);
        const std::optional<GridOverlay> capped = accel->overlay(cap, selected);
        REQUIRE(capped);
        REQUIRE(capped->levels.size() == full->levels.size());
        CHECK(capped->selectedLevel == full->selectedLevel);
        for (std::size_t l = 0; l < full->levels.size(); ++l) {
          const GridOverlayLevel& a = capped->levels[l];
          const GridOverlayLevel& b = full->levels[l];
          CHECK(a.occupiedCount == b.occupiedCount);
          CHECK(a.occupiedCells.size() == std::min<std::uint64_t>(b.occupiedCount, cap));
          // The first of the full list, in the same order.
          const std::vector<BoxKey> all = keysOf(b.occupiedCells);
          CHECK(keysOf(a.occupiedCells) == std::vector<BoxKey>(all.begin(), all.begin() + std::ptrdiff_t(a.occupiedCells.size())));
          CHECK(keysOf(a.selectedCells) == keysOf(b.selectedCells));
        }
      }
      CHECK(full->levels[0].occupiedCount > 50);
    }
}

TEST_CASE("overlay: before the first object, and for objects not held", "[accel][overlay]") {
  for (const GridConfig& config : gridConfigs())
    DYNAMIC_SECTION(config.label) {
      const auto accel = makeAccelerator(config.kind, config.settings);
      const auto isBlank = [](const std::optional<GridOverlay>& o) {
        return o && o->levels.empty() && o->selectedLevel == -1 && o->physical.isEmpty() && o->logical.isEmpty();
      };
      CHECK(isBlank(accel->overlay(10, GeometryId(0))));  // never built
      SceneGeometry g;
      accel->build(g);
      accel->commit();
      CHECK(isBlank(accel->overlay(10, GeometryId(0))));  // built over nothing

      const GeometryId a = g.add(makeSphere({1.0f, 2.0f, 3.0f}, 0.5f));
      accel->insert(a);
      const GeometryId b = g.add(makeTriangle({0.0f, 0.0f, 0.0f}, {2.0f, 0.0f, 1.0f}, {0.0f, 3.0f, 2.0f}));
      accel->insert(b);
      accel->commit();
      checkOccupied(*accel, config, g);
      checkSelected(*accel, config, g, a, 97);
      checkSelected(*accel, config, g, b, 98);

      accel->remove(b);
      g.remove(b);
      accel->commit();
      for (const std::optional<GeometryId> notHeld : {std::optional<GeometryId>(b), std::optional<GeometryId>(kInvalidGeometry),
                                                    std::optional<GeometryId>(GeometryId(1000)), std::optional<GeometryId>()}) {
        const std::optional<GridOverlay> o = accel->overlay(kNoCap, notHeld);
        REQUIRE(o);
        CHECK(o->selectedLevel == -1);
        for (const GridOverlayLevel& level : o->levels) CHECK(level.selectedCells.empty());
      }
      checkOccupied(*accel, config, g);
    }
}

TEST_CASE("overlay: structures without cells have none", "[accel][overlay]") {
  SceneGeometry g;
  addRandomObjects(g, 50, {glm::vec3(0.0f), glm::vec3(10.0f)}, 1e-2f, 1.0f, 99);
  for (AccelKind kind : {AccelKind::Brute, AccelKind::Bvh, AccelKind::Embree}) {
    const auto accel = makeAccelerator(kind);
    accel->build(g);
    accel->commit();
    CHECK_FALSE(accel->overlay(100, g.liveIds()[0]));
  }
}
