// The static uniform grid, the paper's fastest baseline (section 5): one
// lattice over the scene bounds, stored compactly as one offsets array
// (cells + 1) into one flat array of object ids. It is rebuilt from scratch
// on commit() after any edit; it neither wraps nor grows. Traversal is the
// shared 3D-DDA (grid_dda.h) with the closest-hit rule: each object is
// intersected over the ray's whole interval, and the walk stops once the best
// hit lies no further than the current cell's exit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "accel/accelerator.h"
#include "accel/grid/grid_lattice.h"

namespace hgrid {

class StaticGrid final : public Accelerator {
 public:
  explicit StaticGrid(const AccelSettings& settings) : m_settings(settings) {}

  AccelKind kind() const override { return AccelKind::Grid; }
  void build(const SceneGeometry& geometry) override;
  // Edits only mark the grid dirty; commit() rebuilds it. Queries between an
  // edit and commit() see the grid of the last commit.
  void insert(GeometryId id) override;
  void remove(GeometryId id) override;
  void update(GeometryId id) override;
  void commit() override;

  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const override;
  bool occluded(const Ray& ray) const override;
  AccelStats stats() const override;
  // The one level of the last commit, counted when it was built.
  std::vector<LevelStats> levelStats() const override { return {m_level}; }
  // Cells the last inserted or updated object occupies after the rebuild.
  std::uint64_t lastInsertCellCount() const override { return m_lastInsertCells; }
  // One level, logical = physical. Like the queries, it shows the grid of the
  // last commit; a default GridOverlay while that grid holds no object.
  std::optional<GridOverlay> overlay(std::size_t cellCapPerLevel,
                                     std::optional<GeometryId> selected = std::nullopt) const override;

  const GridLattice& lattice() const { return m_lattice; }

 private:
  template <bool kCount>
  bool closestHit(const Ray& ray, Hit& hit, TraversalCounters* counters) const;
  void hold(GeometryId id, bool held);
  void rebuild();
  LevelStats countLevel() const;  // O(cells), over the built arrays

  AccelSettings m_settings;
  const SceneGeometry* m_geometry = nullptr;
  std::vector<std::uint8_t> m_held;  // per object id: part of the grid's object set
  std::size_t m_heldCount = 0;
  bool m_dirty = false;

  GridLattice m_lattice;
  std::vector<std::uint32_t> m_cellStart;  // cell c holds m_objectIds[m_cellStart[c] .. m_cellStart[c+1])
  std::vector<GeometryId> m_objectIds;
  std::size_t m_objectCount = 0;  // objects in the built grid
  LevelStats m_level;             // countLevel() of the built grid

  GeometryId m_lastInserted = kInvalidGeometry;
  std::uint64_t m_lastInsertCells = 0;
};

}  // namespace hgrid
