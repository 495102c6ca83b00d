// STUB: replaced by the real implementation in this session.
#include "accel/static_grid.h"

#include <stdexcept>

namespace hgrid {
AccelKind StaticGrid::kind() const { throw std::logic_error("StaticGrid not implemented"); }
void StaticGrid::build(const SceneGeometry&) { throw std::logic_error("StaticGrid not implemented"); }
void StaticGrid::insert(ObjectId) {}
void StaticGrid::remove(ObjectId) {}
void StaticGrid::update(ObjectId) {}
bool StaticGrid::intersect(const Ray&, Hit&, TraversalCounters*) const { return false; }
bool StaticGrid::occluded(const Ray&) const { return false; }
AccelStats StaticGrid::stats() const { return {}; }
}  // namespace hgrid
