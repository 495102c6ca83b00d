// The hierarchical grid's bricks (grid_bricks.h): where the leaf level's
// objects go when bricks are on, and how a brick is kept in the cells.
//
// A brick is written, as one entry, to the physical cells of the logical
// leaf cells its bounds overlap, with the outside tag an object of those
// bounds would have, so the walk filters its entries as it filters an
// object's (Fig. 1). Its members' logical cells lie in that range, and the
// logical box contains them all (each member's extended it when it came),
// so a ray that reaches a member's cells reaches the brick there.
#include <algorithm>
#include <unordered_map>
#include <vector>

#include "accel/grid/wrapped_grid.h"

namespace hgrid {

bool WrappedGrid::placeInBrick(GeometryId id, const Placement& at, bool write) {
  recordHome(id, at);
  const std::uint32_t b = m_bricks.add(id, at.leafRange.lo, m_geometry->bounds(id));
  if (write) writeBrick(b);
  return extendLogical(at.leafRange);
}

void WrappedGrid::unplaceFromBrick(GeometryId id) {
  const std::uint32_t b = m_bricks.remove(id);
  if (m_bricks.brick(b).live == 0) {
    eraseBrick(b);
    m_bricks.release(b);
  }
  forgetHome(id);
}

void WrappedGrid::writeBrick(std::uint32_t b) {
  GridBrick& brick = m_bricks.brick(b);
  const CellRange range = m_levels[0].cellsOverlapping(brick.bounds);
  if (!brick.range.isEmpty()) {
    if (brick.range.lo == range.lo && brick.range.hi == range.hi) return;
    eraseBrick(b);
  }
  brick.range = range;
  brick.outside = !m_levels[0].physicalRange().contains(range);
  std::uint64_t& occupied = m_levelOccupied[0];
  forEachPhysicalCell(0, range, [&](std::uint32_t cell) {
    occupied += m_cells.cell(cell).empty();
    m_cells.addBrick(b, cell, brick.outside);
    m_occupied.set(cell);
  });
  m_levelReferences[0] += m_cells.refsOfBrick(b).size();
}

void WrappedGrid::eraseBrick(std::uint32_t b) {
  m_levelReferences[0] -= m_cells.refsOfBrick(b).size();
  m_cells.removeBrick(b, [&](std::uint32_t emptied) {
    m_occupied.clearLater(emptied);
    --m_levelOccupied[0];
  });
  m_bricks.brick(b).range = {};
}

void WrappedGrid::finishBricks() {
  for (std::uint32_t b : m_bricks.takeEdited()) {
    if (m_bricks.brick(b).live == 0) continue;
    m_bricks.rebuild(b, *m_geometry);
    writeBrick(b);
  }
}

void WrappedGrid::rebuildEditedBricks() {
  for (std::uint32_t b : m_bricks.takeEdited()) {
    const GridBrick& brick = m_bricks.brick(b);
    if (brick.live == 0 || !brick.needsRebuild()) continue;
    absorbStrays(b);
    // Its bounds shrink to its live members': it may leave cells.
    m_bricks.rebuild(b, *m_geometry);
    writeBrick(b);
  }
}

std::uint32_t WrappedGrid::strayBrickOf(GeometryId id) const {
  if (!m_config.bricks || m_home[id] != 0 || m_homeRange[id].isEmpty()) return GridBricks::kNone;
  return m_bricks.find(m_homeRange[id].lo);
}

void WrappedGrid::absorbStrays(std::uint32_t b) {
  if (m_bricks.brick(b).strays == 0) return;
  // A stray is in the cells of its logical range, so in its key's physical cell.
  const glm::ivec3 key = m_bricks.brick(b).key;
  std::vector<GeometryId> strays;
  for (const CellEntry& entry : m_cells.cell(m_levelCells.ofLogical(0, key).index))
    if (!entry.brick && strayBrickOf(entry.id) == b) strays.push_back(entry.id);
  for (GeometryId id : strays) {
    unplace(id);
    placeInBrick(id, locate(id), false);
  }
  HGRID_DCHECK(m_bricks.brick(b).strays == 0, "brick " << b << " keeps " << m_bricks.brick(b).strays << " strays");
}

void WrappedGrid::verifyBricks() const {
  m_bricks.verify(*m_geometry);
  std::unordered_map<std::uint32_t, std::uint32_t> strays;
  for (GeometryId id = 0; id < m_home.size(); ++id)
    if (m_home[id] >= 0 && !inBrick(id))
      if (const std::uint32_t b = strayBrickOf(id); b != GridBricks::kNone) ++strays[b];
  m_bricks.forEachBrick([&](std::uint32_t b, const GridBrick& brick) {
    const auto counted = strays.find(b);
    HGRID_CHECK(brick.strays == (counted == strays.end() ? 0u : counted->second),
                "brick " << b << " counts " << brick.strays << " strays, the cells hold "
                         << (counted == strays.end() ? 0u : counted->second));
  });
  HGRID_CHECK(m_config.bricks || m_bricks.empty(), "a grid without bricks holds " << m_bricks.count());
  std::vector<std::uint32_t> expected, actual;
  m_bricks.forEachBrick([&](std::uint32_t b, const GridBrick& brick) {
    const CellRange range = m_levels[0].cellsOverlapping(brick.bounds);
    HGRID_CHECK(range.lo == brick.range.lo && range.hi == brick.range.hi,
                "brick " << b << " is written to other cells than its bounds overlap");
    HGRID_CHECK(brick.outside == !m_levels[0].physicalRange().contains(range) && m_logical.contains(range),
                "brick " << b << "'s outside tag is stale, or the logical box does not contain it");
    expected.clear();
    forEachPhysicalCell(0, range, [&](std::uint32_t cell) { expected.push_back(cell); });
    actual.clear();
    for (const CellRef& ref : m_cells.refsOfBrick(b)) {
      actual.push_back(ref.cell);
      HGRID_CHECK(m_cells.cell(ref.cell)[ref.slot].outside == brick.outside,
                  "brick " << b << "'s entry in cell " << ref.cell << " has a stale outside tag");
    }
    std::ranges::sort(expected);
    std::ranges::sort(actual);
    HGRID_CHECK(expected == actual, "brick " << b << " is in " << actual.size() << " cells, its range has "
                                             << expected.size() << " (or other ones)");
  });
}

}  // namespace hgrid
