// Packet traversal of a WideBvh (wide_bvh.h): up to 64 rays walk the tree
// together, for the coherent rays a grid packet hands a mesh instance
// (mesh_blas.h, wrapped_grid_packets.cpp). A node is visited while some ray
// of the packet enters one of its children; each ray does the single-ray
// kernel's 4-wide slab test (intersectChildren of wide_bvh_traversal.h, with
// its own interval), so each ray's children are decided exactly as its
// single-ray walk decides them and a child is entered by the rays whose own
// test entered it. The packet pays for the node fetch, the ordering and the
// stack once instead of once per ray.
//
// Closest hits: children are visited in the order of the entry distances of
// the first ray at the node (one order for the packet; any order gives the
// same answers up to ties, which the caller detects). Each ray's bound (its
// limit, lowered by the caller's leaf test as it finds hits) culls its
// entries when they are popped: the entry distances of every ray at a node
// wait in a frame per node on the current path (a node's children are
// popped before anything its parent pushed, so the frames form a stack).
// Any hits: a ray leaves the packet once its leaf test says it is blocked.
//
// The query supplies, per ray i of the packet (bits of a RayMask):
// wide(i) (the WideRay), tMin(i), and bound(i) (closest: its current limit;
// any: its tMax); and leaf(first, count, rays), which tests a leaf for the
// rays `rays` (closest: lowering their bounds; any: returning those blocked).
// A query may also supply enterChildren(node, rays, children, tEntry), which
// decides what enterChildren below does, for all the rays at once (the SIMD
// kernels of packet_boxes.h).
#pragma once

#include <emmintrin.h>

#include <memory>
#include <vector>

#include "accel/ray_packet.h"
#include "accel/bvh/wide_bvh_traversal.h"

namespace hgrid {

namespace wide_bvh_packet_detail {

// A child waiting on the stack: an inner node (count 0) or a leaf's
// primitive run, the rays that entered it, and where their entry distances
// wait (the frame of its parent and its slot there).
struct Entry {
  std::uint32_t index;
  std::uint16_t count;
  std::uint8_t slot;
  std::uint8_t frame;
  RayMask rays;
};
static_assert(BvhTree::kMaxDepth < 255, "frame indices fit a byte");

// Each ray's entry distance of a node's four children: t[child][ray].
struct alignas(64) Frame {
  float t[WideBvhNode::kWidth][kMaxPacketRays];
};

// The frames of one traversal: one per node on the current path, at most
// the tree's depth (a collapsed tree is no deeper than its binary tree,
// test_wide_bvh.cpp). A traversal may run inside another's leaf test (a
// mesh instance in a brick of the grid, grid_bricks.h), so each nesting
// depth of a thread has frames of its own.
class FrameLease {
 public:
  FrameLease() {
    if (std::size_t(depth()) == levels().size())
      levels().push_back(std::make_unique<Frame[]>(BvhTree::kMaxDepth + 1));
    m_frames = levels()[std::size_t(depth()++)].get();
  }
  ~FrameLease() { --depth(); }
  FrameLease(const FrameLease&) = delete;
  FrameLease& operator=(const FrameLease&) = delete;
  Frame& operator[](std::size_t i) const { return m_frames[i]; }

 private:
  static std::vector<std::unique_ptr<Frame[]>>& levels() {
    thread_local std::vector<std::unique_ptr<Frame[]>> storage;
    return storage;
  }
  static int& depth() {
    thread_local int nesting = 0;
    return nesting;
  }
  Frame* m_frames;
};

// Per ray of `rays`: its children of `node` as bits (children[c] gets the
// rays that entered child c), and, when `frame`, its entry distances there.
template <class Query>
inline void enterChildren(const WideBvhNode& node, Query& q, RayMask rays, RayMask (&children)[4], Frame* frame) {
  if constexpr (requires { q.enterChildren(node, rays, children, frame->t); }) {
    alignas(64) static thread_local Frame unused;
    if (q.enterChildren(node, rays, children, frame != nullptr ? frame->t : unused.t)) return;
  }
  forEachRay(rays, [&](int i) {
    const WideRay& ray = q.wide(i);
    const __m128 tMin = _mm_set1_ps(q.tMin(i)), tMax = _mm_set1_ps(q.bound(i));
    __m128 tEntry;
    const int mask = ray.anyParallel ? intersectChildren<true>(node, ray, tMin, tMax, tEntry)
                                     : intersectChildren<false>(node, ray, tMin, tMax, tEntry);
    if (frame != nullptr) {
      alignas(16) float t[4];
      _mm_store_ps(t, tEntry);
      for (int c = 0; c < WideBvhNode::kWidth; ++c) frame->t[c][i] = t[c];
    }
    for (int c = 0; c < WideBvhNode::kWidth; ++c) children[c] |= RayMask(mask >> c & 1) << i;
  });
}

}  // namespace wide_bvh_packet_detail

// Closest hits of the rays `rays` (see the header comment for the query).
template <class Query>
void widePacketClosestHit(const WideBvh& bvh, RayMask rays, Query& q) {
  namespace detail = wide_bvh_packet_detail;
  if (bvh.empty() || rays == 0) return;
  const WideBvhNode* nodes = bvh.nodes().data();
  const detail::FrameLease frames;
  detail::Entry stack[wide_bvh_detail::kStackSize];
  int top = 0;
  int frameTop = 0;  // frames [0, frameTop) belong to nodes on the current path
  detail::Entry cur{0, 0, 0, 0, rays};
  for (;;) {
    if (cur.count == 0) {
      const WideBvhNode& node = nodes[cur.index];
      const int f = frameTop;
      detail::Frame& frame = frames[std::size_t(f)];
      RayMask children[4] = {0, 0, 0, 0};
      detail::enterChildren(node, q, cur.rays, children, &frame);
      // The first ray's entry order, lane order on ties.
      const int lead = std::countr_zero(cur.rays);
      int order[4];
      int n = 0;
      for (int c = 0; c < node.childCount; ++c) {
        if (children[c] == 0) continue;
        int j = n++;
        for (; j > 0 && frame.t[order[j - 1]][lead] > frame.t[c][lead]; --j) order[j] = order[j - 1];
        order[j] = c;
      }
      if (n != 0) {
        ++frameTop;
        const auto entry = [&](int c) {
          return detail::Entry{node.child[c], node.count[c], std::uint8_t(c), std::uint8_t(f), children[c]};
        };
        for (int k = n - 1; k >= 1; --k) stack[top++] = entry(order[k]);
        cur = entry(order[0]);  // its rays' entries were just decided: nothing to cull
        continue;
      }
    } else {
      q.leaf(cur.index, cur.count, cur.rays);
    }
    // Pop the next entry some ray can still find a closer hit in: a ray
    // whose bound fell below its entry distance drops out of it.
    for (;;) {
      if (top == 0) return;
      cur = stack[--top];
      frameTop = cur.frame + 1;  // the frames of the nodes below it are done
      const float* const t = frames[cur.frame].t[cur.slot];
      RayMask live = cur.rays;
      forEachRay(cur.rays, [&](int i) {
        if (t[i] > q.bound(i)) live &= ~(RayMask(1) << i);
      });
      cur.rays = live;
      if (live != 0) break;
    }
  }
}

// Any hits of the rays `rays`: the mask of those blocked.
template <class Query>
RayMask widePacketAnyHit(const WideBvh& bvh, RayMask rays, Query& q) {
  namespace detail = wide_bvh_packet_detail;
  if (bvh.empty()) return 0;
  const WideBvhNode* nodes = bvh.nodes().data();
  detail::Entry stack[wide_bvh_detail::kStackSize];
  int top = 0;
  stack[top++] = {0, 0, 0, 0, rays};
  RayMask blocked = 0;
  while (top > 0) {
    detail::Entry cur = stack[--top];
    cur.rays &= ~blocked;
    if (cur.rays == 0) continue;
    if (cur.count == 0) {
      const WideBvhNode& node = nodes[cur.index];
      RayMask children[4] = {0, 0, 0, 0};
      detail::enterChildren(node, q, cur.rays, children, nullptr);
      for (int c = 0; c < node.childCount; ++c)
        if (children[c] != 0) stack[top++] = {node.child[c], node.count[c], 0, 0, children[c]};
      continue;
    }
    blocked |= q.leaf(cur.index, cur.count, cur.rays);
    if (blocked == rays) break;
  }
  return blocked;
}

}  // namespace hgrid
