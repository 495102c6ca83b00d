// The engine shared by the interactive grid (paper, section 3) and the
// hierarchical grid (section 4): a stack of wrap-around grid levels over one
// physical box. Level 0 is the leaf lattice; level l has max(1, N_a / b^l)
// cells of size leaf_a * b^l per axis. The interactive grid is this engine
// with a single level, every object written to all the cells it overlaps.
//
// What both share, as the paper describes them:
//  * wrap-around: an object outside the physical box is written to the
//    physical cells its LOGICAL cells map to (floor-mod per axis), and rays
//    wrap the same way;
//  * a logical bounding box, aligned to the leaf lattice, grown to contain
//    every object and never shrunk; rays walk it with the 3D-DDA;
//  * outside tags: a ray in logical cell A tests an outside-tagged object only
//    if A lies in the object's logical cell range, and an inside object only
//    if A lies in the physical range (Fig. 1);
//  * a rebuild (new physical box = scene bounds, logical = physical) as soon
//    as an insert or update makes logical diagonal / physical diagonal exceed
//    the threshold; it is checked on insert and update, not in commit();
//  * per-cell lists with back-references (cell_lists.h), so removal costs the
//    object's cells; an update that lands on the same cells as before keeps
//    its entries and at most retags them.
// The hierarchical part: each object lives at one level, chosen from the grid
// diagonal / object diagonal ratio and raised until no axis extent exceeds
// the cell, so it touches at most 2 cells per axis (k - 1 cells and k per
// axis with cellsPerAxis = k, ours); traversal visits, for each
// leaf cell of the DDA, the ancestors that changed with the last step (the
// bitmask walk of Fig. 2), up to the highest level holding any object.
// Beyond the paper, the walk jumps over any cell with nothing below it
// (skipEmptySpace), so empty space costs one step per empty ancestor rather
// than one per leaf; and an object alone in the grid (a mesh imported as one
// instance) is tested directly, without the walk (wrapped_grid_lone.cpp).
// With bricks on (also beyond the paper), the leaf level's objects live in
// small BVHs, one per leaf cell, written to the cells as one entry each; an
// object an edit placed waits in the leaf cells until its brick's next
// rebuild (grid_bricks.h, wrapped_grid_bricks.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "accel/accelerator.h"
#include "accel/grid/cell_lists.h"
#include "accel/grid/cell_occupancy.h"
#include "accel/grid/grid_bricks.h"
#include "accel/grid/grid_homing.h"
#include "accel/grid/grid_lattice.h"
#include "accel/ray_packet.h"
#include "accel/grid/level_cell_index.h"
#include "base/check.h"

namespace hgrid {

struct WrappedGridConfig {
  bool hierarchical = false;  // false: the interactive grid (one level)
  int branching = 2;          // hierarchical: cells per axis per level step, 2 or 4
  int maxLevels = 0;          // hierarchical: 0 = until the root has one cell per axis
  // Leaf cells along the longest axis; 0 = automatic: the hierarchical
  // grid's from the cost model (grid_cost_model.h), the interactive grid's
  // from the objects per cell (grid_lattice.h).
  int resolution = 0;
  float rebuildThreshold = 2.0f;
  // Hierarchical: step over a cell with nothing occupied below it at once
  // (cell_occupancy.h). Not in the paper, whose walk visits every leaf; off,
  // the traversal is exactly Fig. 2's.
  bool skipEmptySpace = true;
  // Hierarchical: the most cells per axis an object may overlap at its home
  // level, 2 to 4 (AccelSettings::cellsPerAxis). 2 is the paper's rule; at k
  // the home is the finest level whose cells are at least 1/(k-1) of the
  // object's extent, which cuts the rays that meet its cells without
  // reaching it, at up to k^3 cells written.
  int cellsPerAxis = 2;
  // Hierarchical: the leaf level's objects in bricks, small BVHs written to
  // the cells as one entry each (grid_bricks.h); the cost model then picks
  // the leaf resolution for bricks. Off, the grid is the paper's.
  bool bricks = false;
};

class WrappedGrid {
 public:
  explicit WrappedGrid(const WrappedGridConfig& config);

  void build(const SceneGeometry& geometry);
  void insert(GeometryId id);
  void remove(GeometryId id);
  void update(GeometryId id);
  // With HGRID_DCHECK on (tests, Debug, sanitizers), also verify().
  void commit() {
    if (m_config.bricks) rebuildEditedBricks();
    flushEmptied();
    if (debugChecksEnabled()) verify();
  }

  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters) const;
  bool occluded(const Ray& ray) const;
  // The batch queries for coherent rays, in packets (wrapped_grid_packets.cpp);
  // each answer is intersect()'s / occluded()'s for that ray.
  // With counters, also what the packets cost (their single rays' walks too).
  void intersectPackets(std::span<const Ray> rays, std::span<Hit> hits, TraversalCounters* counters = nullptr) const;
  void occludedPackets(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const;
  AccelStats stats() const;  // O(cells): counts the lists afresh
  // Accelerator::verify: the lists and their back-references, the occupancy
  // bits and counts, the per-level counts, and every object at the level
  // and in exactly the cells its current bounds give it.
  void verify() const;
  std::vector<LevelStats> levelStats() const;  // O(levels): from the counts kept per level
  std::uint64_t lastInsertCellCount() const { return m_lastInsertCells; }
  // Accelerator::overlay: the occupied cells of every level and the physical
  // cells the selected object's entries are in (wrapped ones inside the
  // physical box). A default GridOverlay before the first object.
  GridOverlay overlay(std::size_t cellCapPerLevel, std::optional<GeometryId> selected) const;

  // For tests and overlays.
  int levelCount() const { return int(m_levels.size()); }
  const GridLattice& level(int l) const { return m_levels[std::size_t(l)]; }
  Aabb physicalBounds() const { return m_levels[0].boundsOf(m_levels[0].physicalRange()); }
  Aabb logicalBounds() const { return m_levels[0].boundsOf(m_logical); }
  const CellRange& logicalRange() const { return m_logical; }
  double logicalOverPhysicalDiagonal() const;
  int homeLevel(GeometryId id) const { return id < m_home.size() ? m_home[id] : -1; }  // -1: not held
  bool isOutside(GeometryId id) const;
  const CellLists& cellLists() const { return m_cells; }
  const WrappedGridConfig& config() const { return m_config; }
  const GridBricks& bricks() const { return m_bricks; }

 private:
  // Where an object goes: its leaf cells, its level, its logical cells there.
  struct Placement {
    CellRange leafRange;
    CellRange range;
    int level = 0;
    bool outside = false;
  };

  // The levels over `bounds` for the objects `ids` (their count sizes an
  // automatic lattice; the hierarchical grid's comes from the cost model,
  // grid_cost_model.h).
  void setUpLevels(const Aabb& bounds, std::span<const GeometryId> ids);
  int leafResolutionFor(const Aabb& bounds, std::span<const GeometryId> ids) const;
  Placement locate(GeometryId id) const;
  // With bricks, a leaf-level object a build or a brick's rebuild places
  // lives in a brick (an edit puts it in the cells, as a stray).
  bool belongsInBrick(const Placement& at) const {
    return m_config.bricks && at.level == 0 && !at.leafRange.isEmpty();
  }
  // At a build: into the cells, or into a brick (true when the logical box grew).
  bool placeObject(GeometryId id, const Placement& at, bool writeBrick = true) {
    return belongsInBrick(at) ? placeInBrick(id, at, writeBrick) : place(id, at);
  }
  bool place(GeometryId id, const Placement& at);  // true when the logical box grew
  void unplace(GeometryId id);
  void recordHome(GeometryId id, const Placement& at);
  void forgetHome(GeometryId id);

  // Bricks (wrapped_grid_bricks.cpp). writeBrick false: the brick's cells
  // wait for finishBricks(), which a build calls once every object is in.
  bool placeInBrick(GeometryId id, const Placement& at, bool writeBrick);
  void unplaceFromBrick(GeometryId id);
  bool inBrick(GeometryId id) const { return m_bricks.brickOf(id) != GridBricks::kNone; }
  void writeBrick(std::uint32_t b);  // to the cells its bounds overlap now
  void eraseBrick(std::uint32_t b);  // out of its cells
  void finishBricks();
  void rebuildEditedBricks();  // commit(): the ones past a bound on loose objects, dead slots, refits or strays
  // The brick of a leaf object the grid holds in cells, if one is at its
  // key: the object is one of its strays (grid_bricks.h).
  std::uint32_t strayBrickOf(GeometryId id) const;
  void absorbStrays(std::uint32_t b);  // out of the cells, into brick b (before its rebuild)
  void verifyBricks() const;
  bool extendLogical(const CellRange& leafRange);  // true when the logical box grew
  // Clear the occupancy of cells removals emptied that are still empty.
  void flushEmptied() {
    m_occupied.flush([&](std::uint32_t cell) { return m_cells.cell(cell).empty(); });
  }
  void rebuildIfStretched(bool logicalGrew);
  void rebuild();
  void countHome(int level, int delta);
  // f(cell) for each distinct physical cell (index into m_cells) of a
  // logical range at a level: wrapped cells that land on the same physical
  // cell come once.
  template <class F>
  void forEachPhysicalCell(int level, const CellRange& range, F&& f) const;

  template <bool kCount, class TestObject, class TestBrick, class Done>
  void walk(const Ray& ray, TestObject&& test, TestBrick&& testBrick, Done&& done, TraversalCounters* counters) const;
  template <bool kCount>
  bool closestHit(const Ray& ray, Hit& hit, TraversalCounters* counters) const;

  // The object held when it is the only one, else kInvalidGeometry, and its
  // queries without the walk (wrapped_grid_lone.cpp).
  GeometryId loneObject() const { return m_objectCount == 1 ? m_heldIdsXor : kInvalidGeometry; }
  bool intersectLone(GeometryId lone, const Ray& ray, Hit& hit) const;
  bool occludedLone(GeometryId lone, const Ray& ray) const;
  void intersectLone(GeometryId lone, std::span<const Ray> rays, std::span<Hit> hits) const;
  void occludedLone(GeometryId lone, std::span<const Ray> rays, std::span<std::uint8_t> blocked) const;

  // Packets (wrapped_grid_packets.cpp): the rays `members` of a batch made
  // ready for the kernels and put in their slice frame (packet_slice.h),
  // clipped to the logical box, and the walk of that packet. Of the rays,
  // the packet walks those that meet the box and that its frame holds
  // precisely enough; the others miss, or are answered alone.
  struct PacketRays {
    RayMask active = 0;
    RayMask alone = 0;
  };
  PacketRays preparePacket(std::span<const Ray> rays, std::span<const std::uint32_t> members) const;
  template <bool kCount, class Query>
  void walkPacket(Query& query, TraversalCounters* counters) const;

  WrappedGridConfig m_config;
  int m_shiftPerLevel = 0;  // log2(branching): bits of a leaf index per level
  const SceneGeometry* m_geometry = nullptr;

  std::vector<GridLattice> m_levels;        // [0] = leaves
  std::vector<std::uint32_t> m_levelStart;  // first cell of each level in m_cells
  LevelCellIndex m_levelCells;              // a leaf's ancestor cells, for the traversal
  HomingRule m_homing;                      // the level stack's shape and where objects live in it
  double m_physicalDiagonal = 1.0;
  bool m_hasLattice = false;                // false until the first object arrives
  CellRange m_logical;                      // leaf cells; contains the physical range
  CellLists m_cells;
  CellOccupancy m_occupied;                 // per cell of m_cells: non-empty
  GridBricks m_bricks;

  std::vector<std::int8_t> m_home;        // per object id: its level, -1 when not held
  std::vector<CellRange> m_homeRange;     // per object id: logical cells at its level
  std::vector<std::uint8_t> m_outside;    // per object id: not contained in the physical box
  std::vector<std::uint64_t> m_levelObjects;  // objects living at each level
  // Per level, kept by place() and unplace() at no extra cost per cell
  // written: cells whose list is not empty, and entries in them.
  std::vector<std::uint64_t> m_levelOccupied;
  std::vector<std::uint64_t> m_levelReferences;
  int m_topOccupied = -1;                 // highest level holding an object
  std::size_t m_objectCount = 0;
  GeometryId m_heldIdsXor = 0;  // the ids held, xor-ed: the lone one's id when there is one

  std::uint64_t m_rebuilds = 0;
  std::uint64_t m_lastInsertCells = 0;
};

// The Accelerator face of the engine, shared by the interactive and the
// hierarchical grid, which differ only in their configuration.
class WrappedGridAccelerator : public Accelerator {
 public:
  AccelKind kind() const override { return m_kind; }
  void build(const SceneGeometry& geometry) override { m_grid.build(geometry); }
  void insert(GeometryId id) override { m_grid.insert(id); }
  void remove(GeometryId id) override { m_grid.remove(id); }
  void update(GeometryId id) override { m_grid.update(id); }
  void commit() override { m_grid.commit(); }

  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const override {
    return m_grid.intersect(ray, hit, counters);
  }
  bool occluded(const Ray& ray) const override { return m_grid.occluded(ray); }
  // Coherent batches go through packets, and divergent ones with bricks;
  // the others ray by ray. Packets pay for closest and any hits, on spheres,
  // triangles and mesh instances alike; divergent ones only through the
  // bricks' BVHs (resources/doc/performance.md).
  void intersectBatch(std::span<const Ray> rays, std::span<Hit> hits, RayCoherence coherence) const override {
    if (inPackets(coherence))
      m_grid.intersectPackets(rays, hits);
    else
      Accelerator::intersectBatch(rays, hits, coherence);
  }
  void occludedBatch(std::span<const Ray> rays, std::span<std::uint8_t> blocked,
                     RayCoherence coherence) const override {
    if (inPackets(coherence))
      m_grid.occludedPackets(rays, blocked);
    else
      Accelerator::occludedBatch(rays, blocked, coherence);
  }
  TraversalCounters countCoherentBatch(std::span<const Ray> rays) const override {
    std::vector<Hit> hits(rays.size());
    TraversalCounters counters;
    m_grid.intersectPackets(rays, hits, &counters);
    return counters;
  }
  AccelStats stats() const override { return m_grid.stats(); }
  void verify() const override { m_grid.verify(); }
  std::vector<LevelStats> levelStats() const override { return m_grid.levelStats(); }
  std::uint64_t lastInsertCellCount() const override { return m_grid.lastInsertCellCount(); }
  float logicalOverPhysicalDiagonal() const override { return float(m_grid.logicalOverPhysicalDiagonal()); }
  std::optional<GridOverlay> overlay(std::size_t cellCapPerLevel,
                                     std::optional<GeometryId> selected = std::nullopt) const override {
    return m_grid.overlay(cellCapPerLevel, selected);
  }

  const WrappedGrid& grid() const { return m_grid; }

 protected:
  WrappedGridAccelerator(AccelKind kind, const WrappedGridConfig& config) : m_kind(kind), m_grid(config) {}

 private:
  bool inPackets(RayCoherence coherence) const {
    return coherence == RayCoherence::Coherent ||
           (coherence == RayCoherence::Divergent && m_grid.config().bricks);
  }

  AccelKind m_kind;
  WrappedGrid m_grid;
};

namespace wrapped_grid_detail {

// Distinct physical coordinates along one axis of a logical range: all N
// when the range covers N or more cells, else the wrapped run from lo.
struct WrappedRun {
  int start;
  int count;
  int n;
  int at(int k) const {  // start < n and k < count <= n: one wrap at most
    const int i = start + k;
    return i < n ? i : i - n;
  }
};

// `start` is lo wrapped (floorMod(lo, n)).
inline WrappedRun wrappedRun(int lo, int hi, int start, int n) {
  const int length = hi - lo + 1;
  return length >= n ? WrappedRun{0, n, n} : WrappedRun{start, length, n};
}
}  // namespace wrapped_grid_detail

template <class F>
void WrappedGrid::forEachPhysicalCell(int level, const CellRange& range, F&& f) const {
  if (range.isEmpty()) return;
  const GridLattice& lattice = m_levels[std::size_t(level)];
  const glm::ivec3& n = lattice.resolution();
  const glm::ivec3 start = lattice.wrap(range.lo);
  using namespace wrapped_grid_detail;
  const WrappedRun xs = wrappedRun(range.lo.x, range.hi.x, start.x, n.x);
  const WrappedRun ys = wrappedRun(range.lo.y, range.hi.y, start.y, n.y);
  const WrappedRun zs = wrappedRun(range.lo.z, range.hi.z, start.z, n.z);
  const std::uint32_t base = m_levelStart[std::size_t(level)];
  for (int k = 0; k < zs.count; ++k)
    for (int j = 0; j < ys.count; ++j)
      for (int i = 0; i < xs.count; ++i) f(base + lattice.linearIndex({xs.at(i), ys.at(j), zs.at(k)}));
}

}  // namespace hgrid
