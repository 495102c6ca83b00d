#include "accel/embree_accel.h"

#include <cassert>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <embree3/rtcore.h>

namespace hgrid {

struct EmbreeAccel::Callbacks {
  static void error(void* user, RTCError code, const char* message) {
    auto* self = static_cast<EmbreeAccel*>(user);
    const std::lock_guard lock(self->m_errorMutex);
    if (self->m_firstError.empty())
      self->m_firstError = "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "(no message)");
  }
  // Called before each allocation (bytes > 0), after each free (bytes < 0)
  // and after a failed allocation (its bytes back, post = true).
  static bool memory(void* user, ssize_t bytes, bool /*post*/) {
    static_cast<EmbreeAccel*>(user)->m_embreeBytes.fetch_add(std::int64_t(bytes), std::memory_order_relaxed);
    return true;
  }
};

namespace {

// Embree wants tnear in [0, inf]. A negative tMin is honoured by moving the
// origin back to it; the shift is added to Embree's distances. Embree's
// interval is closed and ours open, (tMin, tMax): one ulp in from each end
// keeps a root exactly at tMin (a surface through the origin) out, as our
// kernels do. False for a ray no structure can hit: non-finite input or an
// empty interval.
bool toEmbreeRay(const Ray& r, RTCRay& out, float& shift) {
  if (!isFinite(r.origin) || !isFinite(r.direction) || std::isnan(r.tMax) || !(r.tMin < r.tMax)) return false;
  glm::vec3 o = r.origin;
  float tNear = r.tMin, tFar = r.tMax;
  shift = 0.0f;
  if (tNear < 0.0f) {
    if (!std::isfinite(tNear)) return false;
    shift = tNear;
    o += tNear * r.direction;
    tFar -= tNear;
    tNear = 0.0f;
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

}  // namespace

EmbreeAccel::EmbreeAccel() {
  m_device = rtcNewDevice(nullptr);
  if (!m_device)
    throw std::runtime_error("Embree: cannot create a device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) +
                             ")");
  rtcSetDeviceErrorFunction(m_device, &Callbacks::error, this);
  rtcSetDeviceMemoryMonitorFunction(m_device, &Callbacks::memory, this);
  m_spheres.geomID = kSphereGeomID;
  m_spheres.verticesPerPrimitive = 1;
  m_triangles.geomID = kTriangleGeomID;
  m_triangles.verticesPerPrimitive = 3;
}

EmbreeAccel::~EmbreeAccel() {
  releaseWorld();
  for (auto& [mesh, blas] : m_blas) rtcReleaseScene(blas.scene);
  m_blas.clear();
  rtcReleaseDevice(m_device);
}

void EmbreeAccel::releaseWorld() {
  for (FlatGeometry* flat : {&m_spheres, &m_triangles}) {
    if (flat->handle) rtcReleaseGeometry(flat->handle);
    flat->handle = nullptr;
    flat->vertices.clear();
    flat->objects.clear();
    flat->resized = flat->changed = false;
  }
  for (Instance& inst : m_instances)
    if (inst.handle) rtcReleaseGeometry(inst.handle);
  m_instances.clear();
  m_freeInstances.clear();
  if (m_scene) rtcReleaseScene(m_scene);
  m_scene = nullptr;
  m_entries.clear();
  m_liveCount = 0;
}

void EmbreeAccel::build(const SceneGeometry& geometry) {
  releaseWorld();
  m_geometry = &geometry;
  m_scene = rtcNewScene(m_device);
  rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC);
  // Embree's advice for scenes edited between frames: a fast build each
  // commit rather than the best tree.
  rtcSetSceneBuildQuality(m_scene, RTC_BUILD_QUALITY_LOW);
  // Keep the mesh scenes of the previous build: the assets are likely the
  // same. Those no instance uses any more are dropped below.
  for (auto& [mesh, blas] : m_blas) blas.users = 0;
  m_entries.assign(geometry.idCapacity(), Entry{});
  for (ObjectId id : geometry.liveIds()) insert(id);
  for (auto it = m_blas.begin(); it != m_blas.end();) {
    if (it->second.users == 0) {
      rtcReleaseScene(it->second.scene);
      it = m_blas.erase(it);
    } else {
      ++it;
    }
  }
  commit();
}

void EmbreeAccel::insert(ObjectId id) {
  if (id >= m_entries.size()) m_entries.resize(std::size_t(id) + 1);
  assert(!m_entries[id].present && "insert of an object already in the Embree scene");
  addEntry(id);
  ++m_liveCount;
}

void EmbreeAccel::remove(ObjectId id) {
  assert(id < m_entries.size() && m_entries[id].present && "remove of an object not in the Embree scene");
  removeEntry(id);
  --m_liveCount;
}

void EmbreeAccel::update(ObjectId id) {
  assert(id < m_entries.size() && m_entries[id].present && "update of an object not in the Embree scene");
  Entry& e = m_entries[id];
  const Shape& shape = m_geometry->shape(id);
  if (ShapeKind(shape.index()) != e.kind) {
    // Replaced by another kind of shape: it moves to another geometry.
    removeEntry(id);
    addEntry(id);
  } else if (e.kind == ShapeKind::Mesh) {
    setInstance(m_instances[e.slot], std::get<MeshInstance>(shape));
  } else {
    writePrimitive(flatFor(e.kind), e.slot, shape);
    flatFor(e.kind).changed = true;
  }
}

void EmbreeAccel::addEntry(ObjectId id) {
  const Shape& shape = m_geometry->shape(id);
  Entry& e = m_entries[id];
  e.present = true;
  e.kind = ShapeKind(shape.index());
  if (e.kind == ShapeKind::Mesh) {
    addInstance(id, std::get<MeshInstance>(shape));
    return;
  }
  FlatGeometry& flat = flatFor(e.kind);
  e.slot = std::uint32_t(flat.objects.size());
  flat.objects.push_back(id);
  flat.vertices.resize(flat.vertices.size() + flat.verticesPerPrimitive);
  writePrimitive(flat, e.slot, shape);
  flat.resized = true;
}

void EmbreeAccel::removeEntry(ObjectId id) {
  Entry& e = m_entries[id];
  e.present = false;
  if (e.kind == ShapeKind::Mesh) {
    removeInstance(e.slot);
    return;
  }
  // Swap the last primitive into the hole, so the buffer stays dense.
  FlatGeometry& flat = flatFor(e.kind);
  const std::uint32_t last = std::uint32_t(flat.objects.size() - 1);
  if (e.slot != last) {
    const unsigned n = flat.verticesPerPrimitive;
    std::memcpy(&flat.vertices[std::size_t(e.slot) * n], &flat.vertices[std::size_t(last) * n], n * sizeof(glm::vec4));
    flat.objects[e.slot] = flat.objects[last];
    m_entries[flat.objects[e.slot]].slot = e.slot;
  }
  flat.objects.pop_back();
  flat.vertices.resize(flat.vertices.size() - flat.verticesPerPrimitive);
  flat.resized = true;
}

void EmbreeAccel::writePrimitive(FlatGeometry& flat, std::uint32_t slot, const Shape& shape) {
  glm::vec4* v = &flat.vertices[std::size_t(slot) * flat.verticesPerPrimitive];
  if (const auto* s = std::get_if<Sphere>(&shape)) {
    v[0] = glm::vec4(s->center, s->radius);
  } else {
    const auto& t = std::get<Triangle>(shape);
    v[0] = glm::vec4(t.v0, 0.0f);
    v[1] = glm::vec4(t.v1, 0.0f);
    v[2] = glm::vec4(t.v2, 0.0f);
  }
}

RTCScene EmbreeAccel::acquireBlas(const MeshBlasPtr& mesh) {
  Blas& blas = m_blas[mesh.get()];
  ++blas.users;
  if (blas.scene) return blas.scene;
  blas.mesh = mesh;
  blas.scene = rtcNewScene(m_device);
  rtcSetSceneFlags(blas.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(blas.scene, RTC_BUILD_QUALITY_HIGH);  // built once, traced through every instance
  const MeshAsset& asset = mesh->mesh();
  if (asset.triangleCount() > 0) {
    // Copied into Embree's buffers, which pad the vertex array as Embree
    // needs; the asset's own arrays are not padded.
    RTCGeometry geom = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* positions = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), asset.positions.size()));
    auto* indices = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), asset.triangleCount()));
    if (positions && indices) {
      std::memcpy(positions, asset.positions.data(), asset.positions.size() * sizeof(glm::vec3));
      std::memcpy(indices, asset.indices.data(), asset.indices.size() * sizeof(std::uint32_t));
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(blas.scene, geom);
    rtcReleaseGeometry(geom);  // the scene holds it
  }
  rtcCommitScene(blas.scene);
  return blas.scene;
}

void EmbreeAccel::releaseBlas(const MeshBlas* mesh) {
  const auto it = m_blas.find(mesh);
  assert(it != m_blas.end() && it->second.users > 0);
  if (--it->second.users > 0) return;
  rtcReleaseScene(it->second.scene);  // instances referencing it are already detached
  m_blas.erase(it);
}

void EmbreeAccel::addInstance(ObjectId id, const MeshInstance& instance) {
  std::uint32_t slot;
  if (!m_freeInstances.empty()) {
    slot = m_freeInstances.back();
    m_freeInstances.pop_back();
  } else {
    slot = std::uint32_t(m_instances.size());
    m_instances.emplace_back();
  }
  m_entries[id].slot = slot;
  Instance& inst = m_instances[slot];
  inst.object = id;
  inst.handle = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_INSTANCE);
  setInstance(inst, instance);
  rtcAttachGeometryByID(m_scene, inst.handle, kFirstInstanceGeomID + slot);
}

void EmbreeAccel::setInstance(Instance& inst, const MeshInstance& instance) {
  if (inst.mesh != instance.blas.get()) {
    // The new scene first, so the instance never refers to a released one.
    rtcSetGeometryInstancedScene(inst.handle, acquireBlas(instance.blas));
    if (inst.mesh) releaseBlas(inst.mesh);
    inst.mesh = instance.blas.get();
  }
  // glm stores matrices column by column, as this format reads them.
  rtcSetGeometryTransform(inst.handle, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &instance.objectToWorld[0][0]);
  rtcCommitGeometry(inst.handle);
}

void EmbreeAccel::removeInstance(std::uint32_t slot) {
  Instance& inst = m_instances[slot];
  rtcDetachGeometry(m_scene, kFirstInstanceGeomID + slot);
  rtcReleaseGeometry(inst.handle);
  releaseBlas(inst.mesh);
  inst = Instance{};
  m_freeInstances.push_back(slot);
}

void EmbreeAccel::syncFlat(FlatGeometry& flat, int type) {
  if (flat.objects.empty()) {
    // Embree gets no empty geometry: it is detached until it has primitives.
    if (flat.handle) {
      rtcDetachGeometry(m_scene, flat.geomID);
      rtcReleaseGeometry(flat.handle);
      flat.handle = nullptr;
    }
    flat.resized = flat.changed = false;
    return;
  }
  if (!flat.handle) {
    flat.handle = rtcNewGeometry(m_device, RTCGeometryType(type));
    rtcAttachGeometryByID(m_scene, flat.handle, flat.geomID);
    flat.resized = true;
  }
  const std::size_t count = flat.objects.size();
  if (flat.resized) {
    // The buffers may have moved or changed length: share them anew.
    const bool spheres = flat.verticesPerPrimitive == 1;
    rtcSetSharedGeometryBuffer(flat.handle, RTC_BUFFER_TYPE_VERTEX, 0, spheres ? RTC_FORMAT_FLOAT4 : RTC_FORMAT_FLOAT3,
                               flat.vertices.data(), 0, sizeof(glm::vec4), flat.vertices.size());
    if (!spheres) {
      // Triangle i uses vertices 3i, 3i+1, 3i+2; the pattern only ever grows.
      for (std::size_t i = flat.indices.size(); i < 3 * count; ++i) flat.indices.push_back(std::uint32_t(i));
      rtcSetSharedGeometryBuffer(flat.handle, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, flat.indices.data(), 0,
                                 3 * sizeof(std::uint32_t), count);
    }
  } else if (flat.changed) {
    rtcUpdateGeometryBuffer(flat.handle, RTC_BUFFER_TYPE_VERTEX, 0);
  }
  if (flat.resized || flat.changed) rtcCommitGeometry(flat.handle);
  flat.resized = flat.changed = false;
}

void EmbreeAccel::commit() {
  if (!m_scene) throw std::logic_error("EmbreeAccel::commit before build");
  syncFlat(m_spheres, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  syncFlat(m_triangles, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcCommitScene(m_scene);
  throwIfFailed("commit");
}

void EmbreeAccel::throwIfFailed(const char* where) {
  std::string message;
  {
    const std::lock_guard lock(m_errorMutex);
    message.swap(m_firstError);
  }
  if (!message.empty()) throw std::runtime_error(std::string("EmbreeAccel::") + where + ": " + message);
}

bool EmbreeAccel::intersect(const Ray& r, Hit& hit, TraversalCounters*) const {
  RTCRayHit rh;
  float shift;
  if (!m_scene || !toEmbreeRay(r, rh.ray, shift)) return false;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(m_scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;

  Hit h;
  h.t = rh.ray.tfar + shift;
  if (rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID) {
    h.object = m_instances[rh.hit.instID[0] - kFirstInstanceGeomID].object;
    h.primitive = rh.hit.primID;
    h.u = rh.hit.u;
    h.v = rh.hit.v;
  } else if (rh.hit.geomID == kTriangleGeomID) {
    h.object = m_triangles.objects[rh.hit.primID];
    h.u = rh.hit.u;
    h.v = rh.hit.v;
  } else {
    h.object = m_spheres.objects[rh.hit.primID];  // sphere u, v are not barycentrics: left 0 as ours
  }
  hit = h;
  return true;
}

bool EmbreeAccel::occluded(const Ray& r) const {
  RTCRay ray;
  float shift;
  if (!m_scene || !toEmbreeRay(r, ray, shift)) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(m_scene, &context, &ray);
  return ray.tfar == -kInfinity;  // Embree's mark of a hit
}

std::size_t EmbreeAccel::hostBytes() const {
  std::size_t bytes = m_entries.capacity() * sizeof(Entry) + m_instances.capacity() * sizeof(Instance) +
                      m_freeInstances.capacity() * sizeof(std::uint32_t) + m_blas.size() * sizeof(Blas);
  for (const FlatGeometry* flat : {&m_spheres, &m_triangles})
    bytes += flat->vertices.capacity() * sizeof(glm::vec4) + flat->indices.capacity() * sizeof(std::uint32_t) +
             flat->objects.capacity() * sizeof(ObjectId);
  return bytes;
}

AccelStats EmbreeAccel::stats() const {
  AccelStats s;
  s.objects = m_liveCount;
  s.references = m_liveCount;  // one primitive or instance each at the world level
  const std::int64_t embreeBytes = m_embreeBytes.load(std::memory_order_relaxed);
  s.memoryBytes = std::uint64_t(embreeBytes > 0 ? embreeBytes : 0) + hostBytes();
  return s;
}

}  // namespace hgrid
