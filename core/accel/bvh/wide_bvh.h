// A 4-wide BVH made by collapsing a binary SAH BvhTree (bvh_tree.h), for the
// mesh BLAS: each node holds the boxes of up to four children side by side
// (struct of arrays, one float[4] per box plane), so one ray tests all four
// with a handful of SSE instructions (wide_bvh_traversal.h). The binary build
// stays the one builder; collapsing pulls the largest-area inner child's two
// children up until a node has four, which is what Embree's BVH4 and
// Pharr's "wide BVH" collapse do. Leaves keep the binary tree's primitive
// runs, so a leaf is a contiguous range [first, first + count) of the binary
// tree's primitiveOrder(), and callers store per-primitive data in that
// order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "accel/bvh/bvh_tree.h"
#include "math/aabb.h"

namespace hgrid {

struct alignas(64) WideBvhNode {
  static constexpr int kWidth = 4;
  // Plane p of child i's box is planes[p][i], with p = 0..2 the low x, y, z
  // and p = 3..5 the high x, y, z. Slots past childCount are zero boxes that
  // the traversal masks out (no infinities: no NaN in the slab arithmetic).
  float planes[6][kWidth] = {};
  // Inner child: index of its node. Leaf child: first primitive position.
  std::uint32_t child[kWidth] = {};
  std::uint16_t count[kWidth] = {};  // 0 for an inner child, else the leaf's primitive count
  std::uint8_t childCount = 0;

  bool isLeaf(int i) const { return count[i] != 0; }
  Aabb childBounds(int i) const {
    return {{planes[0][i], planes[1][i], planes[2][i]}, {planes[3][i], planes[4][i], planes[5][i]}};
  }
};
static_assert(sizeof(WideBvhNode) == 128, "two cache lines per node");

class WideBvh {
 public:
  // A root that is itself a leaf becomes a node with one leaf child, so the
  // traversal always starts at an inner node 0.
  explicit WideBvh(const BvhTree& tree);
  WideBvh() = default;

  bool empty() const { return m_nodes.empty(); }
  std::span<const WideBvhNode> nodes() const { return m_nodes; }
  // Grow child `child` of node `node` to contain box; false when it did
  // already. A refit of the caller's (grid_bricks.h) walks up from a leaf.
  bool growChild(std::uint32_t node, int child, const Aabb& box) {
    WideBvhNode& n = m_nodes[node];
    if (n.childBounds(child).contains(box)) return false;
    for (int a = 0; a < 3; ++a) {
      n.planes[a][child] = std::min(n.planes[a][child], box.lo[a]);
      n.planes[3 + a][child] = std::max(n.planes[3 + a][child], box.hi[a]);
    }
    return true;
  }
  std::size_t memoryBytes() const { return m_nodes.capacity() * sizeof(WideBvhNode); }
  // The deepest chain of nodes, root included; the traversal stack is sized
  // from the binary tree's depth bound, which this never exceeds.
  int depth() const;

  // Re-point every leaf child at the caller's own storage: its first becomes
  // relocate(first, count), called leaf by leaf in node order. The mesh BLAS
  // stores its triangles in packets (geometry/triangle_packet.h).
  template <class Relocate>
  void relocateLeaves(Relocate&& relocate) {
    for (WideBvhNode& node : m_nodes)
      for (int i = 0; i < node.childCount; ++i)
        if (node.isLeaf(i)) node.child[i] = relocate(node.child[i], std::uint32_t(node.count[i]));
  }

 private:
  std::uint32_t collapse(const BvhTree& tree, std::uint32_t binaryNode);

  std::vector<WideBvhNode> m_nodes;
};

}  // namespace hgrid
