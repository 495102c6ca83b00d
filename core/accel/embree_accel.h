// The Embree 3 adapter (`embree`): what a user would pick instead of the
// paper's grids, and the second oracle of `hgrid check`. Spheres are native
// RTC_GEOMETRY_TYPE_SPHERE_POINT primitives and world triangles native
// triangles, each kind one Embree geometry over a flat buffer we own (shared
// with Embree, primitive id -> ObjectId); a mesh instance is a two-level
// instance of one static Embree scene per distinct MeshBlas asset, so moving
// a mesh is a transform update. The world scene is ROBUST | DYNAMIC (edits
// happen there), the per-asset scenes ROBUST and built at HIGH quality once.
// Edits are applied to our buffers at once and handed to Embree by commit();
// Embree's errors arrive through the device error callback and are thrown
// from build() and commit(), never from a query. Queries are const and may
// run from many threads at once between commits. Each EmbreeAccel owns its
// RTCDevice: its memory monitor then measures exactly this structure, errors
// are attributed to it, and with Embree's TBB tasking a device costs no
// threads of its own.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/vec4.hpp>

#include "accel/accelerator.h"

// Embree's opaque handle types, so this header does not need Embree's.
struct RTCDeviceTy;
struct RTCSceneTy;
struct RTCGeometryTy;

namespace hgrid {

class EmbreeAccel final : public Accelerator {
 public:
  EmbreeAccel();  // throws std::runtime_error when Embree cannot make a device
  ~EmbreeAccel() override;
  EmbreeAccel(const EmbreeAccel&) = delete;
  EmbreeAccel& operator=(const EmbreeAccel&) = delete;

  AccelKind kind() const override { return AccelKind::Embree; }
  void build(const SceneGeometry& geometry) override;  // and commits
  void insert(ObjectId id) override;
  void remove(ObjectId id) override;
  void update(ObjectId id) override;
  void commit() override;

  // Counters are not filled: Embree does not expose its traversal.
  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const override;
  bool occluded(const Ray& ray) const override;
  AccelStats stats() const override;

 private:
  // The spheres or the world triangles: one Embree geometry whose primitives
  // are stored in `vertices` (1 vertex a sphere: x, y, z, r; 3 a triangle,
  // padded to 16 bytes, which also satisfies Embree's rule that the last
  // vertex be readable by a 16-byte load). It exists only while non-empty.
  struct FlatGeometry {
    unsigned geomID = 0;
    unsigned verticesPerPrimitive = 1;
    RTCGeometryTy* handle = nullptr;
    std::vector<glm::vec4> vertices;
    std::vector<std::uint32_t> indices;  // triangles: 0, 1, 2, 3, ... (Embree wants an index buffer)
    std::vector<ObjectId> objects;       // primID -> ObjectId
    bool resized = false;                // primitive count or buffer address changed
    bool changed = false;                // contents changed in place
  };
  // One static Embree scene per distinct mesh asset, shared by its instances.
  struct Blas {
    MeshBlasPtr mesh;  // keeps the asset, and so the cache key, alive
    RTCSceneTy* scene = nullptr;
    std::uint32_t users = 0;
  };
  struct Instance {
    RTCGeometryTy* handle = nullptr;
    const MeshBlas* mesh = nullptr;
    ObjectId object = kInvalidObject;
  };
  // Where an object lives: in a FlatGeometry (slot = primID) or an instance
  // (slot = index into m_instances).
  struct Entry {
    bool present = false;
    ShapeKind kind = ShapeKind::Sphere;
    std::uint32_t slot = 0;
  };

  static constexpr unsigned kSphereGeomID = 0;
  static constexpr unsigned kTriangleGeomID = 1;
  static constexpr unsigned kFirstInstanceGeomID = 2;

  void addEntry(ObjectId id);
  void removeEntry(ObjectId id);
  void writePrimitive(FlatGeometry& flat, std::uint32_t slot, const Shape& shape);
  void addInstance(ObjectId id, const MeshInstance& instance);
  void setInstance(Instance& inst, const MeshInstance& instance);
  void removeInstance(std::uint32_t slot);
  RTCSceneTy* acquireBlas(const MeshBlasPtr& mesh);
  void releaseBlas(const MeshBlas* mesh);
  void syncFlat(FlatGeometry& flat, int type);
  void releaseWorld();
  void throwIfFailed(const char* where);
  FlatGeometry& flatFor(ShapeKind kind) { return kind == ShapeKind::Sphere ? m_spheres : m_triangles; }
  std::size_t hostBytes() const;

  // Embree's device callbacks, defined with Embree's own signatures in the .cpp.
  struct Callbacks;
  friend struct Callbacks;

  const SceneGeometry* m_geometry = nullptr;
  RTCDeviceTy* m_device = nullptr;
  RTCSceneTy* m_scene = nullptr;
  FlatGeometry m_spheres, m_triangles;
  std::vector<Instance> m_instances;          // by geomID - kFirstInstanceGeomID; holes are free
  std::vector<std::uint32_t> m_freeInstances;  // reusable instance slots
  std::unordered_map<const MeshBlas*, Blas> m_blas;
  std::vector<Entry> m_entries;  // by ObjectId
  std::size_t m_liveCount = 0;

  std::atomic<std::int64_t> m_embreeBytes{0};  // from the memory monitor, all threads
  std::mutex m_errorMutex;                     // Embree may report from its build threads
  std::string m_firstError;
};

}  // namespace hgrid
