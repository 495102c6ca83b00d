// STUB: replaced by the real implementation in this session.
#include "accel/interactive_grid.h"

#include <stdexcept>

namespace hgrid {
AccelKind InteractiveGrid::kind() const { throw std::logic_error("InteractiveGrid not implemented"); }
void InteractiveGrid::build(const SceneGeometry&) { throw std::logic_error("InteractiveGrid not implemented"); }
void InteractiveGrid::insert(ObjectId) {}
void InteractiveGrid::remove(ObjectId) {}
void InteractiveGrid::update(ObjectId) {}
bool InteractiveGrid::intersect(const Ray&, Hit&, TraversalCounters*) const { return false; }
bool InteractiveGrid::occluded(const Ray&) const { return false; }
AccelStats InteractiveGrid::stats() const { return {}; }
}  // namespace hgrid
