#include "accel/embree/embree_accel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include <embree3/rtcore.h>
#include <glm/common.hpp>
#include <tbb/parallel_for.h>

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

// Rays per Embree stream call: Embree cuts a stream into packets itself, so
// this only bounds the stack the converted rays take.
constexpr std::size_t kStreamRays = 256;

// The Embree vertices of a sphere (1: x, y, z, r) or a triangle (3, w = 0);
// returns how many.
unsigned primitiveVertices(const Shape& shape, glm::vec4* v) {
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

// An own triangle's buffer (Instanced): the triangle, then two vertices just
// outside its box, each a point-triangle Embree never hits (zero normal,
// rejected by its kernel). They widen the bounds Embree gives the instance,
// by 2^-16 of the largest coordinate or extent: Embree traverses instance
// BVHs with its fast box test, not the robust one, which can cull a ray
// through an edge or vertex lying on the box (holes in a closed mesh).
constexpr unsigned kOwnTriangleVertices = 5;
constexpr std::uint32_t kOwnTriangleIndices[9] = {0, 1, 2, 3, 3, 3, 4, 4, 4};

void padOwnTriangle(glm::vec4* v) {
  const glm::vec3 lo = glm::min(glm::min(glm::vec3(v[0]), glm::vec3(v[1])), glm::vec3(v[2]));
  const glm::vec3 hi = glm::max(glm::max(glm::vec3(v[0]), glm::vec3(v[1])), glm::vec3(v[2]));
  const glm::vec3 size = glm::max(glm::max(glm::abs(lo), glm::abs(hi)), hi - lo);
  const float pad = std::ldexp(std::max({size.x, size.y, size.z, std::numeric_limits<float>::min()}), -16);
  v[3] = glm::vec4(lo - pad, 0.0f);
  v[4] = glm::vec4(hi + pad, 0.0f);
}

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

void EmbreeAccel::writePrimitive(FlatGeometry& flat, std::uint32_t slot, const Shape& shape) {
  primitiveVertices(shape, &flat.vertices[std::size_t(slot) * flat.verticesPerPrimitive]);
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
  HGRID_CHECK(it != m_blas.end() && it->second.users > 0, "release of a mesh BLAS nobody holds");
  if (--it->second.users > 0) return;
  rtcReleaseScene(it->second.scene);  // instances referencing it are already detached
  m_blas.erase(it);
}

std::uint32_t EmbreeAccel::addInstance(GeometryId id, const Shape& shape) {
  std::uint32_t slot;
  if (!m_freeInstances.empty()) {
    slot = m_freeInstances.back();
    m_freeInstances.pop_back();
  } else {
    slot = std::uint32_t(m_instances.size());
    m_instances.emplace_back();
  }
  Instance& inst = m_instances[slot];
  inst.object = id;
  inst.kind = ShapeKind(shape.index());
  inst.handle = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_INSTANCE);
  if (inst.kind == ShapeKind::Mesh) {
    setInstance(inst, std::get<MeshInstance>(shape));
  } else {
    makeOwnScene(slot, shape);
  }
  rtcAttachGeometryByID(m_scene, inst.handle, kFirstInstanceGeomID + slot);
  return slot;
}

void EmbreeAccel::makeOwnScene(std::uint32_t slot, const Shape& shape) {
  Instance& inst = m_instances[slot];
  const bool sphere = inst.kind == ShapeKind::Sphere;
  inst.own = rtcNewScene(m_device);
  rtcSetSceneFlags(inst.own, RTC_SCENE_FLAG_ROBUST);
  inst.ownGeometry = rtcNewGeometry(m_device, sphere ? RTC_GEOMETRY_TYPE_SPHERE_POINT : RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree's own buffers, which it pads for its 16-byte loads; ours would
  // move whenever m_instances grows.
  inst.ownVertices = static_cast<glm::vec4*>(
      rtcSetNewGeometryBuffer(inst.ownGeometry, RTC_BUFFER_TYPE_VERTEX, 0, sphere ? RTC_FORMAT_FLOAT4 : RTC_FORMAT_FLOAT3,
                              sizeof(glm::vec4), sphere ? 1 : kOwnTriangleVertices));
  if (!sphere) {
    auto* indices = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
        inst.ownGeometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), 3));
    if (indices) std::memcpy(indices, kOwnTriangleIndices, sizeof(kOwnTriangleIndices));
  }
  rtcAttachGeometry(inst.own, inst.ownGeometry);
  rtcSetGeometryInstancedScene(inst.handle, inst.own);
  const glm::mat4 identity(1.0f);
  rtcSetGeometryTransform(inst.handle, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &identity[0][0]);
  setOwnShape(slot, shape);
}

void EmbreeAccel::setOwnShape(std::uint32_t slot, const Shape& shape) {
  // Every edit rewrites the buffer, moves included: as a transform a move
  // would shift the ray's origin by one rounding, and the answers would
  // then depend on the edit history, not only on the scene.
  Instance& inst = m_instances[slot];
  if (!inst.ownVertices) return;  // Embree failed to allocate: commit() reports it
  if (primitiveVertices(shape, inst.ownVertices) == 3) padOwnTriangle(inst.ownVertices);
  rtcUpdateGeometryBuffer(inst.ownGeometry, RTC_BUFFER_TYPE_VERTEX, 0);
  if (!inst.ownChanged) {
    inst.ownChanged = true;
    m_ownChanged.push_back(slot);
  }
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
  if (inst.mesh) releaseBlas(inst.mesh);
  // Embree counts references: the own scene goes with the last of them.
  if (inst.ownGeometry) rtcReleaseGeometry(inst.ownGeometry);
  if (inst.own) rtcReleaseScene(inst.own);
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

void EmbreeAccel::commitOwnScenes() {
  // Each changed object's own scene, in parallel (Embree supports commits
  // from TBB workers; these scenes share nothing), then its instance, so
  // the world scene sees the new bounds. A slot listed twice (freed and
  // reused) is committed once.
  std::erase_if(m_ownChanged, [&](std::uint32_t slot) { return !std::exchange(m_instances[slot].ownChanged, false); });
  tbb::parallel_for(std::size_t(0), m_ownChanged.size(), [&](std::size_t i) {
    const Instance& inst = m_instances[m_ownChanged[i]];
    rtcCommitGeometry(inst.ownGeometry);
    rtcCommitScene(inst.own);
  });
  for (std::uint32_t slot : m_ownChanged) rtcCommitGeometry(m_instances[slot].handle);
  m_ownChanged.clear();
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

float EmbreeAccel::rayRangeOfInstances() const {
  // An instance moves a ray into its mesh's space: o' = A^-1 (o - t) and
  // d' = A^-1 d, so in max norms |o'| <= |A^-1| (|o| + |t|) and |d'| <=
  // |A^-1| |d|. A world ray within the range stays within Embree's limit
  // in every instance. A^-1 is the transpose of normalToWorld. Embree
  // inverts the transform itself, in float, so its A^-1 differs from ours by
  // roundings: the bound keeps a margin of 1/1024 for them.
  // (makeMeshInstance refuses a transform whose inverse is not finite.)
  constexpr double kLimit = double(kEmbreeMaxRayCoordinate) * (1.0 - 1.0 / 1024.0);
  double range = kEmbreeMaxRayCoordinate;
  for (const Instance& inst : m_instances) {
    if (inst.kind != ShapeKind::Mesh || inst.object == kInvalidGeometry) continue;
    const MeshInstance& mesh = std::get<MeshInstance>(m_geometry->shape(inst.object));
    double inverseNorm = 0.0;  // max row sum of A^-1 = max column sum of normalToWorld
    for (int c = 0; c < 3; ++c)
      inverseNorm = std::max(inverseNorm, double(std::fabs(mesh.normalToWorld[c][0])) +
                                              std::fabs(mesh.normalToWorld[c][1]) + std::fabs(mesh.normalToWorld[c][2]));
    const glm::vec3 t = glm::abs(glm::vec3(mesh.objectToWorld[3]));
    const double limit = kLimit / std::max(inverseNorm, 1.0) - std::max({t.x, t.y, t.z});
    range = std::min(range, limit);
  }
  return float(std::max(range, 0.0));
}

void EmbreeAccel::throwIfFailed(const char* where) {
  std::string message;
  {
    const std::lock_guard lock(m_errorMutex);
    message.swap(m_firstError);
  }
  if (!message.empty()) throw std::runtime_error(std::string("EmbreeAccel::") + where + ": " + message);
}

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
