#include "accel/bvh/wide_bvh.h"

#include <algorithm>

#include "base/check.h"

namespace hgrid {

namespace {

void setChildBox(WideBvhNode& node, int slot, const Aabb& box) {
  for (int a = 0; a < 3; ++a) {
    node.planes[a][slot] = box.lo[a];
    node.planes[3 + a][slot] = box.hi[a];
  }
}

}  // namespace

WideBvh::WideBvh(const BvhTree& tree) {
  if (tree.empty()) return;
  const std::span<const BvhNode> binary = tree.nodes();
  // A collapsed tree has at most one node per three binary inner nodes, plus
  // the root: reserving the binary inner count is generous and cheap.
  m_nodes.reserve(binary.size() / 2 + 1);
  if (!binary[0].isLeaf()) {
    collapse(tree, 0);
  } else {
    WideBvhNode& root = m_nodes.emplace_back();
    setChildBox(root, 0, binary[0].bounds);
    root.child[0] = binary[0].first;
    root.count[0] = binary[0].count;
    root.childCount = 1;
  }
  m_nodes.shrink_to_fit();
}

std::uint32_t WideBvh::collapse(const BvhTree& tree, std::uint32_t binaryNode) {
  const std::span<const BvhNode> binary = tree.nodes();
  // Open the inner child of largest surface area until there are four
  // children or only leaves: big boxes are the ones most rays enter, so they
  // gain most from being tested together with their siblings.
  std::uint32_t children[WideBvhNode::kWidth] = {binaryNode + 1, binary[binaryNode].first};
  int n = 2;
  while (n < WideBvhNode::kWidth) {
    int open = -1;
    float bestArea = -1.0f;
    for (int i = 0; i < n; ++i) {
      const BvhNode& c = binary[children[i]];
      if (!c.isLeaf() && c.bounds.surfaceArea() > bestArea) {
        bestArea = c.bounds.surfaceArea();
        open = i;
      }
    }
    if (open < 0) break;
    const std::uint32_t opened = children[open];
    // Keep the binary order (left before right) so the leaves stay in
    // primitive order within the node.
    std::copy_backward(children + open + 1, children + n, children + n + 1);
    children[open] = opened + 1;
    children[open + 1] = binary[opened].first;
    ++n;
  }

  const auto index = std::uint32_t(m_nodes.size());
  m_nodes.emplace_back();
  m_nodes[index].childCount = std::uint8_t(n);
  for (int i = 0; i < n; ++i) {
    const BvhNode& c = binary[children[i]];
    setChildBox(m_nodes[index], i, c.bounds);
    if (c.isLeaf()) {
      m_nodes[index].child[i] = c.first;
      m_nodes[index].count[i] = c.count;
    } else {
      const std::uint32_t sub = collapse(tree, children[i]);  // may reallocate m_nodes
      m_nodes[index].child[i] = sub;
    }
  }
  return index;
}

int WideBvh::depth() const {
  if (m_nodes.empty()) return 0;
  // Children always follow their parent, so one forward sweep sets depths.
  std::vector<int> d(m_nodes.size(), 1);
  int deepest = 1;
  for (std::size_t k = 0; k < m_nodes.size(); ++k) {
    deepest = std::max(deepest, d[k]);
    for (int i = 0; i < m_nodes[k].childCount; ++i)
      if (!m_nodes[k].isLeaf(i)) {
        HGRID_DCHECK(m_nodes[k].child[i] > k, "node " << k << " points back at node " << m_nodes[k].child[i]);
        d[m_nodes[k].child[i]] = d[k] + 1;
      }
  }
  return deepest;
}

}  // namespace hgrid
