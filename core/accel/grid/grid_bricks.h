// Bricks: small BVHs under the hierarchical grid. With bricks on, the
// objects the homing rule puts at the leaf level do not go into the leaf
// cells one by one: each goes into the brick of the leaf cell holding its
// bounds' low corner, and the grid writes the brick, as one entry, to the
// leaf cells its bounds overlap (at most k per axis: a leaf object spans at
// most k - 1 cells, grid_homing.h). A ray or a packet that visits such a
// cell walks the brick's 4-wide BVH (wide_bvh.h) instead of testing its
// objects one after another, so a dense region costs a few node tests
// rather than a test per object; the objects above the leaves stay in the
// grid's cells as the paper has them.
//
// Edits stay constant time. A build puts every leaf object into its brick
// (the loose list holds them until the build's BVH is made). A move that
// keeps the object in its brick refits: its BVH leaf's box and the boxes
// above it grow to contain it. A removal sets the object's tombstone, which
// rays skip. An insert, and any other move (a removal and an insert), puts
// the object into the grid's leaf cells as the pure grid does, so a ray
// tests it only where it crosses those cells, not wherever it meets the
// brick; if a brick has the object's key cell, the object counts as one of
// its strays. The brick's bounds never shrink between rebuilds, so its
// cells stay a superset of its members'. At commit() the grid rebuilds each
// edited brick whose dead slots, strays, refits or live loose objects pass
// a quarter of its BVH (needsRebuild), taking its strays back from the
// cells first: a binned SAH build over its live members, which are few, at
// an amortised cost per edit independent of the scene's size and of the
// object's.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <glm/vec3.hpp>

#include "accel/bvh/wide_bvh.h"
#include "accel/bvh/wide_bvh_traversal.h"
#include "accel/grid/grid_lattice.h"
#include "geometry/hit.h"
#include "math/aabb.h"

namespace hgrid {

class SceneGeometry;

struct GridBrick {
  // BVH leaves hold at most this many objects; a brick of at most this many
  // live objects has no BVH and tests them all.
  static constexpr int kLeafSize = 4;
  // Live loose objects allowed over a quarter of the BVH's, and slots over
  // twice the live objects, before a rebuild: a small brick stays a list.
  static constexpr std::uint32_t kRebuildSlack = 16;

  glm::ivec3 key{0};  // the logical leaf cell holding its members' low corners
  Aabb bounds;        // contains every member's bounds as they are now
  CellRange range;    // the logical leaf cells it is written to (empty: none yet)
  bool outside = false;
  // [0, built): in BVH leaf order, so a leaf's objects are a run; then the
  // loose ones, in the order they came.
  std::vector<GeometryId> members;
  std::vector<std::uint8_t> dead;  // per member slot: removed or moved since the build
  WideBvh bvh;
  std::uint32_t built = 0;
  std::uint32_t live = 0;
  std::uint32_t deadCount = 0;
  std::uint32_t liveLoose = 0;  // live members past the BVH
  std::uint32_t refits = 0;     // moves within the brick since the build
  // Leaf objects of its key cell that edits put in the grid's cells
  // (WrappedGrid::insert); a rebuild takes them in.
  std::uint32_t strays = 0;
  // The BVH's shape, for refits: per built slot, its leaf (node * 4 +
  // child); per node, its place in its parent (kNoParent for the root).
  static constexpr std::uint32_t kNoParent = ~std::uint32_t(0);
  std::vector<std::uint32_t> leafOf;
  std::vector<std::uint32_t> parentOf;
  bool edited = false;  // in GridBricks' list of bricks edited since the last takeEdited()

  std::uint32_t loose() const { return std::uint32_t(members.size()) - built; }
  // Dead slots keep the BVH's nodes as large as before, strays are tested
  // at the leaf lattice the model chose for bricks (coarse for single
  // objects), and refits only grow boxes: past a quarter of the BVH's
  // objects (refits: as many), the brick is rebuilt. So is a brick whose
  // slots pass twice its live objects, for memory.
  bool needsRebuild() const {
    return 4 * liveLoose > built + kRebuildSlack || 4 * deadCount > built + kRebuildSlack ||
           4 * strays > built + kRebuildSlack || members.size() > 2 * std::size_t(live) + 2 * kRebuildSlack ||
           refits > built + kRebuildSlack;
  }
};

class GridBricks {
 public:
  static constexpr std::uint32_t kNone = ~std::uint32_t(0);

  void reset();
  // Put id into the brick of `key` (made if there is none), grown to
  // contain box; returns the brick.
  std::uint32_t add(GeometryId id, const glm::ivec3& key, const Aabb& box);
  // Take id out of its brick (a tombstone); returns the brick.
  std::uint32_t remove(GeometryId id);
  // id, in its brick still, now has bounds `box`: the brick and, for an
  // object in its BVH, the leaf's box and its ancestors' grow to contain
  // it. Returns the brick.
  std::uint32_t refit(GeometryId id, const Aabb& box);
  // Forget brick b, which holds no live object any more (the grid has taken
  // its entries out of the cells).
  void release(std::uint32_t b);
  // The BVH over b's live members, its loose and dead entries gone and its
  // bounds their union again.
  void rebuild(std::uint32_t b, const SceneGeometry& geometry);
  // The bricks edited since the last call (released ones included).
  std::vector<std::uint32_t> takeEdited();

  // A leaf object of b's key cell went into the grid's cells, or left them.
  void addStray(std::uint32_t b) {
    ++m_bricks[b].strays;
    markEdited(b);
  }
  void removeStray(std::uint32_t b) { --m_bricks[b].strays; }

  std::uint32_t brickOf(GeometryId id) const { return id < m_brickOf.size() ? m_brickOf[id] : kNone; }
  // The brick of the logical leaf cell `key`, or kNone.
  std::uint32_t find(const glm::ivec3& key) const {
    const auto at = m_byKey.find(key);
    return at == m_byKey.end() ? kNone : at->second;
  }
  const GridBrick& brick(std::uint32_t b) const { return m_bricks[b]; }
  GridBrick& brick(std::uint32_t b) { return m_bricks[b]; }
  std::size_t slotCount() const { return m_bricks.size(); }  // bricks past and present
  std::size_t count() const { return m_byKey.size(); }      // bricks holding objects
  bool empty() const { return m_byKey.empty(); }
  template <class F>
  void forEachBrick(F&& f) const {
    for (const auto& [key, b] : m_byKey) f(b, m_bricks[b]);
  }
  std::size_t memoryBytes() const;

  // Throws CheckFailure unless every brick's members, tombstones and counts
  // agree with the per-object tables, its bounds contain its live members'
  // bounds, and each BVH leaf's box contains the bounds of its live members.
  void verify(const SceneGeometry& geometry) const;

 private:
  struct KeyHash {
    std::size_t operator()(const glm::ivec3& k) const {
      return std::size_t(std::uint32_t(k.x) * 0x9E3779B1u ^ std::uint32_t(k.y) * 0x85EBCA77u ^
                         std::uint32_t(k.z) * 0xC2B2AE3Du);
    }
  };
  void markEdited(std::uint32_t b);

  std::vector<GridBrick> m_bricks;
  std::vector<std::uint32_t> m_free;
  std::unordered_map<glm::ivec3, std::uint32_t, KeyHash> m_byKey;
  std::vector<std::uint32_t> m_brickOf;  // per object id
  std::vector<std::uint32_t> m_slotOf;   // per object id: its slot in its brick's members
  std::vector<std::uint32_t> m_edited;
};

// The objects of a brick one ray may hit, given to a search: the BVH's leaves
// the ray enters, then the loose ones; dead entries skipped; `wide` is the
// ray broadcast for the BVH walk. closestInBrick takes a ClosestHitSearch,
// whose best hit among the objects it has tested bounds the walk (a leaf's
// objects wait in its batch with the next leaf's); blockedInBrick an
// AnyHitSearch, and says whether the ray is blocked so far.
template <class Search>
void closestInBrick(const GridBrick& brick, const TraceRay& ray, const WideRay& wide, Search& search) {
  const auto leaf = [&](std::uint32_t first, std::uint32_t count, float& tMax) {
    for (std::uint32_t i = first; i < first + count; ++i)
      if (!brick.dead[i]) search.test(brick.members[i]);
    tMax = search.bestTested();
    return false;
  };
  if (brick.built != 0) wideClosestHit(brick.bvh, wide, ray.ray.tMin, search.best(), leaf);
  for (std::uint32_t i = brick.built; i < brick.members.size(); ++i)
    if (!brick.dead[i]) search.test(brick.members[i]);
}

template <class Search>
bool blockedInBrick(const GridBrick& brick, const TraceRay& ray, const WideRay& wide, Search& search) {
  if (brick.built != 0 &&
      wideAnyHit(brick.bvh, wide, ray.ray.tMin, ray.ray.tMax, [&](std::uint32_t first, std::uint32_t count) {
        for (std::uint32_t i = first; i < first + count; ++i)
          if (!brick.dead[i] && search.test(brick.members[i])) return true;
        return search.blocked();
      }))
    return true;
  for (std::uint32_t i = brick.built; i < brick.members.size(); ++i)
    if (!brick.dead[i] && search.test(brick.members[i])) return true;
  return false;
}

// A brick's key in the ray mailboxes, apart from every object id.
inline GeometryId brickMailboxKey(std::uint32_t b) { return GeometryId(0x80000000u | b); }

}  // namespace hgrid
