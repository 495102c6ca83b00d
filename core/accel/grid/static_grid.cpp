#include "accel/grid/static_grid.h"

#include <algorithm>
#include <span>

#include "accel/grid/grid_dda.h"
#include "accel/grid/grid_overlay.h"
#include "accel/grid/ray_mailbox.h"

namespace hgrid {

namespace {
constexpr std::size_t kMaxStaticCells = std::size_t(1) << 24;  // 64 MiB of offsets
// References (4 bytes each) beyond this halve the resolution; also keeps the
// 32-bit offsets from overflowing.
constexpr std::uint64_t kMaxStaticReferences = std::uint64_t(1) << 28;
}  // namespace

void StaticGrid::build(const SceneGeometry& geometry) {
  m_geometry = &geometry;
  m_held.assign(geometry.idCapacity(), 0);
  m_heldCount = 0;
  for (GeometryId id : geometry.liveIds()) hold(id, true);
  m_lastInserted = kInvalidGeometry;
  rebuild();
}

void StaticGrid::hold(GeometryId id, bool held) {
  if (m_held.size() <= id) m_held.resize(std::size_t(id) + 1, 0);
  if (bool(m_held[id]) == held) return;
  m_held[id] = held;
  if (held)
    ++m_heldCount;
  else
    --m_heldCount;
}

void StaticGrid::insert(GeometryId id) {
  hold(id, true);
  m_lastInserted = id;
  m_lastInsertCells = 0;
  m_dirty = true;
}

void StaticGrid::remove(GeometryId id) {
  hold(id, false);
  m_dirty = true;
}

void StaticGrid::update(GeometryId id) { insert(id); }

void StaticGrid::commit() {
  if (m_dirty) rebuild();
}

void StaticGrid::rebuild() {
  m_dirty = false;
  std::vector<GeometryId> ids;
  ids.reserve(m_heldCount);
  Aabb bounds;
  for (GeometryId id = 0; id < m_held.size(); ++id) {
    if (!m_held[id]) continue;
    ids.push_back(id);
    bounds.extend(m_geometry->bounds(id));
  }
  m_objectCount = ids.size();

  // The cells of every object. Offsets are 32-bit: a resolution whose
  // references would not fit is halved until they do.
  std::vector<CellRange> ranges(ids.size());
  int resolution = m_settings.resolution;
  for (;;) {
    m_lattice = fitLattice(bounds, {.longestAxisCells = resolution,
                                    .objectCount = ids.size(),
                                    .maxCells = kMaxStaticCells});
    const CellRange physical = m_lattice.physicalRange();
    std::uint64_t references = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      CellRange r = m_lattice.cellsOverlapping(m_geometry->bounds(ids[i]));
      if (!r.isEmpty()) r = {glm::clamp(r.lo, physical.lo, physical.hi), glm::clamp(r.hi, physical.lo, physical.hi)};
      ranges[i] = r;
      references += r.cellCount();
    }
    const int longest = std::max({m_lattice.resolution().x, m_lattice.resolution().y, m_lattice.resolution().z});
    if (references <= kMaxStaticReferences || longest <= 1) break;
    resolution = std::max(1, longest / 2);
  }

  // Counting sort of the references by cell: count, prefix sum, fill.
  m_cellStart.assign(m_lattice.cellCount() + 1, 0);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const CellRange& r = ranges[i];
    if (ids[i] == m_lastInserted) m_lastInsertCells = r.cellCount();
    for (int z = r.lo.z; z <= r.hi.z; ++z)
      for (int y = r.lo.y; y <= r.hi.y; ++y)
        for (int x = r.lo.x; x <= r.hi.x; ++x) ++m_cellStart[m_lattice.linearIndex({x, y, z}) + 1];
  }
  for (std::size_t c = 1; c < m_cellStart.size(); ++c) m_cellStart[c] += m_cellStart[c - 1];
  m_objectIds.assign(m_cellStart.back(), kInvalidGeometry);
  std::vector<std::uint32_t> fill(m_cellStart.begin(), m_cellStart.end() - 1);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const CellRange& r = ranges[i];
    for (int z = r.lo.z; z <= r.hi.z; ++z)
      for (int y = r.lo.y; y <= r.hi.y; ++y)
        for (int x = r.lo.x; x <= r.hi.x; ++x) m_objectIds[fill[m_lattice.linearIndex({x, y, z})]++] = ids[i];
  }
  m_level = countLevel();
}

bool StaticGrid::intersect(const Ray& r, Hit& hit, TraversalCounters* counters) const {
  if (m_objectIds.empty()) return false;
  return dispatchCounting(counters, [&]<bool kCount>() { return closestHit<kCount>(r, hit, counters); });
}

template <bool kCount>
bool StaticGrid::closestHit(const Ray& r, Hit& hit, TraversalCounters* counters) const {
  const TraceRay ray(r);
  ClosestHitSearch<kCount> search(*m_geometry, ray, counters);
  RayMailbox<kCount> mailbox(counters);
  walkGridCells(m_lattice, m_lattice.physicalRange(), r, [&](const DdaCell& c) {
    if constexpr (kCount) {
      ++counters->cellsVisited;
      ++counters->leafSteps;
    }
    const std::uint32_t cell = m_lattice.linearIndex(c.cell);
    for (std::uint32_t i = m_cellStart[cell], end = m_cellStart[cell + 1]; i < end; ++i)
      if (!mailbox.testedBefore(m_objectIds[i])) search.test(m_objectIds[i]);
    // Every cell up to here has been searched: nothing closer can follow.
    return search.found() && double(search.best()) <= c.exitT;
  });
  if (search.found()) hit = search.hit();
  return search.found();
}

bool StaticGrid::occluded(const Ray& r) const {
  if (m_objectIds.empty()) return false;
  const TraceRay ray(r);
  AnyHitSearch search(*m_geometry, ray);
  RayMailbox<> mailbox;
  walkGridCells(m_lattice, m_lattice.physicalRange(), r, [&](const DdaCell& c) {
    const std::uint32_t cell = m_lattice.linearIndex(c.cell);
    for (std::uint32_t i = m_cellStart[cell], end = m_cellStart[cell + 1]; i < end; ++i) {
      const GeometryId id = m_objectIds[i];
      if (!mailbox.testedBefore(id) && search.test(id)) return true;
    }
    return search.blocked();
  });
  return search.blocked();
}

AccelStats StaticGrid::stats() const {
  AccelStats s;
  s.objects = m_objectCount;
  s.cells = m_lattice.cellCount();
  s.references = m_objectIds.size();
  s.memoryBytes = m_cellStart.capacity() * sizeof(std::uint32_t) + m_objectIds.capacity() * sizeof(GeometryId) +
                  m_held.capacity() * sizeof(std::uint8_t);
  s.levels.push_back(countLevel());
  return s;
}

LevelStats StaticGrid::countLevel() const {
  LevelStats level;
  level.cells = m_lattice.cellCount();
  for (std::size_t c = 0; c + 1 < m_cellStart.size(); ++c) level.occupiedCells += m_cellStart[c + 1] > m_cellStart[c];
  level.references = m_objectIds.size();
  level.objects = m_objectCount;
  level.cellSize = longestCellEdge(m_lattice);
  return level;
}

std::optional<GridOverlay> StaticGrid::overlay(std::size_t cellCapPerLevel, std::optional<GeometryId> selected) const {
  GridOverlay out;
  if (m_objectCount == 0) return out;  // the lattice was fitted to no object
  out.physical = m_lattice.boundsOf(m_lattice.physicalRange());
  out.logical = out.physical;
  out.levels.push_back(overlayLevel(m_lattice, 0, cellCapPerLevel,
                                    [&](std::uint32_t c) { return m_cellStart[c + 1] > m_cellStart[c]; }));
  if (!selected || *selected >= m_held.size() || !m_held[*selected]) return out;
  // The cells whose lists hold the object (clamped to the box at the build).
  out.selectedLevel = 0;
  std::vector<std::uint32_t> cells;
  for (std::uint32_t c = 0; c + 1 < m_cellStart.size(); ++c) {
    const std::span<const GeometryId> list(m_objectIds.data() + m_cellStart[c], m_cellStart[c + 1] - m_cellStart[c]);
    if (std::ranges::find(list, *selected) != list.end()) cells.push_back(c);
  }
  out.levels[0].selectedCells = cellBoundsInOrder(m_lattice, std::move(cells));
  return out;
}

}  // namespace hgrid
