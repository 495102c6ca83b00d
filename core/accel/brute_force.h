// The oracle: tests every live object. Exact by construction, since it shares
// the object intersection routines with every other structure and skips none.
#pragma once

#include "accel/accelerator.h"

namespace hgrid {

class BruteForce final : public Accelerator {
 public:
  AccelKind kind() const override { return AccelKind::Brute; }
  void build(const SceneGeometry& geometry) override;
  void insert(GeometryId id) override;
  void remove(GeometryId id) override;
  void update(GeometryId) override {}

  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const override;
  bool occluded(const Ray& ray) const override;
  AccelStats stats() const override;

 private:
  const SceneGeometry* m_geometry = nullptr;
  std::vector<GeometryId> m_ids;
  std::vector<std::uint32_t> m_slot;  // id -> index into m_ids, for O(1) removal
};

}  // namespace hgrid
