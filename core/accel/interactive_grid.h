// The interactive grid of the paper, section 3: one uniform grid whose cells
// hold dynamic object lists, objects and rays wrapping around the physical
// box, a logical bounding box that grows to contain every object, objects
// outside the physical box tagged so rays skip them where they are not, and a
// rebuild once the logical diagonal exceeds rebuildThreshold times the
// physical one (checked on insert and update). An insert or removal costs the
// number of cells the object overlaps, which grows with its size: the
// hierarchical grid's reason to exist. All of it is the shared engine in
// wrapped_grid.h, run with a single level.
#pragma once

#include "accel/accelerator.h"
#include "accel/wrapped_grid.h"

namespace hgrid {

class InteractiveGrid final : public Accelerator {
 public:
  explicit InteractiveGrid(const AccelSettings& settings);

  AccelKind kind() const override { return AccelKind::InteractiveGrid; }
  void build(const SceneGeometry& geometry) override { m_grid.build(geometry); }
  void insert(ObjectId id) override { m_grid.insert(id); }
  void remove(ObjectId id) override { m_grid.remove(id); }
  void update(ObjectId id) override { m_grid.update(id); }

  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const override {
    return m_grid.intersect(ray, hit, counters);
  }
  bool occluded(const Ray& ray) const override { return m_grid.occluded(ray); }
  AccelStats stats() const override { return m_grid.stats(); }
  std::uint64_t lastInsertCellCount() const override { return m_grid.lastInsertCellCount(); }

  const WrappedGrid& grid() const { return m_grid; }

 private:
  WrappedGrid m_grid;
};

}  // namespace hgrid
