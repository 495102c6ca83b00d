// STUB: replaced by the real implementation in this session.
#include "accel/bvh.h"

#include <stdexcept>

namespace hgrid {
AccelKind Bvh::kind() const { throw std::logic_error("Bvh not implemented"); }
void Bvh::build(const SceneGeometry&) { throw std::logic_error("Bvh not implemented"); }
void Bvh::insert(ObjectId) {}
void Bvh::remove(ObjectId) {}
void Bvh::update(ObjectId) {}
bool Bvh::intersect(const Ray&, Hit&, TraversalCounters*) const { return false; }
bool Bvh::occluded(const Ray&) const { return false; }
AccelStats Bvh::stats() const { return {}; }
}  // namespace hgrid
