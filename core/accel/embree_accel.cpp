// STUB: replaced by the real implementation in this session.
#include "accel/embree_accel.h"

#include <stdexcept>

namespace hgrid {
AccelKind EmbreeAccel::kind() const { throw std::logic_error("EmbreeAccel not implemented"); }
void EmbreeAccel::build(const SceneGeometry&) { throw std::logic_error("EmbreeAccel not implemented"); }
void EmbreeAccel::insert(ObjectId) {}
void EmbreeAccel::remove(ObjectId) {}
void EmbreeAccel::update(ObjectId) {}
bool EmbreeAccel::intersect(const Ray&, Hit&, TraversalCounters*) const { return false; }
bool EmbreeAccel::occluded(const Ray&) const { return false; }
AccelStats EmbreeAccel::stats() const { return {}; }
}  // namespace hgrid
