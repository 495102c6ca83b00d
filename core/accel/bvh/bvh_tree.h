// A binary BVH over an array of primitive boxes: binned SAH build, refit, and
// a closest-hit / any-hit traversal templated on the primitive test so the
// inner loop has no virtual call. It serves two masters: the mesh BLAS (a
// static object-space structure per mesh asset) and the world structure
// `bvh`, the one the paper compares its grids with.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "accel/traversal_counters.h"
#include "math/aabb.h"
#include "math/ray.h"

namespace hgrid {

struct BvhNode {
  Aabb bounds;
  std::uint32_t first = 0;  // leaf: first index into primIndices; inner: right child (left is this+1)
  std::uint16_t count = 0;  // 0 for an inner node
  std::uint16_t axis = 0;   // inner: split axis, for near-child-first order
  bool isLeaf() const { return count != 0; }
};

class BvhTree {
 public:
  // Traversal stack size. The build never makes a tree deeper than
  // kMaxBuildDepth, so the stack (at most one entry per level plus one)
  // cannot overflow whatever the distribution of the boxes.
  static constexpr int kMaxDepth = 128;
  static constexpr int kMaxBuildDepth = 96;

  // Build over the given boxes; the primitive ids stored are their indices.
  void build(std::span<const Aabb> boxes, int maxLeafSize = 4);
  // Recompute node boxes bottom-up after the primitive boxes changed. An
  // empty box is legal: it is never entered, and does not grow its parents.
  void refit(std::span<const Aabb> boxes);
  // Surface area heuristic cost of the tree: node areas weighted by one
  // traversal step (inner) or one test per primitive (leaf). Absolute, not
  // divided by the root's area, so one box dragged far away, which inflates
  // every node on its path and the root too, shows as a jump. Refitting after
  // many moves makes it grow; the world BVH rebuilds when it has.
  float sahCost() const;
  // Throws CheckFailure (base/check.h) unless every node's box contains its
  // children's boxes and every leaf's box the boxes of its primitives, and
  // every primitive is in exactly one leaf. O(nodes). An empty box is
  // contained anywhere.
  void verify(std::span<const Aabb> boxes) const;

  bool empty() const { return m_nodes.empty(); }
  const Aabb& bounds() const { return m_nodes.front().bounds; }
  std::size_t nodeCount() const { return m_nodes.size(); }
  // The nodes (root first; an inner node's left child follows it, its right
  // child is `first`) and the primitive ids in leaf order, for structures
  // built from this one (the wide BVH of wide_bvh.h collapses it).
  std::span<const BvhNode> nodes() const { return m_nodes; }
  std::span<const std::uint32_t> primitiveOrder() const { return m_primIndices; }
  std::size_t memoryBytes() const {
    return m_nodes.capacity() * sizeof(BvhNode) + m_primIndices.capacity() * sizeof(std::uint32_t);
  }

  // test(primIndex, tMax&) -> bool: intersect one primitive, shrinking tMax
  // on a hit. Returns whether anything was hit.
  template <class PrimTest>
  bool closestHit(const TraceRay& ray, float tMin, float tMax, PrimTest&& test,
                  TraversalCounters* counters = nullptr) const;
  // test(primIndex) -> bool: any hit within (tMin, tMax).
  template <class PrimTest>
  bool anyHit(const TraceRay& ray, float tMin, float tMax, PrimTest&& test,
              TraversalCounters* counters = nullptr) const;

 private:
  std::uint32_t buildRecursive(std::span<const Aabb> boxes, std::vector<glm::vec3>& centroids,
                               std::uint32_t begin, std::uint32_t end, int maxLeafSize, int depth);

  std::vector<BvhNode> m_nodes;
  std::vector<std::uint32_t> m_primIndices;
};

template <class PrimTest>
bool BvhTree::closestHit(const TraceRay& ray, float tMin, float tMax, PrimTest&& test,
                         TraversalCounters* counters) const {
  if (m_nodes.empty()) return false;
  std::uint32_t stack[kMaxDepth];
  int top = 0;
  stack[top++] = 0;
  bool hit = false;
  while (top > 0) {
    const BvhNode& node = m_nodes[stack[--top]];
    if (counters) ++counters->cellsVisited;
    float t0, t1;
    if (!intersectSlabs(node.bounds, ray, tMin, tMax, t0, t1)) continue;
    if (node.isLeaf()) {
      for (std::uint32_t i = 0; i < node.count; ++i) {
        if (counters) ++counters->objectsTested;
        if (test(m_primIndices[node.first + i], tMax)) hit = true;
      }
      continue;
    }
    // Visit the near child first: push the far one below it.
    const std::uint32_t left = std::uint32_t(&node - m_nodes.data()) + 1;
    const std::uint32_t right = node.first;
    const bool leftFirst = ray.ray.direction[node.axis] >= 0.0f;
    stack[top++] = leftFirst ? right : left;
    stack[top++] = leftFirst ? left : right;
  }
  return hit;
}

template <class PrimTest>
bool BvhTree::anyHit(const TraceRay& ray, float tMin, float tMax, PrimTest&& test,
                     TraversalCounters* counters) const {
  if (m_nodes.empty()) return false;
  std::uint32_t stack[kMaxDepth];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const BvhNode& node = m_nodes[stack[--top]];
    if (counters) ++counters->cellsVisited;
    float t0, t1;
    if (!intersectSlabs(node.bounds, ray, tMin, tMax, t0, t1)) continue;
    if (node.isLeaf()) {
      for (std::uint32_t i = 0; i < node.count; ++i) {
        if (counters) ++counters->objectsTested;
        if (test(m_primIndices[node.first + i])) return true;
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = std::uint32_t(&node - m_nodes.data()) + 1;
  }
  return false;
}

}  // namespace hgrid
