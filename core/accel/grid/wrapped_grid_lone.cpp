// An object alone in a wrapped grid (a mesh file imported as one instance,
// a scene being built) is tested directly, without the walk: the walk would
// only lead each ray to that one object's cells and test it there over the
// ray's whole interval, (tMin, tMax) with nothing closer found, which is the
// direct test's call with the same arguments. A ray that never reaches its
// cells cannot hit it (the grid holds an object in every cell its bounds
// overlap), so the direct test misses too: the answers are the walk's, and
// brute force's. Counted queries (the cost view) still walk, so the cells
// visited stay what they are.
//
// Batches: a lone mesh instance takes the rays 64 at a time, in batch order
// (the renderer's 8x8 blocks and their shadow rays), through its BVH
// together (MeshBlas::intersectPacket); a ray with a near tie is answered
// alone. Any other lone object is tested ray by ray.
#include <algorithm>

#include "accel/grid/wrapped_grid.h"

namespace hgrid {

bool WrappedGrid::intersectLone(GeometryId lone, const Ray& r, Hit& hit) const {
  const TraceRay ray(r);
  ClosestHitSearch<false> search(*m_geometry, ray, nullptr);
  search.test(lone);
  if (search.found()) hit = search.hit();
  return search.found();
}

bool WrappedGrid::occludedLone(GeometryId lone, const Ray& r) const {
  const TraceRay ray(r);
  AnyHitSearch search(*m_geometry, ray);
  search.test(lone);
  return search.blocked();
}

namespace {

// f(first, n) for consecutive runs of at most a packet's rays.
template <class F>
void forEachRun(std::size_t count, F&& f) {
  for (std::size_t first = 0; first < count; first += kMaxPacketRays)
    f(first, std::min<std::size_t>(kMaxPacketRays, count - first));
}


}  // namespace

void WrappedGrid::intersectLone(GeometryId lone, std::span<const Ray> rays, std::span<Hit> hits) const {
  const auto single = [&](std::size_t i) {
    Hit hit;
    if (!intersectLone(lone, rays[i], hit)) hit = Hit{};
    hits[i] = hit;
  };
  if (m_geometry->kind(lone) != ShapeKind::Mesh) {
    for (std::size_t i = 0; i < rays.size(); ++i) single(i);
    return;
  }
  forEachRun(rays.size(), [&](std::size_t first, std::size_t n) {
    const std::span<const BlasPacketRay> answers =
        m_geometry->intersectMeshPacket(lone, rays.subspan(first, n), firstRays(n), nullptr);
    for (std::size_t k = 0; k < n; ++k) {
      const BlasPacketRay& a = answers[k];
      if (a.nearTie())
        single(first + k);
      else
        hits[first + k] = a.found ? a.hitOf(lone) : Hit{};
    }
  });
}

void WrappedGrid::occludedLone(GeometryId lone, std::span<const Ray> rays, std::span<std::uint8_t> blocked) const {
  if (m_geometry->kind(lone) != ShapeKind::Mesh) {
    for (std::size_t i = 0; i < rays.size(); ++i) blocked[i] = std::uint8_t(occludedLone(lone, rays[i]));
    return;
  }
  forEachRun(rays.size(), [&](std::size_t first, std::size_t n) {
    const RayMask b = m_geometry->occludedMeshPacket(lone, rays.subspan(first, n), firstRays(n));
    for (std::size_t k = 0; k < n; ++k) blocked[first + k] = std::uint8_t(b >> k & 1);
  });
}

}  // namespace hgrid
