// EmbreeAccel's queries: our rays as Embree's (its closed interval, its
// coordinate limit), single rays and streams, and our hits from Embree's.
#include "accel/embree/embree_accel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <embree3/rtcore.h>
#include <glm/common.hpp>

#include "base/check.h"
#include "math/float_util.h"

namespace hgrid {

namespace {

// Rays per Embree stream call: Embree cuts a stream into packets itself, so
// this only bounds the stack the converted rays take.
constexpr std::size_t kStreamRays = 256;

// Embree wants tnear in [0, inf]. A negative tMin is honoured by moving the
// origin back to it; the shift is added to Embree's distances. Embree's
// interval is closed and ours open, (tMin, tMax): one ulp in from each end
// keeps a root exactly at tMin (a surface through the origin) out, as our
// kernels do. False for a ray no structure can hit (non-finite input or an
// empty interval) and for one Embree refuses (a coordinate beyond the
// structure's rayRange(), also after the shift).
// `range` is the structure's rayRange().
bool within(const glm::vec3& v, float range) {
  const glm::vec3 a = glm::abs(v);
  return std::max({a.x, a.y, a.z}) <= range;
}

bool toEmbreeRay(const Ray& r, float range, RTCRay& out, float& shift) {
  if (!isFinite(r.origin) || !isFinite(r.direction) || std::isnan(r.tMax) || !(r.tMin < r.tMax)) return false;
  if (!within(r.origin, range) || !within(r.direction, range)) return false;
  glm::vec3 o = r.origin;
  float tNear = r.tMin, tFar = r.tMax;
  shift = 0.0f;
  if (tNear < 0.0f) {
    if (!std::isfinite(tNear)) return false;
    shift = tNear;
    o += tNear * r.direction;
    tFar -= tNear;
    tNear = 0.0f;
    if (!within(o, range)) return false;
  }
  tNear = nextFloatUp(tNear);
  if (std::isfinite(tFar)) tFar = nextFloatDown(tFar);
  if (!(tNear <= tFar)) return false;
  out.org_x = o.x;
  out.org_y = o.y;
  out.org_z = o.z;
  out.tnear = tNear;
  out.dir_x = r.direction.x;
  out.dir_y = r.direction.y;
  out.dir_z = r.direction.z;
  out.time = 0.0f;
  out.tfar = tFar;
  out.mask = ~0u;
  out.id = 0;
  out.flags = 0;
  return true;
}

// A ray of a stream that no structure can hit (toEmbreeRay said so): Embree
// skips a stream's rays whose tnear exceeds their tfar.
void setInactive(RTCRay& out) {
  out = RTCRay{};
  out.tnear = 1.0f;
  out.tfar = 0.0f;
  out.mask = ~0u;
}

// Whether Embree's streams would mistrace the ray: they miss hits of rays
// with a zero or denormal direction component (Embree 3.13.5, found by
// test_batch_queries.cpp: coherent ones anywhere, incoherent ones through
// instances), which its single-ray robust traversal finds. Those rays are
// traced one at a time.
bool streamsMiss(const Ray& r) {
  const glm::vec3 d = glm::abs(r.direction);
  constexpr float tiny = std::numeric_limits<float>::min();  // the smallest normal float
  return d.x < tiny || d.y < tiny || d.z < tiny;
}

RTCIntersectContext contextFor(RayCoherence coherence) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = coherence == RayCoherence::Coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                                      : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  return context;
}

}  // namespace

Hit EmbreeAccel::hitFromEmbree(unsigned instID, unsigned geomID, unsigned primID, float u, float v, float t) const {
  Hit h;
  h.t = t;
  if (instID != RTC_INVALID_GEOMETRY_ID) {
    // A mesh names its triangle; an own sphere or triangle reads as a flat one.
    const Instance& inst = m_instances[instID - kFirstInstanceGeomID];
    h.object = inst.object;
    if (inst.kind == ShapeKind::Mesh) h.primitive = primID;
    if (inst.kind != ShapeKind::Sphere) {
      h.u = u;
      h.v = v;
    }
  } else if (geomID == kTriangleGeomID) {
    h.object = m_triangles.objects[primID];
    h.u = u;
    h.v = v;
  } else {
    h.object = m_spheres.objects[primID];  // sphere u, v are not barycentrics: left 0 as ours
  }
  return h;
}

bool EmbreeAccel::intersect(const Ray& r, Hit& hit, TraversalCounters*) const {
  RTCRayHit rh;
  float shift;
  if (!m_scene || !toEmbreeRay(r, m_rayRange, rh.ray, shift)) return false;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(m_scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit = hitFromEmbree(rh.hit.instID[0], rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, rh.ray.tfar + shift);
  return true;
}

bool EmbreeAccel::occluded(const Ray& r) const {
  RTCRay ray;
  float shift;
  if (!m_scene || !toEmbreeRay(r, m_rayRange, ray, shift)) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(m_scene, &context, &ray);
  return ray.tfar == -kInfinity;  // Embree's mark of a hit
}

void EmbreeAccel::intersectBatch(std::span<const Ray> rays, std::span<Hit> hits, RayCoherence coherence) const {
  HGRID_CHECK(hits.size() == rays.size(), hits.size() << " hits for " << rays.size() << " rays");
  if (!tracesStreams()) {
    Accelerator::intersectBatch(rays, hits, coherence);
    return;
  }
  RTCIntersectContext context = contextFor(coherence);
  std::array<RTCRayHit, kStreamRays> stream;  // RTCRayHit is 16-byte aligned, as a stream needs
  std::array<float, kStreamRays> shifts;
  for (std::size_t first = 0; first < rays.size(); first += kStreamRays) {
    const std::size_t n = std::min(kStreamRays, rays.size() - first);
    std::array<bool, kStreamRays> single{};
    for (std::size_t i = 0; i < n; ++i) {
      RTCRayHit& rh = stream[i];
      single[i] = streamsMiss(rays[first + i]);
      if (single[i] || !toEmbreeRay(rays[first + i], m_rayRange, rh.ray, shifts[i])) setInactive(rh.ray);
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect1M(m_scene, &context, stream.data(), unsigned(n), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < n; ++i) {
      const RTCRayHit& rh = stream[i];
      if (single[i]) {
        Hit hit;
        hits[first + i] = intersect(rays[first + i], hit) ? hit : Hit{};
        continue;
      }
      hits[first + i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID
                            ? Hit{}
                            : hitFromEmbree(rh.hit.instID[0], rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v,
                                            rh.ray.tfar + shifts[i]);
    }
  }
}

void EmbreeAccel::occludedBatch(std::span<const Ray> rays, std::span<std::uint8_t> blocked,
                                RayCoherence coherence) const {
  HGRID_CHECK(blocked.size() == rays.size(), blocked.size() << " answers for " << rays.size() << " rays");
  if (!tracesStreams()) {
    Accelerator::occludedBatch(rays, blocked, coherence);
    return;
  }
  RTCIntersectContext context = contextFor(coherence);
  std::array<RTCRay, kStreamRays> stream;
  for (std::size_t first = 0; first < rays.size(); first += kStreamRays) {
    const std::size_t n = std::min(kStreamRays, rays.size() - first);
    float shift;
    std::array<bool, kStreamRays> single{};
    for (std::size_t i = 0; i < n; ++i) {
      single[i] = streamsMiss(rays[first + i]);
      if (single[i] || !toEmbreeRay(rays[first + i], m_rayRange, stream[i], shift)) setInactive(stream[i]);
    }
    rtcOccluded1M(m_scene, &context, stream.data(), unsigned(n), sizeof(RTCRay));
    for (std::size_t i = 0; i < n; ++i)
      blocked[first + i] = std::uint8_t(single[i] ? occluded(rays[first + i]) : stream[i].tfar == -kInfinity);
  }
}

}  // namespace hgrid
