#include "accel/scene_geometry.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/matrix.hpp>

#include "geometry/input_check.h"

namespace hgrid {

namespace {
glm::vec3 transformPoint(const glm::mat4& m, const glm::vec3& p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }
glm::vec3 transformVector(const glm::mat4& m, const glm::vec3& v) { return glm::vec3(m * glm::vec4(v, 0.0f)); }

Aabb transformBox(const glm::mat4& m, const Aabb& b) {
  Aabb out;
  if (b.isEmpty()) return out;
  for (int corner = 0; corner < 8; ++corner)
    out.extend(transformPoint(m, {corner & 1 ? b.hi.x : b.lo.x, corner & 2 ? b.hi.y : b.lo.y,
                                  corner & 4 ? b.hi.z : b.lo.z}));
  // The corners were rounded once each: widen by that error.
  const glm::vec3 err = gamma(3) * glm::max(glm::abs(out.lo), glm::abs(out.hi));
  return {out.lo - err, out.hi + err};
}
}  // namespace

MeshInstance makeMeshInstance(MeshBlasPtr blas, const glm::mat4& objectToWorld) {
  if (!blas) throw InvalidGeometry("mesh instance has no mesh");
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      requireFinite(objectToWorld[c][r], "mesh instance transform element [" + std::to_string(c) + "][" +
                                             std::to_string(r) + "]");
  const float det = glm::determinant(glm::mat3(objectToWorld));
  if (!std::isfinite(det) || det == 0.0f) throw InvalidGeometry("mesh instance transform is singular");
  // Singular in float too: a determinant that is a denormal (a scale of 1e-45
  // on one axis) has an inverse past the float range, which every structure
  // would move rays with (and Embree, inverting it itself, aborts on).
  const glm::mat3 normalToWorld = glm::transpose(glm::inverse(glm::mat3(objectToWorld)));
  const glm::mat4 worldToObject = glm::inverse(objectToWorld);  // SceneGeometry's, the same call
  for (int c = 0; c < 3; ++c)
    if (!isFinite(normalToWorld[c]) || !isFinite(glm::vec3(worldToObject[c])) || !isFinite(glm::vec3(worldToObject[3])))
      throw InvalidGeometry("mesh instance transform is singular: its inverse exceeds the float range");
  return {std::move(blas), objectToWorld, normalToWorld};
}

Aabb shapeBounds(const Shape& shape) {
  if (const auto* s = std::get_if<Sphere>(&shape)) return s->bounds();
  if (const auto* t = std::get_if<Triangle>(&shape)) return t->bounds();
  const auto& m = std::get<MeshInstance>(shape);
  return transformBox(m.objectToWorld, m.blas->bounds());
}

Aabb checkedBounds(const Shape& shape) {
  const Aabb b = shapeBounds(shape);
  if (!isFinite(b.lo) || !isFinite(b.hi)) throw InvalidGeometry("object bounds exceed the float range");
  return b;
}

GeometryId SceneGeometry::add(Shape shape) {
  const Aabb bounds = checkedBounds(shape);  // before anything changes
  const auto id = GeometryId(m_shapes.size());
  m_hot.emplace_back();
  m_shapes.emplace_back();
  m_bounds.emplace_back();
  m_worldToObject.emplace_back(1.0f);
  m_alive.push_back(1);
  ++m_liveCount;
  store(id, std::move(shape), bounds);
  ++m_liveByKind[std::size_t(kind(id))];
  return id;
}

void SceneGeometry::set(GeometryId id, Shape shape) {
  if (!alive(id)) throw std::out_of_range("no live object " + std::to_string(id));
  const Aabb bounds = checkedBounds(shape);
  --m_liveByKind[std::size_t(kind(id))];
  store(id, std::move(shape), bounds);
  ++m_liveByKind[std::size_t(kind(id))];
}

void SceneGeometry::remove(GeometryId id) {
  if (!alive(id)) throw std::out_of_range("no live object " + std::to_string(id));
  m_alive[id] = 0;
  --m_liveByKind[std::size_t(kind(id))];
  m_shapes[id] = Sphere{};
  m_hot[id] = HotShape{};
  m_bounds[id] = Aabb{};
  --m_liveCount;
}

void SceneGeometry::store(GeometryId id, Shape&& shape, const Aabb& bounds) {
  HotShape& hot = m_hot[id];
  hot = HotShape{};
  hot.kind = ShapeKind(shape.index());
  if (const auto* s = std::get_if<Sphere>(&shape)) {
    hot.p0 = s->center;
    hot.radius = s->radius;
  } else if (const auto* t = std::get_if<Triangle>(&shape)) {
    hot.p0 = t->v0;
    hot.p1 = t->v1;
    hot.p2 = t->v2;
  } else {
    m_worldToObject[id] = glm::inverse(std::get<MeshInstance>(shape).objectToWorld);
  }
  m_bounds[id] = bounds;
  m_shapes[id] = std::move(shape);
}

std::vector<GeometryId> SceneGeometry::liveIds() const {
  std::vector<GeometryId> ids;
  ids.reserve(m_liveCount);
  for (GeometryId id = 0; id < m_alive.size(); ++id)
    if (m_alive[id]) ids.push_back(id);
  return ids;
}

Aabb SceneGeometry::sceneBounds() const {
  Aabb b;
  for (GeometryId id = 0; id < m_alive.size(); ++id)
    if (m_alive[id]) b.extend(m_bounds[id]);
  return b;
}

std::size_t SceneGeometry::triangleCount() const {
  std::size_t n = 0;
  for (GeometryId id = 0; id < m_alive.size(); ++id) {
    if (!m_alive[id]) continue;
    if (std::holds_alternative<Triangle>(m_shapes[id])) ++n;
    if (const auto* m = std::get_if<MeshInstance>(&m_shapes[id])) n += m->blas->mesh().triangleCount();
  }
  return n;
}

Ray SceneGeometry::toObjectSpace(GeometryId id, const Ray& ray) const {
  const glm::mat4& toObject = m_worldToObject[id];
  return {transformPoint(toObject, ray.origin), transformVector(toObject, ray.direction), ray.tMin, ray.tMax};
}

bool SceneGeometry::intersectMesh(GeometryId id, const TraceRay& ray, float tMin, float tMax, Hit& hit,
                                  TraversalCounters* counters) const {
  const auto& inst = *std::get_if<MeshInstance>(&m_shapes[id]);
  Hit h;
  if (!inst.blas->intersect(TraceRay(toObjectSpace(id, ray.ray)), tMin, tMax, h, counters)) return false;
  h.object = id;
  hit = h;
  return true;
}

bool SceneGeometry::occludedMesh(GeometryId id, const TraceRay& ray, float tMin, float tMax) const {
  const auto& inst = *std::get_if<MeshInstance>(&m_shapes[id]);
  return inst.blas->occluded(TraceRay(toObjectSpace(id, ray.ray)), tMin, tMax);
}

namespace {

const Ray& worldRay(const Ray& ray) { return ray; }
const Ray& worldRay(const TraceRay& ray) { return ray.ray; }

// The rays `which` of `rays` in a mesh instance's object space, in the order
// of the bits: thread-local storage, refilled by every call.
template <class WorldRay, class ToObject>
std::span<BlasPacketRay> objectSpaceRays(std::span<const WorldRay> rays, RayMask which, const float* tMax,
                                         ToObject&& toObject) {
  thread_local std::vector<BlasPacketRay> objectRays;
  objectRays.clear();
  forEachRay(which, [&](int r) {
    const Ray& ray = worldRay(rays[std::size_t(r)]);
    objectRays.emplace_back(toObject(ray), ray.tMin, tMax != nullptr ? tMax[r] : ray.tMax);
  });
  return objectRays;
}

}  // namespace

template <class WorldRay>
std::span<const BlasPacketRay> SceneGeometry::intersectMeshPacketOf(GeometryId id, std::span<const WorldRay> rays,
                                                                    RayMask which, const float* tMax) const {
  const std::span<BlasPacketRay> objectRays =
      objectSpaceRays(rays, which, tMax, [&](const Ray& ray) { return toObjectSpace(id, ray); });
  std::get_if<MeshInstance>(&m_shapes[id])->blas->intersectPacket(objectRays);
  return objectRays;
}

template <class WorldRay>
RayMask SceneGeometry::occludedMeshPacketOf(GeometryId id, std::span<const WorldRay> rays, RayMask which) const {
  const std::span<BlasPacketRay> objectRays =
      objectSpaceRays(rays, which, nullptr, [&](const Ray& ray) { return toObjectSpace(id, ray); });
  const RayMask blocked = std::get_if<MeshInstance>(&m_shapes[id])->blas->occludedPacket(objectRays);
  // From the answers' order back to the packet's rays.
  RayMask out = 0;
  int i = 0;
  forEachRay(which, [&](int r) { out |= (blocked >> i++ & 1) << r; });
  return out;
}

std::span<const BlasPacketRay> SceneGeometry::intersectMeshPacket(GeometryId id, std::span<const TraceRay> rays,
                                                                  RayMask which, const float* tMax) const {
  return intersectMeshPacketOf(id, rays, which, tMax);
}

std::span<const BlasPacketRay> SceneGeometry::intersectMeshPacket(GeometryId id, std::span<const Ray> rays,
                                                                  RayMask which, const float* tMax) const {
  return intersectMeshPacketOf(id, rays, which, tMax);
}

RayMask SceneGeometry::occludedMeshPacket(GeometryId id, std::span<const TraceRay> rays, RayMask which) const {
  return occludedMeshPacketOf(id, rays, which);
}

RayMask SceneGeometry::occludedMeshPacket(GeometryId id, std::span<const Ray> rays, RayMask which) const {
  return occludedMeshPacketOf(id, rays, which);
}

}  // namespace hgrid
