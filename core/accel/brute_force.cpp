#include "accel/brute_force.h"

namespace hgrid {

void BruteForce::build(const SceneGeometry& geometry) {
  m_geometry = &geometry;
  m_ids.clear();
  m_slot.assign(geometry.idCapacity(), ~0u);
  for (GeometryId id : geometry.liveIds()) insert(id);
}

void BruteForce::insert(GeometryId id) {
  if (m_slot.size() <= id) m_slot.resize(id + 1, ~0u);
  m_slot[id] = std::uint32_t(m_ids.size());
  m_ids.push_back(id);
}

void BruteForce::remove(GeometryId id) {
  const std::uint32_t slot = m_slot[id];
  m_ids[slot] = m_ids.back();
  m_slot[m_ids[slot]] = slot;
  m_ids.pop_back();
  m_slot[id] = ~0u;
}

bool BruteForce::intersect(const Ray& r, Hit& hit, TraversalCounters* counters) const {
  const TraceRay ray(r);
  return dispatchCounting(counters, [&]<bool kCount>() {
    ClosestHitSearch<kCount> search(*m_geometry, ray, counters);
    for (GeometryId id : m_ids) search.test(id);
    if (search.found()) hit = search.hit();
    return search.found();
  });
}

bool BruteForce::occluded(const Ray& r) const {
  const TraceRay ray(r);
  AnyHitSearch search(*m_geometry, ray);
  for (GeometryId id : m_ids)
    if (search.test(id)) return true;
  return search.blocked();
}

AccelStats BruteForce::stats() const {
  AccelStats s;
  s.objects = m_ids.size();
  s.references = m_ids.size();
  s.memoryBytes = m_ids.capacity() * sizeof(GeometryId) + m_slot.capacity() * sizeof(std::uint32_t);
  return s;
}

}  // namespace hgrid
