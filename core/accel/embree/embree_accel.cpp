// EmbreeAccel's device, world scene and edits: the flat sphere and triangle
// geometries over our buffers, what commit() hands Embree, and the figures.
// The instances are embree_instances.cpp, the queries embree_queries.cpp.
#include "accel/embree/embree_accel.h"

#include <array>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include <embree3/rtcore.h>

#include "base/check.h"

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

constexpr std::array<std::pair<EmbreeMode, std::string_view>, 3> kModeNames{{
    {EmbreeMode::Rebuild, "rebuild"},
    {EmbreeMode::Refit, "refit"},
    {EmbreeMode::Instanced, "instanced"},
}};
constexpr std::array<std::pair<EmbreeBuild, std::string_view>, 3> kBuildNames{{
    {EmbreeBuild::Dynamic, "dynamic"},
    {EmbreeBuild::StaticMedium, "static-medium"},
    {EmbreeBuild::StaticHigh, "static-high"},
}};
constexpr std::array<std::pair<EmbreeRays, std::string_view>, 2> kRaysNames{{
    {EmbreeRays::Single, "single"},
    {EmbreeRays::Stream, "stream"},
}};

template <class Enum, std::size_t N>
std::string_view nameIn(const std::array<std::pair<Enum, std::string_view>, N>& names, Enum value) {
  for (const auto& [v, name] : names)
    if (v == value) return name;
  return "?";
}

}  // namespace

std::string_view embreeModeName(EmbreeMode mode) { return nameIn(kModeNames, mode); }
std::string_view embreeBuildName(EmbreeBuild build) { return nameIn(kBuildNames, build); }
std::string_view embreeRaysName(EmbreeRays rays) { return nameIn(kRaysNames, rays); }

const std::vector<EmbreeMode>& allEmbreeModes() {
  static const std::vector<EmbreeMode> modes{EmbreeMode::Rebuild, EmbreeMode::Refit, EmbreeMode::Instanced};
  return modes;
}

const std::vector<EmbreeBuild>& allEmbreeBuilds() {
  static const std::vector<EmbreeBuild> builds{EmbreeBuild::Dynamic, EmbreeBuild::StaticMedium,
                                               EmbreeBuild::StaticHigh};
  return builds;
}

std::string embreeConfigLabel(const AccelSettings& settings) {
  // Appended part by part: GCC 12 warns (-Wrestrict, falsely) on the
  // temporaries of "-" + std::string(...).
  std::string label = "embree";
  const auto add = [&](std::string_view part) { label.append("-").append(part); };
  if (settings.embreeMode != EmbreeMode::Rebuild) add(embreeModeName(settings.embreeMode));
  if (settings.embreeBuild != EmbreeBuild::Dynamic || settings.embreeRays != EmbreeRays::Single) {
    add(embreeBuildName(settings.embreeBuild));
    add(embreeRaysName(settings.embreeRays));
  }
  return label;
}

EmbreeAccel::EmbreeAccel(const AccelSettings& settings) : EmbreeAccel(settings.embreeMode) {
  m_build = settings.embreeBuild;
  m_rays = settings.embreeRays;
}

EmbreeAccel::EmbreeAccel(EmbreeMode mode) : m_mode(mode) {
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
    flat->sharedCount = 0;
    flat->sharedVertices = nullptr;
    flat->changed = false;
  }
  for (Instance& inst : m_instances) {
    if (inst.handle) rtcReleaseGeometry(inst.handle);
    if (inst.ownGeometry) rtcReleaseGeometry(inst.ownGeometry);
    if (inst.own) rtcReleaseScene(inst.own);
  }
  m_instances.clear();
  m_freeInstances.clear();
  m_ownChanged.clear();
  if (m_scene) rtcReleaseScene(m_scene);
  m_scene = nullptr;
  m_entries.clear();
  m_liveCount = 0;
}

void EmbreeAccel::build(const SceneGeometry& geometry) {
  releaseWorld();
  m_geometry = &geometry;
  m_scene = rtcNewScene(m_device);
  if (m_build == EmbreeBuild::Dynamic) {
    rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC);
    // Embree's advice for scenes edited between frames: a fast build each
    // commit rather than the best tree. LOW makes it two-level, a BVH per
    // geometry, which per-geometry refit needs. A world of instances only
    // (Instanced) gains nothing from that: its top BVH is rebuilt on every
    // commit either way, and Embree's single-level SAH over 10^4 instances
    // rebuilds in about half the time of the two-level one, tracing as fast.
    rtcSetSceneBuildQuality(m_scene,
                            m_mode == EmbreeMode::Instanced ? RTC_BUILD_QUALITY_MEDIUM : RTC_BUILD_QUALITY_LOW);
  } else {
    rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(m_scene, m_build == EmbreeBuild::StaticHigh ? RTC_BUILD_QUALITY_HIGH
                                                                         : RTC_BUILD_QUALITY_MEDIUM);
  }
  // Keep the mesh scenes of the previous build: the assets are likely the
  // same. Those no instance uses any more are dropped below.
  for (auto& [mesh, blas] : m_blas) blas.users = 0;
  m_entries.assign(geometry.idCapacity(), Entry{});
  for (GeometryId id : geometry.liveIds()) insert(id);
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

void EmbreeAccel::insert(GeometryId id) {
  if (id >= m_entries.size()) m_entries.resize(std::size_t(id) + 1);
  HGRID_CHECK(!m_entries[id].present, "insert of object " << id << ", already in the Embree scene");
  addEntry(id);
  ++m_liveCount;
}

void EmbreeAccel::remove(GeometryId id) {
  HGRID_CHECK(id < m_entries.size() && m_entries[id].present, "remove of object " << id << ", not in the Embree scene");
  removeEntry(id);
  --m_liveCount;
}

void EmbreeAccel::update(GeometryId id) {
  HGRID_CHECK(id < m_entries.size() && m_entries[id].present, "update of object " << id << ", not in the Embree scene");
  Entry& e = m_entries[id];
  const Shape& shape = m_geometry->shape(id);
  if (ShapeKind(shape.index()) != e.kind) {
    // Replaced by another kind of shape: it moves to another geometry.
    removeEntry(id);
    addEntry(id);
  } else if (e.kind == ShapeKind::Mesh) {
    setInstance(m_instances[e.slot], std::get<MeshInstance>(shape));
  } else if (instanced(e.kind)) {
    setOwnShape(e.slot, shape);
  } else {
    writePrimitive(flatFor(e.kind), e.slot, shape);
    flatFor(e.kind).changed = true;
  }
}

void EmbreeAccel::addEntry(GeometryId id) {
  const Shape& shape = m_geometry->shape(id);
  Entry& e = m_entries[id];
  e.present = true;
  e.kind = ShapeKind(shape.index());
  if (instanced(e.kind)) {
    e.slot = addInstance(id, shape);
    return;
  }
  FlatGeometry& flat = flatFor(e.kind);
  e.slot = std::uint32_t(flat.objects.size());
  flat.objects.push_back(id);
  flat.vertices.resize(flat.vertices.size() + flat.verticesPerPrimitive);
  writePrimitive(flat, e.slot, shape);
  flat.changed = true;
}

void EmbreeAccel::removeEntry(GeometryId id) {
  Entry& e = m_entries[id];
  e.present = false;
  if (instanced(e.kind)) {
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
  flat.changed = true;
}

unsigned EmbreeAccel::primitiveVertices(const Shape& shape, glm::vec4* v) {
  if (const auto* s = std::get_if<Sphere>(&shape)) {
    v[0] = glm::vec4(s->center, s->radius);
    return 1;
  }
  const auto& t = std::get<Triangle>(shape);
  v[0] = glm::vec4(t.v0, 0.0f);
  v[1] = glm::vec4(t.v1, 0.0f);
  v[2] = glm::vec4(t.v2, 0.0f);
  return 3;
}

void EmbreeAccel::writePrimitive(FlatGeometry& flat, std::uint32_t slot, const Shape& shape) {
  primitiveVertices(shape, &flat.vertices[std::size_t(slot) * flat.verticesPerPrimitive]);
}

void EmbreeAccel::syncFlat(FlatGeometry& flat, int type) {
  if (flat.objects.empty()) {
    // Embree gets no empty geometry: it is detached until it has primitives.
    if (flat.handle) {
      rtcDetachGeometry(m_scene, flat.geomID);
      rtcReleaseGeometry(flat.handle);
      flat.handle = nullptr;
    }
    flat.sharedCount = 0;
    flat.sharedVertices = nullptr;
    flat.changed = false;
    return;
  }
  if (!flat.handle) {
    flat.handle = rtcNewGeometry(m_device, RTCGeometryType(type));
    // Embree honours this for triangles only (see the header).
    if (m_mode == EmbreeMode::Refit) rtcSetGeometryBuildQuality(flat.handle, RTC_BUILD_QUALITY_REFIT);
    rtcAttachGeometryByID(m_scene, flat.handle, flat.geomID);
    flat.sharedCount = 0;
    flat.sharedVertices = nullptr;
    flat.changed = true;
  }
  if (!flat.changed) return;
  const std::size_t count = flat.objects.size();
  const bool spheres = flat.verticesPerPrimitive == 1;
  if (count != flat.sharedCount || flat.vertices.data() != flat.sharedVertices) {
    // The buffer moved or changed length: share it anew.
    rtcSetSharedGeometryBuffer(flat.handle, RTC_BUFFER_TYPE_VERTEX, 0, spheres ? RTC_FORMAT_FLOAT4 : RTC_FORMAT_FLOAT3,
                               flat.vertices.data(), 0, sizeof(glm::vec4), flat.vertices.size());
    flat.sharedVertices = flat.vertices.data();
  } else {
    rtcUpdateGeometryBuffer(flat.handle, RTC_BUFFER_TYPE_VERTEX, 0);
  }
  // The index buffer is set again only when the count changed: that is
  // what Embree's refit takes for a change of topology (a rebuild).
  if (!spheres && count != flat.sharedCount) {
    // Triangle i uses vertices 3i, 3i+1, 3i+2; the pattern only ever grows.
    for (std::size_t i = flat.indices.size(); i < 3 * count; ++i) flat.indices.push_back(std::uint32_t(i));
    rtcSetSharedGeometryBuffer(flat.handle, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, flat.indices.data(), 0,
                               3 * sizeof(std::uint32_t), count);
  }
  flat.sharedCount = count;
  rtcCommitGeometry(flat.handle);
  flat.changed = false;
}

void EmbreeAccel::commit() {
  if (!m_scene) throw std::logic_error("EmbreeAccel::commit before build");
  syncFlat(m_spheres, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  syncFlat(m_triangles, RTC_GEOMETRY_TYPE_TRIANGLE);
  commitOwnScenes();
  rtcCommitScene(m_scene);
  throwIfFailed("commit");
  m_rayRange = rayRangeOfInstances();
}

void EmbreeAccel::throwIfFailed(const char* where) {
  std::string message;
  {
    const std::lock_guard lock(m_errorMutex);
    message.swap(m_firstError);
  }
  if (!message.empty()) throw std::runtime_error(std::string("EmbreeAccel::") + where + ": " + message);
}

std::size_t EmbreeAccel::hostBytes() const {
  std::size_t bytes = m_entries.capacity() * sizeof(Entry) + m_instances.capacity() * sizeof(Instance) +
                      m_freeInstances.capacity() * sizeof(std::uint32_t) +
                      m_ownChanged.capacity() * sizeof(std::uint32_t) + m_blas.size() * sizeof(Blas);
  for (const FlatGeometry* flat : {&m_spheres, &m_triangles})
    bytes += flat->vertices.capacity() * sizeof(glm::vec4) + flat->indices.capacity() * sizeof(std::uint32_t) +
             flat->objects.capacity() * sizeof(GeometryId);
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

void EmbreeAccel::verify() const {
  if (m_geometry == nullptr) return;
  std::size_t present = 0;
  for (GeometryId id = 0; id < m_entries.size(); ++id) {
    const Entry& entry = m_entries[id];
    if (!entry.present) continue;
    ++present;
    HGRID_CHECK(m_geometry->alive(id), "the Embree scene holds removed object " << id);
    HGRID_CHECK(entry.kind == m_geometry->kind(id), "object " << id << "'s entry has a stale kind");
    if (instanced(entry.kind))
      HGRID_CHECK(entry.slot < m_instances.size() && m_instances[entry.slot].object == id,
                  "object " << id << "'s instance slot " << entry.slot << " names another object");
  }
  HGRID_CHECK(present == m_liveCount && present == m_geometry->liveCount(),
              present << " objects present, " << m_liveCount << " counted, " << m_geometry->liveCount() << " live");
}

}  // namespace hgrid
