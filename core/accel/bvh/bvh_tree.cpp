#include "accel/bvh/bvh_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "base/check.h"

namespace hgrid {

namespace {
constexpr int kBins = 16;
constexpr float kTraversalCost = 1.0f;  // relative to one primitive test

struct Bin {
  Aabb bounds;
  std::uint32_t count = 0;
};
}  // namespace

void BvhTree::build(std::span<const Aabb> boxes, int maxLeafSize) {
  m_nodes.clear();
  m_primIndices.resize(boxes.size());
  std::iota(m_primIndices.begin(), m_primIndices.end(), 0u);
  if (boxes.empty()) return;
  std::vector<glm::vec3> centroids(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) centroids[i] = boxes[i].center();
  m_nodes.reserve(2 * boxes.size());
  buildRecursive(boxes, centroids, 0, std::uint32_t(boxes.size()), std::max(1, maxLeafSize), 0);
}

std::uint32_t BvhTree::buildRecursive(std::span<const Aabb> boxes, std::vector<glm::vec3>& centroids,
                                      std::uint32_t begin, std::uint32_t end, int maxLeafSize, int depth) {
  const auto nodeIndex = std::uint32_t(m_nodes.size());
  m_nodes.emplace_back();
  Aabb bounds, centroidBounds;
  for (std::uint32_t i = begin; i < end; ++i) {
    bounds.extend(boxes[m_primIndices[i]]);
    centroidBounds.extend(centroids[m_primIndices[i]]);
  }
  m_nodes[nodeIndex].bounds = bounds;
  const std::uint32_t n = end - begin;

  const auto makeLeaf = [&] {
    m_nodes[nodeIndex].first = begin;
    m_nodes[nodeIndex].count = std::uint16_t(n);
    return nodeIndex;
  };
  if (n <= std::uint32_t(maxLeafSize)) return makeLeaf();

  // Binned SAH along the centroid bounds' longest axis.
  const int axis = centroidBounds.longestAxis();
  const float lo = centroidBounds.lo[axis];
  const float extent = centroidBounds.hi[axis] - lo;
  std::uint32_t mid = begin;
  // The traversal stack has a fixed size, so the depth is bounded by
  // construction rather than by the distribution of the boxes: past
  // kMaxBuildDepth / 2 (which SAH splits of real scenes do not reach) median
  // splits halve the count per level, and 2^32 primitives need 32 more.
  const bool medianOnly = depth >= kMaxBuildDepth / 2;
  if (extent > 0.0f && !medianOnly) {
    std::array<Bin, kBins> bins{};
    // Centroids near both ends of the float range make the extent overflow
    // to infinity, and (c - lo) * (kBins / inf) a NaN bin index (fuzz_edits
    // found the crash): then the bins are found in double, which holds any
    // float difference.
    const float scale = float(kBins) / extent;
    const double wideScale = double(kBins) / (double(centroidBounds.hi[axis]) - double(lo));
    const bool wide = !std::isfinite(extent);
    const auto binOf = [&](std::uint32_t prim) {
      const float c = centroids[prim][axis];
      return std::min(kBins - 1, wide ? int((double(c) - double(lo)) * wideScale) : int((c - lo) * scale));
    };
    for (std::uint32_t i = begin; i < end; ++i) {
      Bin& b = bins[binOf(m_primIndices[i])];
      b.bounds.extend(boxes[m_primIndices[i]]);
      ++b.count;
    }
    // Sweep from the right for suffix areas, then from the left for the cost.
    std::array<float, kBins> rightArea{};
    std::array<std::uint32_t, kBins> rightCount{};
    Aabb acc;
    std::uint32_t cnt = 0;
    for (int i = kBins - 1; i > 0; --i) {
      acc.extend(bins[i].bounds);
      cnt += bins[i].count;
      rightArea[i] = acc.isEmpty() ? 0.0f : acc.surfaceArea();
      rightCount[i] = cnt;
    }
    float bestCost = kInfinity;
    int bestSplit = -1;
    acc = Aabb{};
    cnt = 0;
    for (int i = 1; i < kBins; ++i) {
      acc.extend(bins[i - 1].bounds);
      cnt += bins[i - 1].count;
      if (cnt == 0 || rightCount[i] == 0) continue;
      const float cost = acc.surfaceArea() * float(cnt) + rightArea[i] * float(rightCount[i]);
      if (cost < bestCost) { bestCost = cost; bestSplit = i; }
    }
    const float leafCost = bounds.surfaceArea() * float(n);
    const float splitCost = kTraversalCost * bounds.surfaceArea() + bestCost;
    if (bestSplit > 0 && (splitCost < leafCost || n > 0xFFFFu)) {
      mid = std::uint32_t(std::partition(m_primIndices.begin() + begin, m_primIndices.begin() + end,
                                         [&](std::uint32_t p) { return binOf(p) < bestSplit; }) -
                          m_primIndices.begin());
    } else if (n <= 0xFFFFu && n <= std::uint32_t(4 * maxLeafSize)) {
      return makeLeaf();
    }
  }
  // Coincident centroids or an unhelpful SAH on a big node: split at the median.
  if (mid == begin || mid == end) {
    mid = begin + n / 2;
    std::nth_element(m_primIndices.begin() + begin, m_primIndices.begin() + mid, m_primIndices.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
  }
  m_nodes[nodeIndex].axis = std::uint16_t(axis);
  buildRecursive(boxes, centroids, begin, mid, maxLeafSize, depth + 1);
  const std::uint32_t right = buildRecursive(boxes, centroids, mid, end, maxLeafSize, depth + 1);
  m_nodes[nodeIndex].first = right;
  return nodeIndex;
}

void BvhTree::refit(std::span<const Aabb> boxes) {
  // Children always follow their parent in the array, so a reverse sweep
  // sees both children before the parent.
  for (std::size_t k = m_nodes.size(); k-- > 0;) {
    BvhNode& node = m_nodes[k];
    Aabb b;
    if (node.isLeaf()) {
      for (std::uint32_t i = 0; i < node.count; ++i) b.extend(boxes[m_primIndices[node.first + i]]);
    } else {
      b = unionOf(m_nodes[k + 1].bounds, m_nodes[node.first].bounds);
    }
    node.bounds = b;
  }
}

float BvhTree::sahCost() const {
  double cost = 0.0;
  for (const BvhNode& node : m_nodes) {
    if (node.bounds.isEmpty()) continue;
    cost += double(node.bounds.surfaceArea()) * (node.isLeaf() ? double(node.count) : double(kTraversalCost));
  }
  return float(cost);
}

void BvhTree::verify(std::span<const Aabb> boxes) const {
  const auto within = [](const Aabb& inner, const Aabb& outer) { return inner.isEmpty() || outer.contains(inner); };
  std::vector<std::uint8_t> seen(boxes.size(), 0);
  for (std::size_t n = 0; n < m_nodes.size(); ++n) {
    const BvhNode& node = m_nodes[n];
    if (node.isLeaf()) {
      HGRID_CHECK(std::size_t(node.first) + node.count <= m_primIndices.size(), "leaf " << n << " runs past the primitives");
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const std::uint32_t prim = m_primIndices[i];
        HGRID_CHECK(prim < boxes.size() && !seen[prim], "primitive " << prim << " of leaf " << n << " unknown or in two leaves");
        seen[prim] = 1;
        HGRID_CHECK(within(boxes[prim], node.bounds), "leaf " << n << "'s box does not contain primitive " << prim);
      }
      continue;
    }
    HGRID_CHECK(n + 1 < m_nodes.size() && node.first > n + 1 && node.first < m_nodes.size(),
                "inner node " << n << " has children out of order");
    for (const std::size_t child : {n + 1, std::size_t(node.first)})
      HGRID_CHECK(within(m_nodes[child].bounds, node.bounds), "node " << n << "'s box does not contain child " << child);
  }
  for (std::size_t prim = 0; prim < boxes.size(); ++prim)
    HGRID_CHECK(seen[prim] || m_nodes.empty(), "primitive " << prim << " is in no leaf");
}

}  // namespace hgrid
