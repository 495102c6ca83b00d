// STUB: replaced by the real implementation in this session.
#include "accel/hierarchical_grid.h"

#include <stdexcept>

namespace hgrid {
AccelKind HierarchicalGrid::kind() const { throw std::logic_error("HierarchicalGrid not implemented"); }
void HierarchicalGrid::build(const SceneGeometry&) { throw std::logic_error("HierarchicalGrid not implemented"); }
void HierarchicalGrid::insert(ObjectId) {}
void HierarchicalGrid::remove(ObjectId) {}
void HierarchicalGrid::update(ObjectId) {}
bool HierarchicalGrid::intersect(const Ray&, Hit&, TraversalCounters*) const { return false; }
bool HierarchicalGrid::occluded(const Ray&) const { return false; }
AccelStats HierarchicalGrid::stats() const { return {}; }
}  // namespace hgrid
