// EmbreeAccel's instances: one static Embree scene per mesh asset, shared by
// its instances, and (Instanced mode) each object's own one-primitive scene.
#include "accel/embree/embree_accel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include <embree3/rtcore.h>
#include <glm/common.hpp>
#include <tbb/parallel_for.h>

#include "base/check.h"

namespace hgrid {

namespace {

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

}  // namespace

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
}  // namespace hgrid
