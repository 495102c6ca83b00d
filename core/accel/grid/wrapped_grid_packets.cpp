// Coherent packets through the wrapped grids (ray_packet.h for the paper
// and the packet rules): the batch queries of WrappedGrid for coherent rays.
//
// A packet is walked down the levels as the single ray's Fig. 2 walk is, but
// a slice at a time: along the packet's dominant axis k, in LOGICAL cell
// coordinates, a slice of the top level, then its children at the level
// below, depth first in the packet's direction, so slices are met in the
// order the rays cross their entry planes whatever their level. In a slice,
// each ray's segment (its entry and exit t, clipped to its interval and to
// its best hit so far) gives a rectangle of cells on the two other axes,
// padded by 1e-6 of a cell. A cell some ray's rectangle covers is visited:
// if its occupancy bit is set its entries are filtered by the outside tags
// exactly as the single-ray walk does, against that logical cell, and each
// object is tested against the rays whose rectangles cover the cell and
// that have not tested it (PacketMailbox). The slice's children are visited
// by the rays over a cell with occupied cells below it (the occupancy
// counts), and only by those: the empty-space skip, per ray as in the
// single-ray walk; levels holding no object only lead to their children. A
// ray leaves the packet once a slice's entry lies beyond its end (its best
// hit, for closest hits); the packet ends when no ray is left.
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
#include <cmath>
#include <vector>

#include <emmintrin.h>

#include "accel/ray_packet.h"
#include "accel/grid/grid_packet_triangles.h"
#include "accel/grid/wrapped_grid.h"
#include "geometry/sphere_packet.h"

namespace hgrid {

namespace {

// Thread-local scratch of a packet walk, so a query allocates nothing once
// warm: the rays ready for the kernels (as TraceRays for the scalar ones,
// as components for the sphere kernel, as shear constants for the triangle
// kernel, and their tMin), and the rays over each column and row of a
// slice's cells.
struct PacketScratch {
  std::vector<TraceRay> rays;
  SpherePacketRays sphereRays;  // padded to a multiple of 4 rays with copies of the first
  TrianglePacketRays triangleRays;
  alignas(16) float tMin[kMaxPacketRays];
  std::vector<RayMask> overU, overV;
};

PacketScratch& packetScratch() {
  thread_local PacketScratch scratch;
  return scratch;
}

// The rays of `rays` against one sphere (its HotShape), in the packet's
// groups of four consecutive rays (8x8 camera rays give half rows), each over
// (tMin[r], tMax[r]); hit(r, t) for each that hits. A group's rays not in
// `rays` are computed and ignored.
template <class OnHit>
void testSphereLanes(const PacketScratch& scratch, const float* sphere, RayMask rays, const float* tMax,
                     OnHit&& hit) {
  while (rays != 0) {
    const int first = std::countr_zero(rays) & ~3;
    const int group = int(rays >> first & 0xFu);
    rays &= ~(RayMask(0xF) << first);
    float t[4];
    const int hits = intersectSphereRayGroup(scratch.sphereRays, first, sphere, scratch.tMin, tMax, t) & group;
    for (int j = 0; j < 4; ++j)
      if (hits >> j & 1) hit(first + j, t[j]);
  }
}

// The closest-hit state of a packet's rays. bound[r] is the kernel's tMax:
// the ray's tMax until it hits, then its best t plus the near-tie margin.
class ClosestPacket {
 public:
  ClosestPacket(const SceneGeometry& geometry, const PacketScratch& scratch, RayMask active)
      : m_geometry(geometry), m_scratch(scratch), m_active(active) {
    std::fill(std::begin(m_bound), std::end(m_bound), 0.0f);  // the padding lanes
    for (std::size_t r = 0; r < scratch.rays.size(); ++r) {
      m_best[r] = scratch.rays[r].ray.tMax;
      m_bound[r] = scratch.rays[r].ray.tMax;
      m_runnerUp[r] = kInfinity;
      m_hits[r] = Hit{};
    }
  }

  RayMask active() const { return m_active; }
  double tEnd(int r, double tExit) const {
    return m_found >> r & 1 ? std::min(tExit, double(m_bound[r]) * (1.0 + 1e-9)) : tExit;
  }
  void test(GeometryId id, RayMask rays) {
    const HotShape& shape = m_geometry.hot(id);
    if (shape.kind == ShapeKind::Sphere) {
      testSphereLanes(m_scratch, &shape.p0.x, rays, m_bound,
                      [&](int r, float t) { offer(r, Hit{t, id, 0, 0.0f, 0.0f}); });
      return;
    }
    if (shape.kind == ShapeKind::Triangle) {
      testTriangleRays(m_scratch.triangleRays, m_scratch.rays, shape, rays, m_scratch.tMin, m_bound,
                       [&](int r, const TriangleHit& h) { offer(r, Hit{h.t, id, 0, h.u, h.v}); });
      return;
    }
    if (shape.kind == ShapeKind::Mesh) {
      // The instance's BVH walked by these rays together; a second hit of
      // the mesh within the margin is a near tie as another object's is.
      const std::span<const BlasPacketRay> answers = m_geometry.intersectMeshPacket(id, m_scratch.rays, rays, m_bound);
      const BlasPacketRay* answer = answers.data();
      forEachRay(rays, [&](int r) {
        const BlasPacketRay& a = *answer++;
        if (!a.found) return;
        offer(r, a.hitOf(id));
        m_runnerUp[r] = std::min(m_runnerUp[r], a.runnerUp);
      });
      return;
    }
    forEachRay(rays, [&](int r) {
      const TraceRay& ray = m_scratch.rays[std::size_t(r)];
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
      m_bound[r] = nearTieBound(h.t, m_scratch.rays[std::size_t(r)].ray.tMax);
    } else {
      m_runnerUp[r] = std::min(m_runnerUp[r], h.t);
    }
  }

  const SceneGeometry& m_geometry;
  const PacketScratch& m_scratch;
  RayMask m_active;
  RayMask m_found = 0;
  float m_best[kMaxPacketRays];
  alignas(16) float m_bound[kMaxPacketRays];
  float m_runnerUp[kMaxPacketRays];
  Hit m_hits[kMaxPacketRays];
};

// The any-hit state: a ray drops out of the packet once blocked.
class OccludedPacket {
 public:
  OccludedPacket(const SceneGeometry& geometry, const PacketScratch& scratch, RayMask active)
      : m_geometry(geometry), m_scratch(scratch), m_active(active) {
    std::fill(std::begin(m_tMax), std::end(m_tMax), 0.0f);  // the padding lanes
    for (std::size_t r = 0; r < scratch.rays.size(); ++r) m_tMax[r] = scratch.rays[r].ray.tMax;
  }

  RayMask active() const { return m_active; }
  double tEnd(int, double tExit) const { return tExit; }
  void test(GeometryId id, RayMask rays) {
    const HotShape& shape = m_geometry.hot(id);
    if (shape.kind == ShapeKind::Sphere) {
      testSphereLanes(m_scratch, &shape.p0.x, rays, m_tMax, [&](int r, float) { block(r); });
      return;
    }
    if (shape.kind == ShapeKind::Triangle) {
      testTriangleRays(m_scratch.triangleRays, m_scratch.rays, shape, rays, m_scratch.tMin, m_tMax,
                       [&](int r, const TriangleHit&) { block(r); });
      return;
    }
    if (shape.kind == ShapeKind::Mesh) {
      forEachRay(m_geometry.occludedMeshPacket(id, m_scratch.rays, rays), [&](int r) { block(r); });
      return;
    }
    forEachRay(rays, [&](int r) {
      const TraceRay& ray = m_scratch.rays[std::size_t(r)];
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
  const PacketScratch& m_scratch;
  RayMask m_active;
  RayMask m_blocked = 0;
  alignas(16) float m_tMax[kMaxPacketRays];
};

// The cells of two coordinates along one axis of a level (origin, 1 / cell
// size): the lower moved down and the upper up by a pad of 1e-6 of a cell
// plus double rounding of far coordinates, floored and clamped as
// GridLattice::cellCoordinate does. Both at once in SSE2, which converts two
// doubles to integers in one instruction: the traversal's hottest step.
inline void paddedCells(__m128d p, double origin, double invCell, int& lo, int& hi) {
  __m128d q = _mm_mul_pd(_mm_sub_pd(p, _mm_set1_pd(origin)), _mm_set1_pd(invCell));
  const __m128d magnitude = _mm_andnot_pd(_mm_set1_pd(-0.0), q);
  const __m128d pad = _mm_add_pd(_mm_set1_pd(1e-6), _mm_mul_pd(_mm_set1_pd(1e-12), magnitude));
  q = _mm_add_pd(q, _mm_mul_pd(_mm_setr_pd(-1.0, 1.0), pad));
  q = _mm_min_pd(_mm_max_pd(q, _mm_set1_pd(-double(kMaxLogicalCell))), _mm_set1_pd(double(kMaxLogicalCell)));
  const __m128i truncated = _mm_cvttpd_epi32(q);
  // Floor: one less where truncation rounded up (negative non-integers).
  const __m128i up = _mm_castpd_si128(_mm_cmpgt_pd(_mm_cvtepi32_pd(truncated), q));
  const __m128i cells = _mm_add_epi32(truncated, _mm_shuffle_epi32(up, _MM_SHUFFLE(3, 1, 2, 0)));
  lo = _mm_cvtsi128_si32(cells);
  hi = _mm_cvtsi128_si32(_mm_shuffle_epi32(cells, _MM_SHUFFLE(1, 1, 1, 1)));
}

// A ray's cells in one slice along the two other axes.
struct SliceRect {
  int u0, u1, v0, v1;
};

}  // namespace

void WrappedGrid::preparePacket(std::span<const Ray> rays, std::span<const std::uint32_t> members,
                                std::span<PacketLane> lanes, RayMask& active) const {
  // The logical box, by the boundary expression the 3D-DDA clips with.
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = m_levels[0].boundary(a, m_logical.lo[a]);
    hi[a] = m_levels[0].boundary(a, m_logical.hi[a] + 1);
  }
  PacketScratch& scratch = packetScratch();
  scratch.rays.clear();
  active = 0;
  for (std::size_t r = 0; r < members.size(); ++r) {
    const Ray& ray = rays[members[r]];
    scratch.rays.emplace_back(ray);
    scratch.sphereRays.set(int(r), ray);
    scratch.triangleRays.set(int(r), scratch.rays.back());
    scratch.tMin[r] = ray.tMin;
    lanes[r] = makePacketLane(ray, lo, hi);
    if (lanes[r].tEnter <= lanes[r].tExit) active |= RayMask(1) << r;
  }
  for (std::size_t r = members.size(); r % 4 != 0; ++r) {
    scratch.sphereRays.set(int(r), rays[members[0]]);
    scratch.tMin[r] = rays[members[0]].tMin;
  }
  scratch.triangleRays.finish(int(members.size()));
}

template <class Query>
void WrappedGrid::walkPacket(std::span<const PacketLane> lanes, Query& query) const {
  const int k = dominantAxis(lanes);
  const int u = k == 0 ? 1 : 0, v = k == 2 ? 1 : 2;
  const int step = lanes[0].d[k] > 0.0 ? 1 : -1;
  const int top = int(m_levels.size()) - 1;
  const int branching = 1 << m_shiftPerLevel;
  PacketScratch& scratch = packetScratch();
  PacketMailbox mailbox;
  SliceRect rects[kMaxPacketRays];
  // Rays not yet past their end. Slices are visited in the order their
  // entry planes are crossed, whatever their level, so a ray past its end
  // at one slice is past it at every later one.
  RayMask live = query.active();

  // Slice i of level l for the rays of `candidates`: the objects of its
  // cells the rays cover, then its children at level l - 1 in the packet's
  // order, for the rays over a cell with anything below it. False once no
  // ray is left.
  const auto visit = [&](auto&& self, int l, int i, RayMask candidates) -> bool {
    live &= query.active();
    if (live == 0) return false;
    const GridLattice& lattice = m_levels[std::size_t(l)];
    const CellRange range = m_logical.shifted(m_shiftPerLevel * l);
    const glm::dvec3& origin = lattice.origin();
    const glm::dvec3 invCell = 1.0 / lattice.cellSize();
    const double entryX = lattice.boundary(k, step > 0 ? i : i + 1);
    const double exitX = lattice.boundary(k, step > 0 ? i + 1 : i);

    // Each ray's segment in the slice, and the cells it covers.
    RayMask inSlice = 0;
    int uLo = range.hi[u] + 1, uHi = range.lo[u] - 1, vLo = range.hi[v] + 1, vHi = range.lo[v] - 1;
    forEachRay(candidates & live, [&](int r) {
      const PacketLane& lane = lanes[std::size_t(r)];
      const double tIn = (entryX - lane.o[k]) * lane.inv[k];
      const double tEnd = query.tEnd(r, lane.tExit);
      if (tIn > tEnd) {  // past its end
        live &= ~(RayMask(1) << r);
        return;
      }
      const double ta = std::max(tIn, lane.tEnter);
      const double tb = std::min((exitX - lane.o[k]) * lane.inv[k], tEnd);
      if (ta > tb) return;  // not there yet
      SliceRect rect;
      const __m128d t = _mm_setr_pd(ta, tb);
      const auto span = [&](int a, int& c0, int& c1) {
        // The segment's ends along a, lower first (the packet shares the
        // direction's sign), to cells padded outward.
        __m128d p = _mm_add_pd(_mm_set1_pd(lane.o[a]), _mm_mul_pd(t, _mm_set1_pd(lane.d[a])));
        if (lane.d[a] < 0.0) p = _mm_shuffle_pd(p, p, 1);
        paddedCells(p, origin[a], invCell[a], c0, c1);
        c0 = std::max(c0, range.lo[a]);
        c1 = std::min(c1, range.hi[a]);
        return c0 <= c1;
      };
      if (!span(u, rect.u0, rect.u1) || !span(v, rect.v0, rect.v1)) return;
      rects[r] = rect;
      inSlice |= RayMask(1) << r;
      uLo = std::min(uLo, rect.u0);
      uHi = std::max(uHi, rect.u1);
      vLo = std::min(vLo, rect.v0);
      vHi = std::max(vHi, rect.v1);
    });
    if (inSlice == 0) return live != 0;

    // The rays over each column and row: a cell's rays are those over
    // both, as each ray's cells form a rectangle.
    scratch.overU.assign(std::size_t(uHi - uLo + 1), 0);
    scratch.overV.assign(std::size_t(vHi - vLo + 1), 0);
    forEachRay(inSlice, [&](int r) {
      const RayMask bit = RayMask(1) << r;
      for (int c = rects[r].u0; c <= rects[r].u1; ++c) scratch.overU[std::size_t(c - uLo)] |= bit;
      for (int c = rects[r].v0; c <= rects[r].v1; ++c) scratch.overV[std::size_t(c - vLo)] |= bit;
    });

    const bool hasObjects = m_levelObjects[std::size_t(l)] != 0;
    RayMask raysBelow = 0;  // rays over a cell with occupied cells below it
    glm::ivec3 logical;
    logical[k] = i;
    for (int cv = vLo; cv <= vHi; ++cv) {
      const RayMask rowRays = scratch.overV[std::size_t(cv - vLo)];
      if (rowRays == 0) continue;
      logical[v] = cv;
      for (int cu = uLo; cu <= uHi; ++cu) {
        const RayMask cellRays = rowRays & scratch.overU[std::size_t(cu - uLo)];
        if (cellRays == 0) continue;
        logical[u] = cu;
        const LevelCellIndex::Cell cell = m_levelCells.ofLogical(l, logical);
        if (l > 0 && (cellRays & ~raysBelow) != 0 && m_occupied.occupiedBelow(cell.index) != 0) raysBelow |= cellRays;
        if (!hasObjects || !m_occupied.test(cell.index)) continue;
        for (const CellEntry& entry : m_cells.cell(cell.index)) {
          // Fig. 1, as in walk(): against the logical cell visited.
          if (entry.outside ? !m_homeRange[entry.id].contains(logical) : !cell.insidePhysical) continue;
          const RayMask todo = mailbox.untested(entry.id, cellRays & query.active());
          if (todo != 0) query.test(entry.id, todo);
        }
      }
    }
    if (raysBelow == 0) return (live & query.active()) != 0;

    // The children: the slices of level l - 1 within this one.
    const CellRange below = m_logical.shifted(m_shiftPerLevel * (l - 1));
    const int c0 = std::max(i * branching, below.lo[k]), c1 = std::min(i * branching + branching - 1, below.hi[k]);
    for (int c = step > 0 ? c0 : c1; step > 0 ? c <= c1 : c >= c0; c += step)
      if (!self(self, l - 1, c, raysBelow)) return false;
    return true;
  };

  // The top level's slices, from the earliest of the rays' entry cells.
  const GridLattice& topLattice = m_levels[std::size_t(top)];
  const CellRange topRange = m_logical.shifted(m_shiftPerLevel * top);
  const double topInvCell = 1.0 / topLattice.cellSize()[k];
  int first = step > 0 ? topRange.hi[k] : topRange.lo[k];
  forEachRay(live, [&](int r) {
    const PacketLane& lane = lanes[std::size_t(r)];
    // The entry point's cell, padded back towards where the ray comes from.
    int below, above;
    paddedCells(_mm_set1_pd(lane.o[k] + lane.tEnter * lane.d[k]), topLattice.origin()[k], topInvCell, below, above);
    first = step > 0 ? std::min(first, below) : std::max(first, above);
  });
  first = std::clamp(first, topRange.lo[k], topRange.hi[k]);
  for (int i = first; step > 0 ? i <= topRange.hi[k] : i >= topRange.lo[k]; i += step)
    if (!visit(visit, top, i, live)) return;
}

// Packets test a sphere or a triangle against four rays at once
// (sphere_packet.h, triangle_ray_packet.h) and walk a mesh instance's BVH
// with their rays together (wide_bvh_packet.h); single rays batch their
// candidates through the SIMD kernels (hot_batch.h). Measured at 1 thread
// on the bench's tiled rays (Mrays/s of thread CPU time, best of 6
// alternating runs, packets / single rays), camera rays: sphereflake 2.54 /
// 1.62, triangles 3.25 / 2.51, Cornell 6.17 / 4.65, the teapot and the bunny
// as triangles 6.60 / 5.14 and 2.97 / 2.52; shadow rays: sphereflake 3.24 /
// 2.64, triangles 3.59 / 3.64, teapot 2.28 / 2.48, bunny 1.01 / 1.11 (before
// the triangle kernel, triangles' packets were 2.46, 3.64, 4.74, 2.21 and
// 2.62, 1.33, 0.63). The triangle scenes' shadow packets stay behind
// although they test four rays at once: there the packet walk is two thirds
// to four fifths of their time (a profile), the triangle tests the rest.
// With mesh instances (three runs, packets over single rays): nine teapot
// instances 1.08-1.12x primary and 1.13-1.52x shadow, the bunny instance on
// a ground of two triangles 1.05-1.07x and 1.08-1.14x; an instance alone
// skips the walk (wrapped_grid_lone.cpp) and its BVH packets take the
// bunny's rays at 2.03-2.16x and 2.30-2.46x, the teapot's at 2.05-2.29x and
// 2.49-2.68x. So closest hits always take packets, any hits when spheres
// and mesh instances are at least half the objects.
bool WrappedGrid::closestPacketsPay() const { return m_geometry != nullptr; }

bool WrappedGrid::occludedPacketsPay() const {
  return m_geometry != nullptr &&
         2 * (m_geometry->liveCount(ShapeKind::Sphere) + m_geometry->liveCount(ShapeKind::Mesh)) >=
             m_geometry->liveCount();
}

void WrappedGrid::intersectPackets(std::span<const Ray> rays, std::span<Hit> hits) const {
  if (m_objectCount == 0) {
    std::fill(hits.begin(), hits.end(), Hit{});
    return;
  }
  if (const GeometryId lone = loneObject(); lone != kInvalidGeometry) return intersectLone(lone, rays, hits);
  const auto single = [&](std::uint32_t i) {
    Hit hit;
    if (!intersect(rays[i], hit, nullptr)) hit = Hit{};
    hits[i] = hit;
  };
  formPackets(rays, single, [&](std::span<const std::uint32_t> members) {
    PacketLane lanes[kMaxPacketRays];
    RayMask active;
    preparePacket(rays, members, std::span(lanes, members.size()), active);
    ClosestPacket packet(*m_geometry, packetScratch(), active);
    walkPacket(std::span<const PacketLane>(lanes, members.size()), packet);
    for (std::size_t r = 0; r < members.size(); ++r) {
      if (packet.nearTie(int(r)))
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
    PacketLane lanes[kMaxPacketRays];
    RayMask active;
    preparePacket(rays, members, std::span(lanes, members.size()), active);
    OccludedPacket packet(*m_geometry, packetScratch(), active);
    walkPacket(std::span<const PacketLane>(lanes, members.size()), packet);
    for (std::size_t r = 0; r < members.size(); ++r) blocked[members[r]] = std::uint8_t(packet.blocked(int(r)));
  });
}

}  // namespace hgrid
