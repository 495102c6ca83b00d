// Coherent packets through the wrapped grids (ray_packet.h for the paper
// and the packet rules): the batch queries of WrappedGrid for coherent rays.
//
// A packet is walked down the levels as the single ray's Fig. 2 walk is, but
// a slice at a time: along the packet's dominant axis k, in LOGICAL cell
// coordinates, a slice of the top level, then its children at the level
// below, depth first in the packet's direction, so slices are met in the
// order the rays cross their entry planes whatever their level. The rays
// are held in a frame where every direction component is positive
// (packet_slice.h), so a slice costs the packet one SIMD pass over its rays
// rather than a pass of its own per ray: each ray's segment there (its
// entry and end, clipped to the box and to its best hit so far) gives padded
// u and v ranges, their union the packet's rectangle of cells, and one SIMD
// compare per column and per row the rays over it (Wald et al.'s frustum,
// kept per ray so that a cell is tested only by the rays that cross it). A
// ray the frame cannot hold to within a quarter of a cell (a far origin, a
// direction nearly across the slices) is answered by the single-ray walk. A
// cell some ray covers is visited: if its occupancy bit is set its entries
// are filtered by the outside tags exactly as the single-ray walk does,
// against that logical cell, and each object is tested against the rays
// over the cell that have not tested it (PacketMailbox). The slice's
// children are visited by the rays over a cell with occupied cells below it
// (the occupancy counts), and only by those: the empty-space skip, per ray
// as in the single-ray walk. A packet steps over the levels that hold no
// object, to the slices of the next level down that holds any. A brick
// (grid_bricks.h) is one entry of a cell: the rays over the cell that have
// not met it walk its BVH together, and its objects are tested as a cell's
// are. A ray leaves the packet once a slice's entry lies beyond its end (its
// best hit, for closest hits); the packet ends when no ray is left.
//
// The answer is the single ray's. Both walks test every object a ray can hit
// before its closest hit, with the same kernels over (tMin, bound); the
// closest hit is then the same object unless two objects hit within a few
// ulps of each other, where the order of the tests decides (and where the
// triangle kernel's scaled interval test rounds): a packet watches for a
// second hit up to 2^-17 relative beyond its best, and such a ray is answered
// by the single-ray walk instead; a mesh instance, whose BVH the rays walk
// together (mesh_blas.h), reports a second hit of its own within the margin
// the same way. Any-hit answers are a disjunction over the same tests with
// the same interval, so they agree as they are.
#include <algorithm>
#include <bit>
#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include "accel/bvh/wide_bvh_packet.h"
#include "accel/kernels/packet_boxes.h"
#include "accel/kernels/packet_shape_test.h"
#include "accel/kernels/packet_slice.h"
#include "accel/ray_packet.h"
#include "accel/grid/wrapped_grid.h"

namespace hgrid {

namespace {

// Thread-local scratch of a packet walk, so a query allocates nothing once
// warm: the rays ready for the kernels (packet_objects.h), the rays in
// double for the frame's set-up, the packet in its slice frame, the rays
// over each column of a slice's cells, the kernels' answers, and the
// mailbox.
struct PacketScratch {
  PacketObjectRays rays;
  PacketDoubleRays doubles;
  PacketFrame frame;
  std::vector<RayMask> overU;
  PacketObjectHits hits;
  PacketMailbox mailbox;
  // The rays' constants for a BVH walk, made when the packet first meets a
  // brick.
  std::vector<WideRay> wide;
  bool wideReady = false;
  PacketBoxRays boxes;
  bool boxesReady = false;

  const std::vector<WideRay>& wideRays() {
    if (!wideReady) {
      wide.clear();
      for (const TraceRay& ray : rays.trace()) wide.emplace_back(ray);
      wideReady = true;
    }
    return wide;
  }
  const PacketBoxRays& boxRays() {
    if (!boxesReady) {
      boxes.set(rays.spheres, rays.tMin, rays.count());
      boxesReady = true;
    }
    return boxes;
  }
};

PacketScratch& packetScratch() {
  thread_local PacketScratch scratch;
  return scratch;
}

// The lanes of four the packet kernels compute for the rays of a mask: one
// group per non-empty quarter of a byte.
inline std::uint64_t groupLanes(RayMask rays) {
  const RayMask any = (rays | rays >> 1 | rays >> 2 | rays >> 3) & 0x1111111111111111ull;
  return 4u * std::uint64_t(std::popcount(any));
}

// What testing an object against the rays `rays` of a packet counts.
inline void countPacketTest(TraversalCounters* counters, RayMask rays) {
  if (counters == nullptr) return;
  ++counters->packetTests;
  counters->rayTests += std::uint64_t(std::popcount(rays));
  counters->laneSlots += groupLanes(rays);
}

// The live objects of a brick's slots [first, end) against the rays `which`
// of a packet still active.
template <class Packet>
void testBrickMembers(Packet& packet, const GridBrick& brick, std::uint32_t first, std::uint32_t end, RayMask which,
                      TraversalCounters* counters) {
  for (std::uint32_t i = first; i < end; ++i) {
    if (brick.dead[i]) continue;
    const RayMask todo = which & packet.active();
    if (todo == 0) return;
    countPacketTest(counters, todo);
    packet.test(brick.members[i], todo);
  }
}

// A brick's objects against the rays `rays` of a packet (grid_bricks.h):
// the rays walk its BVH together (wide_bvh_packet.h), each entering the
// children its own slab test enters within its bound, decided for 4 to 16
// rays per instruction (packet_boxes.h) unless a ray needs its own test;
// its loose objects come after. Packet is ClosestPacket or OccludedPacket
// below.
template <class Packet>
struct BrickPacketQuery {
  Packet& packet;
  const GridBrick& brick;
  const std::vector<WideRay>& rays;
  const PacketBoxRays* boxes;  // null: the per-ray node test
  TraversalCounters* counters;
  const PacketBoxKernels& kernels = activePacketBoxKernels();

  bool enterChildren(const WideBvhNode& node, RayMask which, RayMask (&children)[4],
                     float (*tEntry)[kMaxPacketRays]) const {
    if (boxes == nullptr) return false;
    kernels.enter(*boxes, node, packet.bounds(), which, children, tEntry);
    return true;
  }

  const WideRay& wide(int i) const { return rays[std::size_t(i)]; }
  float tMin(int i) const { return packet.tMin(i); }
  float bound(int i) const { return packet.bound(i); }
  auto leaf(std::uint32_t first, std::uint32_t count, RayMask which) {
    testBrickMembers(packet, brick, first, first + count, which, counters);
    if constexpr (Packet::kAnyHit) return which & ~packet.active();
  }
};

template <class Packet>
void testBrickPacket(Packet& packet, PacketScratch& scratch, const GridBrick& brick, RayMask rays,
                     TraversalCounters* counters) {
  if (brick.built != 0) {
    const PacketBoxRays& boxes = scratch.boxRays();
    const bool simd = boxes.valid && activePacketBoxKernels().enter != nullptr;
    BrickPacketQuery<Packet> query{packet, brick, simd ? scratch.wide : scratch.wideRays(), simd ? &boxes : nullptr,
                                   counters};
    if constexpr (Packet::kAnyHit)
      widePacketAnyHit(brick.bvh, rays, query);
    else
      widePacketClosestHit(brick.bvh, rays, query);
  }
  testBrickMembers(packet, brick, brick.built, std::uint32_t(brick.members.size()), rays, counters);
}

// The closest-hit state of a packet's rays. bound[r] is the kernel's tMax:
// the ray's tMax until it hits, then its best t plus the near-tie margin.
class ClosestPacket {
 public:
  ClosestPacket(const SceneGeometry& geometry, PacketScratch& scratch, RayMask active)
      : m_geometry(geometry), m_scratch(scratch), m_active(active) {
    std::fill(std::begin(m_bound), std::end(m_bound), 0.0f);  // the padding lanes
    for (int r = 0; r < scratch.rays.count(); ++r) {
      m_best[r] = scratch.rays.tMax[r];
      m_bound[r] = scratch.rays.tMax[r];
      m_runnerUp[r] = kInfinity;
      m_hits[r] = Hit{};
    }
  }

  static constexpr bool kAnyHit = false;
  RayMask active() const { return m_active; }
  float tMin(int r) const { return m_scratch.rays.tMin[r]; }
  float bound(int r) const { return m_bound[r]; }
  const float* bounds() const { return m_bound; }
  void testBrick(const GridBrick& brick, RayMask rays, TraversalCounters* counters) {
    testBrickPacket(*this, m_scratch, brick, rays, counters);
  }
  void test(GeometryId id, RayMask rays) {
    const HotShape& shape = m_geometry.hot(id);
    if (shape.kind == ShapeKind::Sphere || shape.kind == ShapeKind::Triangle) {
      testPacketShape(m_kernels, m_scratch.rays, shape, rays, m_bound, m_scratch.hits,
                      [&](int r, float t, float u, float v) { offer(r, Hit{t, id, 0, u, v}); });
      return;
    }
    if (shape.kind == ShapeKind::Mesh) {
      // The instance's BVH walked by these rays together; a second hit of
      // the mesh within the margin is a near tie as another object's is.
      const std::span<const BlasPacketRay> answers =
          m_geometry.intersectMeshPacket(id, m_scratch.rays.trace(), rays, m_bound);
      const BlasPacketRay* answer = answers.data();
      forEachRay(rays, [&](int r) {
        const BlasPacketRay& a = *answer++;
        if (!a.found) return;
        offer(r, a.hitOf(id));
        m_runnerUp[r] = std::min(m_runnerUp[r], a.runnerUp);
      });
      return;
    }
    const std::span<const TraceRay> trace = m_scratch.rays.trace();
    forEachRay(rays, [&](int r) {
      const TraceRay& ray = trace[std::size_t(r)];
      Hit h;
      if (m_geometry.intersect(id, ray, ray.ray.tMin, m_bound[r], h)) offer(r, h);
    });
  }

  bool found(int r) const { return m_found >> r & 1; }
  const Hit& hit(int r) const { return m_hits[r]; }
  // Another object hit within the margin of the best: the order of tests
  // may decide, so the single-ray walk answers this ray.
  bool nearTie(int r) const { return found(r) && m_runnerUp[r] < m_bound[r]; }

 private:
  void offer(int r, const Hit& h) {
    if (found(r) && h.object == m_hits[r].object) return;  // tested again after an eviction
    if (h.t < m_best[r]) {
      if (found(r)) m_runnerUp[r] = std::min(m_runnerUp[r], m_best[r]);
      m_best[r] = h.t;
      m_hits[r] = h;
      m_found |= RayMask(1) << r;
      m_bound[r] = nearTieBound(h.t, m_scratch.rays.tMax[r]);
      m_scratch.frame.endAt(r, m_bound[r]);
    } else {
      m_runnerUp[r] = std::min(m_runnerUp[r], h.t);
    }
  }

  const SceneGeometry& m_geometry;
  PacketScratch& m_scratch;
  const PacketObjectKernels& m_kernels = activePacketObjectKernels();
  RayMask m_active;
  RayMask m_found = 0;
  float m_best[kMaxPacketRays];
  alignas(64) float m_bound[kMaxPacketRays];
  float m_runnerUp[kMaxPacketRays];
  Hit m_hits[kMaxPacketRays];
};

// The any-hit state: a ray drops out of the packet once blocked.
class OccludedPacket {
 public:
  OccludedPacket(const SceneGeometry& geometry, PacketScratch& scratch, RayMask active)
      : m_geometry(geometry), m_scratch(scratch), m_active(active) {
    std::fill(std::begin(m_tMax), std::end(m_tMax), 0.0f);  // the padding lanes
    for (int r = 0; r < scratch.rays.count(); ++r) m_tMax[r] = scratch.rays.tMax[r];
  }

  static constexpr bool kAnyHit = true;
  RayMask active() const { return m_active; }
  float tMin(int r) const { return m_scratch.rays.tMin[r]; }
  float bound(int r) const { return m_tMax[r]; }
  const float* bounds() const { return m_tMax; }
  void testBrick(const GridBrick& brick, RayMask rays, TraversalCounters* counters) {
    testBrickPacket(*this, m_scratch, brick, rays, counters);
  }
  void test(GeometryId id, RayMask rays) {
    const HotShape& shape = m_geometry.hot(id);
    if (shape.kind == ShapeKind::Sphere || shape.kind == ShapeKind::Triangle) {
      testPacketShape(m_kernels, m_scratch.rays, shape, rays, m_tMax, m_scratch.hits,
                      [&](int r, float, float, float) { block(r); });
      return;
    }
    if (shape.kind == ShapeKind::Mesh) {
      forEachRay(m_geometry.occludedMeshPacket(id, m_scratch.rays.trace(), rays), [&](int r) { block(r); });
      return;
    }
    const std::span<const TraceRay> trace = m_scratch.rays.trace();
    forEachRay(rays, [&](int r) {
      const TraceRay& ray = trace[std::size_t(r)];
      if (m_geometry.occluded(id, ray, ray.ray.tMin, ray.ray.tMax)) block(r);
    });
  }
  bool blocked(int r) const { return m_blocked >> r & 1; }

 private:
  void block(int r) {
    m_active &= ~(RayMask(1) << r);
    m_blocked |= RayMask(1) << r;
  }

  const SceneGeometry& m_geometry;
  PacketScratch& m_scratch;
  const PacketObjectKernels& m_kernels = activePacketObjectKernels();
  RayMask m_active;
  RayMask m_blocked = 0;
  alignas(64) float m_tMax[kMaxPacketRays];
};

// floor(x) as an int, x clamped to the logical cells' magnitude.
inline int floorCell(double x) { return floorClamped(x, double(kMaxLogicalCell)); }

}  // namespace

WrappedGrid::PacketRays WrappedGrid::preparePacket(std::span<const Ray> rays,
                                                   std::span<const std::uint32_t> members) const {
  PacketScratch& scratch = packetScratch();
  scratch.rays.clear();
  scratch.wideReady = false;
  scratch.boxesReady = false;
  for (const std::uint32_t i : members) scratch.rays.add(rays[i]);
  scratch.rays.finish();
  const SpherePacketRays& c = scratch.rays.spheres;
  const float* const origins[3] = {c.ox, c.oy, c.oz};
  const float* const directions[3] = {c.dx, c.dy, c.dz};
  scratch.doubles.convert(origins, directions, scratch.rays.tMin, scratch.rays.tMax, scratch.rays.count());

  FrameLattice lattice;
  const GridLattice& leaf = m_levels[0];
  for (int a = 0; a < 3; ++a) {
    lattice.boxLo[a] = leaf.boundary(a, m_logical.lo[a]);
    lattice.boxHi[a] = leaf.boundary(a, m_logical.hi[a] + 1);
    lattice.origin[a] = leaf.origin()[a];
    lattice.cellSize[a] = leaf.cellSize()[a];
  }
  lattice.topShift = m_shiftPerLevel * (int(m_levels.size()) - 1);
  lattice.maxCell = double(kMaxLogicalCell);
  const FramedRays framed = activePacketSliceKernels().frame(scratch.doubles, lattice, scratch.frame);
  return {framed.active, framed.alone};
}

template <bool kCount, class Query>
void WrappedGrid::walkPacket(Query& query, TraversalCounters* counters) const {
  PacketScratch& scratch = packetScratch();
  PacketFrame& f = scratch.frame;
  const int k = f.k, u = f.u, v = f.v;
  const int top = int(m_levels.size()) - 1;
  const PacketSliceKernels& kernels = activePacketSliceKernels();
  PacketMailbox& mailbox = scratch.mailbox;
  mailbox.start();
  // Each level's logical cells in frame cells (mirrored axes reversed).
  CellRange ranges[32];
  HGRID_DCHECK(m_levels.size() <= std::size(ranges), m_levels.size() << " levels");
  for (int l = 0; l <= top; ++l) {
    const CellRange logical = m_logical.shifted(m_shiftPerLevel * l);
    for (int a = 0; a < 3; ++a) {
      ranges[l].lo[a] = f.flip[a] ? ~logical.hi[a] : logical.lo[a];
      ranges[l].hi[a] = f.flip[a] ? ~logical.lo[a] : logical.hi[a];
    }
  }
  // Per level, the next level down that holds objects (-1: none), to which
  // the slices of a level lead.
  int below[32];
  for (int l = 0, next = -1; l <= top; ++l) {
    below[l] = next;
    if (m_levelObjects[std::size_t(l)] != 0) next = l;
  }
  // Rays not yet past their end. Slices are visited in the order their
  // entry planes are crossed, whatever their level, so a ray past its end
  // at one slice is past it at every later one.
  RayMask live = query.active();

  // Slice i (frame cells) of level l for the rays of `candidates`: the
  // objects of its cells the rays cover, then the slices within it of the
  // next level down that holds objects, in the packet's order, for the rays
  // over a cell with anything below it. False once no ray is left.
  const auto visit = [&](auto&& self, int l, int i, RayMask candidates) -> bool {
    live &= query.active();
    if (live == 0) return false;
    const int shift = m_shiftPerLevel * l;
    const float size = float(1 << shift);  // leaf cells per cell of this level
    const CellRange& range = ranges[l];
    const float kLo = float(i * (1 << shift) - f.ref[k]);
    const SliceRays slice = kernels.slice(f, kLo, kLo + size, candidates & live);
    if constexpr (kCount) ++counters->slices;
    live &= ~slice.past;
    if (slice.inSlice == 0) return live != 0;
    // The packet's rectangle of cells (the reference is a multiple of the
    // cell: scaling by a power of two is exact).
    const int u0 = std::max(floorCell(slice.uLo / size) + (f.ref[u] >> shift), range.lo[u]);
    const int u1 = std::min(floorCell(slice.uHi / size) + (f.ref[u] >> shift), range.hi[u]);
    const int v0 = std::max(floorCell(slice.vLo / size) + (f.ref[v] >> shift), range.lo[v]);
    const int v1 = std::min(floorCell(slice.vHi / size) + (f.ref[v] >> shift), range.hi[v]);
    if (u0 > u1 || v0 > v1) return live != 0;
    // The rays over each column and row: a cell's rays are those over both,
    // as each ray's cells form a rectangle.
    const auto raysOver = [&](const float* lo, const float* hi, int c, int origin) {
      const float a = float(c * (1 << shift) - origin);
      return kernels.over(lo, hi, f.lanes, a, a + size) & slice.inSlice;
    };
    scratch.overU.resize(std::size_t(u1 - u0 + 1));
    for (int c = u0; c <= u1; ++c)
      scratch.overU[std::size_t(c - u0)] = u0 == u1 ? slice.inSlice : raysOver(f.uLo, f.uHi, c, f.ref[u]);

    const bool hasObjects = m_levelObjects[std::size_t(l)] != 0;
    RayMask raysBelow = 0;  // rays over a cell with occupied cells below it
    glm::ivec3 logical;
    logical[k] = i ^ f.flip[k];
    for (int cv = v0; cv <= v1; ++cv) {
      const RayMask rowRays = v0 == v1 ? slice.inSlice : raysOver(f.vLo, f.vHi, cv, f.ref[v]);
      if (rowRays == 0) continue;
      logical[v] = cv ^ f.flip[v];
      for (int cu = u0; cu <= u1; ++cu) {
        const RayMask cellRays = rowRays & scratch.overU[std::size_t(cu - u0)];
        if (cellRays == 0) continue;
        if constexpr (kCount) ++counters->packetCells;
        logical[u] = cu ^ f.flip[u];
        const LevelCellIndex::Cell cell = m_levelCells.ofLogical(l, logical);
        if (l > 0 && (cellRays & ~raysBelow) != 0 && m_occupied.occupiedBelow(cell.index) != 0) raysBelow |= cellRays;
        if (!hasObjects || !m_occupied.test(cell.index)) continue;
        for (const CellEntry& entry : m_cells.cell(cell.index)) {
          // Fig. 1, as in walk(): against the logical cell visited.
          if (entry.brick) {
            const GridBrick& brick = m_bricks.brick(entry.id);
            if (entry.outside ? !brick.range.contains(logical) : !cell.insidePhysical) continue;
            const RayMask todo = mailbox.untested(brickMailboxKey(entry.id), cellRays & query.active());
            if (todo != 0) query.testBrick(brick, todo, kCount ? counters : nullptr);
            continue;
          }
          if (entry.outside ? !m_homeRange[entry.id].contains(logical) : !cell.insidePhysical) continue;
          const RayMask todo = mailbox.untested(entry.id, cellRays & query.active());
          if (todo == 0) continue;
          if constexpr (kCount) countPacketTest(counters, todo);
          query.test(entry.id, todo);
        }
      }
    }
    if (raysBelow == 0) return (live & query.active()) != 0;

    // The children: the slices within this one of the next level down
    // that holds objects (the levels between would only lead to it).
    const int d = below[l];
    if (d < 0) return (live & query.active()) != 0;
    const int span = m_shiftPerLevel * (l - d);
    const int c0 = std::max(i * (1 << span), ranges[d].lo[k]);
    const int c1 = std::min((i + 1) * (1 << span) - 1, ranges[d].hi[k]);
    for (int c = c0; c <= c1; ++c)
      if (!self(self, d, c, raysBelow)) return false;
    return true;
  };

  // The top level's slices, from the earliest of the rays' entry cells.
  const int topShift = m_shiftPerLevel * top;
  float kFirst = std::numeric_limits<float>::infinity();
  forEachRay(live, [&](int r) { kFirst = std::min(kFirst, f.kIn[r]); });
  const int first = std::max(floorCell(kFirst / float(1 << topShift)) + (f.ref[k] >> topShift), ranges[top].lo[k]);
  for (int i = first; i <= ranges[top].hi[k]; ++i)
    if (!visit(visit, top, i, live)) return;
}

void WrappedGrid::intersectPackets(std::span<const Ray> rays, std::span<Hit> hits,
                                   TraversalCounters* counters) const {
  if (m_objectCount == 0) {
    std::fill(hits.begin(), hits.end(), Hit{});
    return;
  }
  if (const GeometryId lone = loneObject(); lone != kInvalidGeometry) return intersectLone(lone, rays, hits);
  const auto single = [&](std::uint32_t i) {
    Hit hit;
    if (!intersect(rays[i], hit, counters)) hit = Hit{};
    hits[i] = hit;
  };
  formPackets(rays, single, [&](std::span<const std::uint32_t> members) {
    const PacketRays prepared = preparePacket(rays, members);
    ClosestPacket packet(*m_geometry, packetScratch(), prepared.active);
    if (counters) {
      ++counters->packets;
      walkPacket<true>(packet, counters);
    } else {
      walkPacket<false>(packet, nullptr);
    }
    for (std::size_t r = 0; r < members.size(); ++r) {
      if (packet.nearTie(int(r)) || (prepared.alone >> r & 1))
        single(members[r]);
      else
        hits[members[r]] = packet.found(int(r)) ? packet.hit(int(r)) : Hit{};
    }
  });
}

void WrappedGrid::occludedPackets(std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
  if (m_objectCount == 0) {
    std::fill(blocked.begin(), blocked.end(), std::uint8_t(0));
    return;
  }
  if (const GeometryId lone = loneObject(); lone != kInvalidGeometry) return occludedLone(lone, rays, blocked);
  const auto single = [&](std::uint32_t i) { blocked[i] = std::uint8_t(occluded(rays[i])); };
  formPackets(rays, single, [&](std::span<const std::uint32_t> members) {
    const PacketRays prepared = preparePacket(rays, members);
    OccludedPacket packet(*m_geometry, packetScratch(), prepared.active);
    walkPacket<false>(packet, nullptr);
    for (std::size_t r = 0; r < members.size(); ++r)
      blocked[members[r]] = std::uint8_t(prepared.alone >> r & 1 ? occluded(rays[members[r]]) : packet.blocked(int(r)));
  });
}

}  // namespace hgrid
