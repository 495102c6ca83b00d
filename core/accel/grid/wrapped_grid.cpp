#include "accel/grid/wrapped_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "accel/grid/grid_cost_model.h"
#include "accel/grid/grid_dda.h"
#include "accel/grid/grid_overlay.h"
#include "accel/grid/ray_mailbox.h"
#include "base/check.h"

namespace hgrid {

namespace {
// Leaf cells are capped lower than the static grid's: a dynamic cell is a
// list header and a size class (cell_lists.h) rather than one offset.
constexpr std::size_t kMaxLeafCells = std::size_t(1) << 21;

bool sameRange(const CellRange& a, const CellRange& b) { return a.lo == b.lo && a.hi == b.hi; }

}  // namespace

WrappedGrid::WrappedGrid(const WrappedGridConfig& config) : m_config(config) {
  if (config.hierarchical) {
    if (config.branching != 2 && config.branching != 4)
      throw std::invalid_argument("hierarchical grid branching must be 2 or 4, not " +
                                  std::to_string(config.branching));
    if (config.cellsPerAxis < 2 || config.cellsPerAxis > 4)
      throw std::invalid_argument("hierarchical grid cells per axis must be 2 to 4, not " +
                                  std::to_string(config.cellsPerAxis));
    m_shiftPerLevel = config.branching == 2 ? 1 : 2;
  }
  setUpLevels(Aabb{}, {});
  m_hasLattice = false;
}

int WrappedGrid::leafResolutionFor(const Aabb& bounds, std::span<const GeometryId> ids) const {
  if (m_config.resolution > 0 || !m_config.hierarchical || ids.empty()) return m_config.resolution;
  std::vector<Aabb> boxes;
  boxes.reserve(ids.size());
  for (GeometryId id : ids) boxes.push_back(m_geometry->bounds(id));
  return costModelResolution(boxes, bounds,
                             {.shiftPerLevel = m_shiftPerLevel,
                              .maxLevels = m_config.maxLevels,
                              .cellsPerAxis = m_config.cellsPerAxis,
                              .skipEmptySpace = m_config.skipEmptySpace,
                              .bricks = m_config.bricks,
                              .maxLeafCells = kMaxLeafCells});
}

void WrappedGrid::setUpLevels(const Aabb& bounds, std::span<const GeometryId> ids) {
  const GridLattice leaf = fitLattice(bounds, {.longestAxisCells = leafResolutionFor(bounds, ids),
                                               .objectCount = ids.size(),
                                               .maxCells = kMaxLeafCells,
                                               .powerOf = m_config.hierarchical ? m_config.branching : 0});
  m_levels.assign(1, leaf);
  m_homing = {.cellsPerAxis = m_config.cellsPerAxis};
  if (m_config.hierarchical) {
    m_homing.levels = levelStackFor(leaf.resolution(), m_shiftPerLevel, m_config.maxLevels);
    for (int l = 1; l < m_homing.levels.count; ++l)
      m_levels.emplace_back(leaf.origin(), levelCellSize(leaf, m_shiftPerLevel, l),
                            glm::max(glm::ivec3(1), leaf.resolution() >> (m_shiftPerLevel * l)));
  }
  m_levelStart.assign(m_levels.size() + 1, 0);
  for (std::size_t l = 0; l < m_levels.size(); ++l)
    m_levelStart[l + 1] = m_levelStart[l] + std::uint32_t(m_levels[l].cellCount());
  m_cells.reset(m_levelStart.back());
  m_levelCells.reset(m_levels, m_levelStart, m_shiftPerLevel);
  std::vector<CellOccupancy::Level> occupancyLevels;
  for (std::size_t l = 0; l < m_levels.size(); ++l)
    occupancyLevels.push_back({m_levelStart[l], m_levels[l].resolution()});
  m_occupied.reset(std::move(occupancyLevels), m_shiftPerLevel);
  m_logical = leaf.physicalRange();
  m_physicalDiagonal = leaf.diagonalOf(m_logical);
  m_homing.physicalDiagonal = m_physicalDiagonal;
  m_levelObjects.assign(m_levels.size(), 0);
  m_levelOccupied.assign(m_levels.size(), 0);
  m_levelReferences.assign(m_levels.size(), 0);
  m_topOccupied = -1;
  m_hasLattice = true;
}

void WrappedGrid::build(const SceneGeometry& geometry) {
  m_geometry = &geometry;
  m_home.assign(geometry.idCapacity(), -1);
  m_homeRange.assign(geometry.idCapacity(), CellRange{});
  m_outside.assign(geometry.idCapacity(), 0);
  m_objectCount = 0;
  m_heldIdsXor = 0;
  m_rebuilds = 0;
  m_bricks.reset();
  const std::vector<GeometryId> ids = geometry.liveIds();
  setUpLevels(geometry.sceneBounds(), ids);
  m_hasLattice = !ids.empty();
  for (GeometryId id : ids) placeObject(id, locate(id), false);
  finishBricks();
}

void WrappedGrid::insert(GeometryId id) {
  if (!m_hasLattice) setUpLevels(m_geometry->bounds(id), std::span(&id, 1));
  const Placement at = locate(id);
  bool grew;
  if (inBrick(id) && belongsInBrick(at) && m_bricks.brick(m_bricks.brickOf(id)).key == at.leafRange.lo) {
    // Moved within its brick: refit it there.
    writeBrick(m_bricks.refit(id, m_geometry->bounds(id)));
    m_homeRange[id] = at.range;
    m_outside[id] = at.outside;
    grew = extendLogical(at.leafRange);
  } else if (homeLevel(id) == at.level && sameRange(m_homeRange[id], at.range) && !inBrick(id)) {
    // Moved within its cells (a drag's small steps): the lists hold what a
    // remove and insert would write, only the outside tag may change.
    if (m_outside[id] != std::uint8_t(at.outside)) {
      m_cells.setOutside(id, at.outside);
      m_outside[id] = at.outside;
    }
    grew = extendLogical(at.leafRange);
  } else {
    if (homeLevel(id) >= 0) unplace(id);  // inserted twice: treat as a move
    grew = place(id, at);
  }
  rebuildIfStretched(grew);
  // Cells emptied since the last flush (by this move, or by a remove before
  // this insert) and not refilled by it.
  flushEmptied();
  // After a rebuild: its cells in the new lattice; in a brick, the brick's.
  m_lastInsertCells = inBrick(id) ? m_cells.refsOfBrick(m_bricks.brickOf(id)).size() : m_cells.cellsOf(id);
}

void WrappedGrid::update(GeometryId id) { insert(id); }

void WrappedGrid::remove(GeometryId id) {
  if (homeLevel(id) >= 0) unplace(id);
}

void WrappedGrid::countHome(int level, int delta) {
  std::uint64_t& count = m_levelObjects[std::size_t(level)];
  count += std::uint64_t(std::int64_t(delta));
  // The top moves up with an arrival above it, down past emptied levels.
  if (delta > 0)
    m_topOccupied = std::max(m_topOccupied, level);
  else if (count == 0 && level == m_topOccupied)
    while (m_topOccupied >= 0 && m_levelObjects[std::size_t(m_topOccupied)] == 0) --m_topOccupied;
}

WrappedGrid::Placement WrappedGrid::locate(GeometryId id) const {
  const Aabb& box = m_geometry->bounds(id);
  Placement at;
  at.leafRange = m_levels[0].cellsOverlapping(box);
  at.level = at.leafRange.isEmpty() ? 0 : hgrid::homeLevel(m_homing, m_levels[0], box, at.leafRange);
  at.range = at.leafRange.shifted(m_shiftPerLevel * at.level);
  at.outside = !at.leafRange.isEmpty() && !m_levels[0].physicalRange().contains(at.leafRange);
  return at;
}

void WrappedGrid::recordHome(GeometryId id, const Placement& at) {
  if (m_home.size() <= id) {
    m_home.resize(std::size_t(id) + 1, -1);
    m_homeRange.resize(std::size_t(id) + 1);
    m_outside.resize(std::size_t(id) + 1, 0);
  }
  m_home[id] = std::int8_t(at.level);
  m_homeRange[id] = at.range;
  m_outside[id] = at.outside;
  ++m_objectCount;
  m_heldIdsXor ^= id;
  countHome(at.level, +1);
}

void WrappedGrid::forgetHome(GeometryId id) {
  countHome(m_home[id], -1);
  m_home[id] = -1;
  m_homeRange[id] = {};
  m_outside[id] = 0;
  --m_objectCount;
  m_heldIdsXor ^= id;
}

bool WrappedGrid::place(GeometryId id, const Placement& at) {
  recordHome(id, at);
  std::uint64_t& occupied = m_levelOccupied[std::size_t(at.level)];
  forEachPhysicalCell(at.level, at.range, [&](std::uint32_t cell) {
    occupied += m_cells.cell(cell).empty();
    m_cells.add(id, cell, at.outside);
    m_occupied.set(cell);
  });
  m_levelReferences[std::size_t(at.level)] += m_cells.cellsOf(id);
  if (const std::uint32_t b = strayBrickOf(id); b != GridBricks::kNone) m_bricks.addStray(b);
  return extendLogical(at.leafRange);
}

bool WrappedGrid::extendLogical(const CellRange& leafRange) {
  if (leafRange.isEmpty() || m_logical.contains(leafRange)) return false;
  m_logical.extend(leafRange);
  return true;
}

void WrappedGrid::unplace(GeometryId id) {
  if (inBrick(id)) return unplaceFromBrick(id);
  if (const std::uint32_t b = strayBrickOf(id); b != GridBricks::kNone) m_bricks.removeStray(b);
  const std::size_t home = std::size_t(m_home[id]);
  m_levelReferences[home] -= m_cells.cellsOf(id);
  m_cells.removeAll(id, [&](std::uint32_t emptied) {
    m_occupied.clearLater(emptied);
    --m_levelOccupied[home];
  });
  forgetHome(id);
}

void WrappedGrid::verify() const {
  m_cells.verify();
  if (!m_hasLattice) {
    HGRID_CHECK(m_objectCount == 0, m_objectCount << " objects and no lattice");
    return;
  }
  m_occupied.verify([&](std::uint32_t cell) { return m_cells.cell(cell).empty(); });
  const std::size_t levels = m_levels.size();
  std::vector<std::uint64_t> objects(levels, 0), occupied(levels, 0), references(levels, 0);
  std::size_t held = 0;
  GeometryId heldXor = 0;
  std::vector<std::uint32_t> expected, actual;
  for (GeometryId id = 0; id < m_home.size(); ++id) {
    if (m_home[id] < 0) {
      HGRID_CHECK(m_cells.cellsOf(id) == 0, "object " << id << " is not held but has " << m_cells.cellsOf(id) << " entries");
      continue;
    }
    ++held;
    heldXor ^= id;
    HGRID_CHECK(m_geometry->alive(id), "the grid holds removed object " << id);
    const Placement at = locate(id);
    HGRID_CHECK(at.level == m_home[id] && sameRange(at.range, m_homeRange[id]) && at.outside == bool(m_outside[id]),
                "object " << id << " is at level " << int(m_home[id]) << ", its bounds say level " << at.level
                          << (at.outside == bool(m_outside[id]) ? "" : ", and its outside tag is stale"));
    HGRID_CHECK(at.leafRange.isEmpty() || m_logical.contains(at.leafRange),
                "the logical box does not contain object " << id);
    ++objects[std::size_t(at.level)];
    if (inBrick(id)) {
      HGRID_CHECK(belongsInBrick(at), "object " << id << " is in a brick but not at the leaf level");
      HGRID_CHECK(m_cells.cellsOf(id) == 0 && m_bricks.brick(m_bricks.brickOf(id)).key == at.leafRange.lo,
                  "object " << id << " is in a brick but not in the brick of its low corner's cell, or in cells too");
      continue;
    }
    expected.clear();
    forEachPhysicalCell(at.level, at.range, [&](std::uint32_t cell) { expected.push_back(cell); });
    actual.clear();
    for (const CellRef& ref : m_cells.refsOf(id)) {
      actual.push_back(ref.cell);
      HGRID_CHECK(m_cells.cell(ref.cell)[ref.slot].outside == m_outside[id],
                  "object " << id << "'s entry in cell " << ref.cell << " has a stale outside tag");
    }
    std::ranges::sort(expected);
    std::ranges::sort(actual);
    HGRID_CHECK(expected == actual, "object " << id << " is in " << actual.size() << " cells, its range has "
                                              << expected.size() << " (or other ones)");
  }
  HGRID_CHECK(held == m_objectCount && held == m_geometry->liveCount(),
              held << " objects held, " << m_objectCount << " counted, " << m_geometry->liveCount() << " live");
  HGRID_CHECK(heldXor == m_heldIdsXor, "the held ids xor to " << heldXor << ", the grid keeps " << m_heldIdsXor);
  verifyBricks();
  int top = -1;
  for (std::size_t l = 0; l < levels; ++l) {
    for (std::uint32_t c = m_levelStart[l]; c < m_levelStart[l + 1]; ++c) {
      occupied[l] += !m_cells.cell(c).empty();
      references[l] += m_cells.cell(c).size();
    }
    HGRID_CHECK(objects[l] == m_levelObjects[l] && occupied[l] == m_levelOccupied[l] &&
                    references[l] == m_levelReferences[l],
                "level " << l << " counts " << m_levelObjects[l] << " objects, " << m_levelOccupied[l]
                         << " occupied cells, " << m_levelReferences[l] << " entries; a recount gives " << objects[l]
                         << ", " << occupied[l] << ", " << references[l]);
    if (objects[l] != 0) top = int(l);
  }
  HGRID_CHECK(top == m_topOccupied, "the top occupied level is " << m_topOccupied << ", a recount gives " << top);
}

double WrappedGrid::logicalOverPhysicalDiagonal() const {
  if (!m_hasLattice) return 1.0;
  return m_levels[0].diagonalOf(m_logical) / m_physicalDiagonal;
}

bool WrappedGrid::isOutside(GeometryId id) const { return id < m_outside.size() && m_outside[id]; }

void WrappedGrid::rebuildIfStretched(bool logicalGrew) {
  // The ratio is 1 after setUpLevels and changes only when the logical box
  // grows: without growth it cannot have crossed a threshold of 1 or more.
  if (!logicalGrew && m_config.rebuildThreshold >= 1.0f) return;
  if (logicalOverPhysicalDiagonal() > double(m_config.rebuildThreshold)) {
    rebuild();
    ++m_rebuilds;
  }
}

void WrappedGrid::rebuild() {
  // Re-home the objects held now over their current bounds.
  std::vector<GeometryId> ids;
  ids.reserve(m_objectCount);
  Aabb bounds;
  for (GeometryId id = 0; id < m_home.size(); ++id) {
    if (m_home[id] < 0) continue;
    ids.push_back(id);
    bounds.extend(m_geometry->bounds(id));
    m_home[id] = -1;
  }
  m_objectCount = 0;
  m_heldIdsXor = 0;
  m_bricks.reset();
  setUpLevels(bounds, ids);
  for (GeometryId id : ids) placeObject(id, locate(id), false);
  finishBricks();
}

// The traversal of both grids: the 3D-DDA over the leaf cells of the logical
// box, and for each leaf the level cells of Fig. 2. test(id) -> bool (stop)
// is called once per candidate object, testBrick(brick) -> bool (stop) once
// per brick; done(exitT) -> bool after each leaf.
template <bool kCount, class TestObject, class TestBrick, class Done>
void WrappedGrid::walk(const Ray& ray, TestObject&& test, TestBrick&& testBrick, Done&& done,
                       TraversalCounters* counters) const {
  RayMailbox<kCount> mailbox(counters);
  const int top = m_topOccupied;
  const unsigned lowBits = (1u << m_shiftPerLevel) - 1u;

  // Test the objects of the level-l cell above a leaf that may meet the ray
  // there; true when test() asked to stop. `occupied` says whether the cell
  // holds anything.
  const auto visitLevelCell = [&](int l, const glm::ivec3& leaf, bool& occupied) {
    const LevelCellIndex::Cell cell = m_levelCells.at(l, leaf);
    if constexpr (kCount) ++counters->cellsVisited;
    occupied = m_occupied.test(cell.index);
    if (!occupied) return false;
    for (const CellEntry& entry : m_cells.cell(cell.index)) {
      // Fig. 1: an outside object only where its logical cells are; an
      // inside one only inside the physical box. A brick alike.
      if (entry.brick) {
        const GridBrick& brick = m_bricks.brick(entry.id);
        if (entry.outside ? !brick.range.contains(cell.logical) : !cell.insidePhysical) continue;
        if (mailbox.testedBefore(brickMailboxKey(entry.id))) continue;
        if (testBrick(brick)) return true;
        continue;
      }
      if (entry.outside ? !m_homeRange[entry.id].contains(cell.logical) : !cell.insidePhysical) continue;
      if (mailbox.testedBefore(entry.id)) continue;
      if (test(entry.id)) return true;
    }
    return false;
  };

  bool started = false;
  glm::ivec3 previous(0);
  walkGridCells(m_levels[0], m_logical, ray, [&](const DdaCell& c) {
    // Fig. 2: after a step along an axis, level l+1's cell changed only if
    // the low bits of the new index (positive step) or of the previous one
    // (negative step) are zero up to that level. The first cell visits all;
    // after a jump over empty space, the levels whose cell differs from the
    // one before the jump.
    if constexpr (kCount) ++counters->leafSteps;
    const bool jumped = c.axis < 0 && started;
    unsigned changed = c.axis < 0 ? 0u : unsigned(c.step > 0 ? c.cell[c.axis] : c.cell[c.axis] + 1);
    bool leafOccupied = false;
    for (int l = 0; l <= top; ++l) {
      bool occupied = false;
      if (m_levelObjects[std::size_t(l)] != 0 && visitLevelCell(l, c.cell, occupied)) return DdaAction::stop();
      if (l == 0) leafOccupied = occupied;
      if (c.axis >= 0) {
        if (changed & lowBits) break;
        changed >>= m_shiftPerLevel;
      } else if (jumped) {
        const int above = m_shiftPerLevel * (l + 1);
        if ((previous >> above) == (c.cell >> above)) break;
      }
    }
    started = true;
    previous = c.cell;
    if (done(c.exitT)) return DdaAction::stop();
    // Empty space: the highest ancestor with nothing occupied below it has
    // had its own objects (and those of the levels above) tested here, and
    // no cell under it holds anything, so the walk may jump past it. An
    // occupied leaf is counted below every ancestor: no jump.
    int skipLevel = 0;
    if (m_config.skipEmptySpace && m_occupied.hasCountsAbove() && !leafOccupied)
      for (int l = 1; l < int(m_levels.size()); ++l) {
        if (m_occupied.occupiedBelow(m_levelCells.at(l, c.cell).index) != 0) break;
        skipLevel = l;
      }
    return skipLevel > 0 ? DdaAction::skip(m_shiftPerLevel * skipLevel) : DdaAction::next();
  });
}

bool WrappedGrid::intersect(const Ray& r, Hit& hit, TraversalCounters* counters) const {
  if (m_objectCount == 0) return false;
  if (const GeometryId lone = loneObject(); lone != kInvalidGeometry && counters == nullptr)
    return intersectLone(lone, r, hit);
  return dispatchCounting(counters, [&]<bool kCount>() { return closestHit<kCount>(r, hit, counters); });
}

template <bool kCount>
bool WrappedGrid::closestHit(const Ray& r, Hit& hit, TraversalCounters* counters) const {
  const TraceRay ray(r);
  const WideRay wide(ray);
  ClosestHitSearch<kCount> search(*m_geometry, ray, counters);
  walk<kCount>(
      r,
      [&](GeometryId id) {
        search.test(id);
        return false;
      },
      [&](const GridBrick& brick) {
        closestInBrick(brick, ray, wide, search);
        return false;
      },
      // Every object overlapping a leaf visited so far has been tested over
      // the whole ray: a hit before this leaf's exit cannot be beaten.
      [&](double exitT) { return search.found() && double(search.best()) <= exitT; }, counters);
  if (search.found()) hit = search.hit();
  return search.found();
}

bool WrappedGrid::occluded(const Ray& r) const {
  if (m_objectCount == 0) return false;
  if (const GeometryId lone = loneObject(); lone != kInvalidGeometry) return occludedLone(lone, r);
  const TraceRay ray(r);
  const WideRay wide(ray);
  AnyHitSearch search(*m_geometry, ray);
  walk<false>(
      r, [&](GeometryId id) { return search.test(id); },
      [&](const GridBrick& brick) { return blockedInBrick(brick, ray, wide, search); },
      [&](double) { return search.blocked(); }, nullptr);
  return search.blocked();
}

AccelStats WrappedGrid::stats() const {
  AccelStats s;
  s.objects = m_objectCount;
  s.cells = m_cells.cellCount();
  s.references = m_cells.references();
  s.memoryBytes = m_cells.memoryBytes() + m_occupied.memoryBytes() + m_bricks.memoryBytes() +
                  m_home.capacity() * sizeof(std::int8_t) +
                  m_homeRange.capacity() * sizeof(CellRange) + m_outside.capacity() * sizeof(std::uint8_t) +
                  m_levels.capacity() * sizeof(GridLattice) + m_levelStart.capacity() * sizeof(std::uint32_t);
  s.rebuilds = m_rebuilds;
  m_bricks.forEachBrick([&](std::uint32_t, const GridBrick& brick) {
    ++s.bricks;
    s.brickObjects += brick.live;
    s.largestBrick = std::max<std::uint64_t>(s.largestBrick, brick.live);
  });
  s.logicalOverPhysicalDiagonal = float(logicalOverPhysicalDiagonal());
  for (std::size_t l = 0; l < m_levels.size(); ++l) {
    LevelStats level;
    level.level = int(l);
    level.cells = m_levels[l].cellCount();
    for (std::uint32_t c = m_levelStart[l]; c < m_levelStart[l + 1]; ++c) {
      const std::size_t refs = m_cells.cell(c).size();
      level.occupiedCells += refs > 0;
      level.references += refs;
    }
    level.objects = m_levelObjects[l];
    level.cellSize = longestCellEdge(m_levels[l]);
    s.levels.push_back(level);
  }
  return s;
}

std::vector<LevelStats> WrappedGrid::levelStats() const {
  std::vector<LevelStats> levels(m_levels.size());
  for (std::size_t l = 0; l < m_levels.size(); ++l)
    levels[l] = {.level = int(l),
                 .cells = m_levels[l].cellCount(),
                 .occupiedCells = m_levelOccupied[l],
                 .references = m_levelReferences[l],
                 .objects = m_levelObjects[l],
                 .cellSize = longestCellEdge(m_levels[l])};
  return levels;
}

GridOverlay WrappedGrid::overlay(std::size_t cellCapPerLevel, std::optional<GeometryId> selected) const {
  GridOverlay out;
  if (!m_hasLattice) return out;  // the placeholder lattice covers no object
  out.physical = physicalBounds();
  out.logical = logicalBounds();
  // Occupied means a non-empty list, as stats() counts: a set occupancy bit
  // may still wait for the flush over an emptied cell.
  for (int l = 0; l < levelCount(); ++l) {
    const std::uint32_t start = m_levelStart[std::size_t(l)];
    out.levels.push_back(overlayLevel(m_levels[std::size_t(l)], l, cellCapPerLevel,
                                      [&](std::uint32_t c) { return !m_cells.cell(start + c).empty(); }));
  }
  const int home = selected ? homeLevel(*selected) : -1;
  if (home < 0) return out;
  // The object's entries name each physical cell it was written to once
  // (forEachPhysicalCell), the wrapped cells of an outside object included.
  out.selectedLevel = home;
  // An object in a brick is reached through the brick's cells.
  std::vector<std::uint32_t> cells;
  const std::span<const CellRef> refs =
      inBrick(*selected) ? m_cells.refsOfBrick(m_bricks.brickOf(*selected)) : m_cells.refsOf(*selected);
  for (const CellRef& ref : refs) cells.push_back(ref.cell - m_levelStart[std::size_t(home)]);
  out.levels[std::size_t(home)].selectedCells = cellBoundsInOrder(m_levels[std::size_t(home)], std::move(cells));
  return out;
}

}  // namespace hgrid
