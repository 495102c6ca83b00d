#include "accel/bvh/bvh.h"

#include "base/check.h"

namespace hgrid {

void Bvh::build(const SceneGeometry& geometry) {
  m_geometry = &geometry;
  m_slotOf.assign(geometry.idCapacity(), kNoSlot);
  m_slotObject.clear();
  m_slotBox.clear();
  m_pending = geometry.liveIds();
  for (GeometryId id : m_pending) m_slotOf[id] = kPendingSlot;
  m_pendingCount = m_pending.size();
  m_liveSlots = 0;
  rebuild();
  m_rebuilds = 0;
}

void Bvh::ensureId(GeometryId id) {
  // Ids are handed out after build() too; the table grows to meet them.
  if (id >= m_slotOf.size()) m_slotOf.resize(std::size_t(id) + 1, kNoSlot);
}

void Bvh::insert(GeometryId id) {
  ensureId(id);
  HGRID_CHECK(m_slotOf[id] == kNoSlot, "insert of object " << id << ", already in the BVH");
  m_slotOf[id] = kPendingSlot;
  m_pending.push_back(id);
  ++m_pendingCount;
}

void Bvh::remove(GeometryId id) {
  HGRID_CHECK(id < m_slotOf.size() && m_slotOf[id] != kNoSlot, "remove of object " << id << ", not in the BVH");
  const std::uint32_t slot = m_slotOf[id];
  m_slotOf[id] = kNoSlot;
  if (slot == kPendingSlot) {
    // Never made it into the tree; rebuild() skips it in m_pending.
    --m_pendingCount;
    return;
  }
  // Tombstone: the empty box keeps the slot out of every traversal after the
  // refit, and the invalid id keeps it out of the primitive test meanwhile.
  m_slotObject[slot] = kInvalidGeometry;
  m_slotBox[slot] = Aabb{};
  --m_liveSlots;
  m_needRefit = true;
}

void Bvh::update(GeometryId id) {
  HGRID_CHECK(id < m_slotOf.size() && m_slotOf[id] != kNoSlot, "update of object " << id << ", not in the BVH");
  const std::uint32_t slot = m_slotOf[id];
  if (slot == kPendingSlot) return;  // the rebuild reads its box then
  m_slotBox[slot] = m_geometry->bounds(id);
  m_needRefit = true;
}

void Bvh::commit() {
  commitEdits();
  // With HGRID_DCHECK on (tests, Debug, sanitizers), check the result.
  if (debugChecksEnabled()) verify();
}

void Bvh::commitEdits() {
  const bool tooManyDead = 4 * (m_slotObject.size() - m_liveSlots) > m_slotObject.size();
  if (m_pendingCount > 0 || tooManyDead) {
    rebuild();
    ++m_rebuilds;
    return;
  }
  if (!m_needRefit) return;
  m_tree.refit(m_slotBox);
  m_needRefit = false;
  // Refitting keeps the topology of the old positions; once the boxes have
  // moved far enough that the tree costs much more than a fresh one would,
  // pay for the rebuild.
  if (m_tree.sahCost() > kRebuildCostRatio * m_builtCost) {
    rebuild();
    ++m_rebuilds;
  }
}

void Bvh::rebuild() {
  // Compact: the live slots in order, then the pending ids still wanted.
  std::vector<GeometryId> ids;
  ids.reserve(m_liveSlots + m_pendingCount);
  for (GeometryId id : m_slotObject)
    if (id != kInvalidGeometry) ids.push_back(id);
  for (GeometryId id : m_pending)
    if (m_slotOf[id] == kPendingSlot) {
      ids.push_back(id);
      m_slotOf[id] = kNoSlot;  // so an id pending twice (insert, remove, insert) is taken once
    }
  m_pending.clear();
  m_pendingCount = 0;

  m_slotObject = std::move(ids);
  m_slotBox.resize(m_slotObject.size());
  for (std::uint32_t slot = 0; slot < m_slotObject.size(); ++slot) {
    const GeometryId id = m_slotObject[slot];
    m_slotOf[id] = slot;
    m_slotBox[slot] = m_geometry->bounds(id);
  }
  m_liveSlots = m_slotObject.size();
  m_tree.build(m_slotBox, kMaxLeafSize);
  m_builtCost = m_tree.sahCost();
  m_needRefit = false;
}

bool Bvh::intersect(const Ray& r, Hit& hit, TraversalCounters* counters) const {
  const TraceRay ray(r);
  const SceneGeometry& geometry = *m_geometry;
  return m_tree.closestHit(
      ray, r.tMin, r.tMax,
      [&](std::uint32_t slot, float& tMax) {
        const GeometryId id = m_slotObject[slot];
        if (id == kInvalidGeometry) return false;
        Hit h;
        if (!geometry.intersect(id, ray, r.tMin, tMax, h, counters)) return false;
        tMax = h.t;
        hit = h;
        return true;
      },
      counters);
}

bool Bvh::occluded(const Ray& r) const {
  const TraceRay ray(r);
  const SceneGeometry& geometry = *m_geometry;
  return m_tree.anyHit(ray, r.tMin, r.tMax, [&](std::uint32_t slot) {
    const GeometryId id = m_slotObject[slot];
    return id != kInvalidGeometry && geometry.occluded(id, ray, r.tMin, r.tMax);
  });
}

AccelStats Bvh::stats() const {
  AccelStats s;
  s.objects = m_liveSlots + m_pendingCount;
  s.cells = m_tree.nodeCount();
  s.references = m_liveSlots;
  s.memoryBytes = m_tree.memoryBytes() + m_slotObject.capacity() * sizeof(GeometryId) +
                  m_slotBox.capacity() * sizeof(Aabb) + m_slotOf.capacity() * sizeof(std::uint32_t) +
                  m_pending.capacity() * sizeof(GeometryId);
  s.rebuilds = m_rebuilds;
  return s;
}

void Bvh::verify() const {
  if (m_geometry == nullptr) return;
  HGRID_CHECK(m_pendingCount == 0, m_pendingCount << " inserts wait for commit()");
  std::size_t live = 0;
  for (std::uint32_t slot = 0; slot < m_slotObject.size(); ++slot) {
    const GeometryId id = m_slotObject[slot];
    if (id == kInvalidGeometry) continue;
    ++live;
    HGRID_CHECK(id < m_slotOf.size() && m_slotOf[id] == slot, "slot " << slot << " holds object " << id << ", which points elsewhere");
    HGRID_CHECK(m_geometry->alive(id), "slot " << slot << " holds removed object " << id);
    HGRID_CHECK(m_slotBox[slot].contains(m_geometry->bounds(id)), "slot " << slot << "'s box is stale for object " << id);
  }
  HGRID_CHECK(live == m_liveSlots && live == m_geometry->liveCount(),
              live << " objects in slots, " << m_liveSlots << " counted, " << m_geometry->liveCount() << " live");
  if (!m_needRefit) m_tree.verify(m_slotBox);
}

}  // namespace hgrid
