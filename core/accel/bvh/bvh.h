// The world-level SAH BVH (`bvh`): the comparison structure of the paper
// (Reinhard, Smits, Hansen 2000, section 5), where a hierarchy must be refit
// or rebuilt after edits while a grid updates one object in constant time.
// It is a BvhTree over the world boxes of the live objects. Edits are lazy
// and applied by commit(): a move or scale refits the tree (O(n), the tree
// topology is kept) unless the refit tree's SAH cost has grown past
// kRebuildCostRatio times its cost when built, in which case it rebuilds; a
// removal empties the object's leaf slot and refits (rebuilding once a
// quarter of the slots are dead); an insertion rebuilds, since a BVH has no
// cheap place to put a new box without degrading the tree.
#pragma once

#include <cstdint>
#include <vector>

#include "accel/accelerator.h"

namespace hgrid {

class Bvh final : public Accelerator {
 public:
  // Refit tree cost over built tree cost beyond which commit() rebuilds.
  static constexpr float kRebuildCostRatio = 2.0f;
  static constexpr int kMaxLeafSize = 4;

  AccelKind kind() const override { return AccelKind::Bvh; }
  void build(const SceneGeometry& geometry) override;
  void insert(GeometryId id) override;
  void remove(GeometryId id) override;
  void update(GeometryId id) override;
  void commit() override;

  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const override;
  bool occluded(const Ray& ray) const override;
  AccelStats stats() const override;
  // The tree's boxes contain the live objects' current bounds; the slots
  // and the id table agree.
  void verify() const override;

 private:
  // m_slotOf values other than a slot index.
  static constexpr std::uint32_t kNoSlot = ~0u;           // not in the structure
  static constexpr std::uint32_t kPendingSlot = ~0u - 1;  // inserted, waits for the next rebuild

  void commitEdits();  // commit() but the check
  void rebuild();
  void ensureId(GeometryId id);

  const SceneGeometry* m_geometry = nullptr;
  BvhTree m_tree;
  // Per leaf slot (the tree's primitive index): the object and its box. A
  // dead slot holds kInvalidGeometry and an empty box until the next rebuild.
  std::vector<GeometryId> m_slotObject;
  std::vector<Aabb> m_slotBox;
  std::vector<std::uint32_t> m_slotOf;  // GeometryId -> slot, kNoSlot or kPendingSlot
  std::vector<GeometryId> m_pending;      // inserted since the last rebuild (may hold removed ids)
  std::size_t m_liveSlots = 0;
  std::size_t m_pendingCount = 0;
  bool m_needRefit = false;
  float m_builtCost = 0.0f;
  std::uint64_t m_rebuilds = 0;
};

}  // namespace hgrid
