// STUB: replaced by the real implementation in this session.
#pragma once

#include "accel/accelerator.h"

namespace hgrid {

class InteractiveGrid final : public Accelerator {
 public:
  explicit InteractiveGrid(const AccelSettings& settings) : m_settings(settings) {}
  AccelKind kind() const override;
  void build(const SceneGeometry& geometry) override;
  void insert(ObjectId id) override;
  void remove(ObjectId id) override;
  void update(ObjectId id) override;
  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const override;
  bool occluded(const Ray& ray) const override;
  AccelStats stats() const override;

 private:
  AccelSettings m_settings;
};

}  // namespace hgrid
