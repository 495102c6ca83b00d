// The Embree 3 adapter (`embree`): what a user would pick instead of the
// paper's grids, and the second oracle of `hgrid check`. Spheres are native
// RTC_GEOMETRY_TYPE_SPHERE_POINT primitives and world triangles native
// triangles; a mesh instance is a two-level instance of one static Embree
// scene per distinct MeshBlas asset (built at HIGH quality once), so moving a
// mesh is a transform update. The world scene is ROBUST | DYNAMIC at
// RTC_BUILD_QUALITY_LOW, which makes Embree build it two-level: a BVH per
// geometry, and a top BVH over them rebuilt on every commit.
//
// How spheres and triangles are edited is the EmbreeMode (AccelSettings).
// What Embree 3.13 does in each, from its sources (kernels/common/scene.cpp,
// bvh_builder_twolevel, bvh_refit) and checked by timing commits:
//  * Rebuild: each kind is one Embree geometry over a flat buffer we own
//    (shared with Embree, primitive id -> GeometryId). A commit rebuilds the
//    triangle geometry's BVH when it changed, with the binned SAH of the
//    geometry's default quality (MEDIUM: the scene's LOW only selects the
//    two-level build; LOW on a geometry would mean Morton). Points have no two-level or per-geometry builder in Embree: all spheres
//    sit in one BVH (the curve/point OBB builder) that is rebuilt whole on
//    any commit of a modified scene, even one that moved only triangles.
//  * Refit: the same buffers at RTC_BUILD_QUALITY_REFIT. A triangle commit
//    refits the BVH when the topology is unchanged (Embree compares the index
//    buffer's modification counter), and rebuilds it (SAH) when the index
//    buffer was set again, which we do exactly when the primitive count
//    changed. Embree ignores REFIT for points: the spheres are rebuilt as in
//    Rebuild.
//  * Instanced: every sphere and triangle is its own one-primitive Embree
//    scene, instanced in the world scene like the meshes. Editing an object
//    (a move included) rewrites its own buffer and recommits its own scene
//    (in parallel with the others changed), then the world scene, whose top
//    BVH over all instances is rebuilt (SAH: this world is at MEDIUM).
//    Embree traverses instance BVHs with its fast box test (its instance
//    intersectors have no robust variant), so an own triangle's bounds are
//    widened by two vertices Embree never hits; see padOwnTriangle.
// The EmbreeBuild (AccelSettings) sets the world scene's flags: Dynamic is
// the above; StaticMedium / StaticHigh drop DYNAMIC for a single-level build
// of the whole world at that quality on every commit (HIGH adds spatial
// splits), Embree's best tree for a frame that does not change. The
// EmbreeRays setting picks how a batch of rays is traced: one rtcIntersect1
// per ray (the base class's loop) or ray streams, rtcIntersect1M /
// rtcOccluded1M, with RTC_INTERSECT_CONTEXT_FLAG_COHERENT when the caller
// marks the batch coherent (Embree then traces it as packets). A ray with a
// zero or denormal direction component, whose hits Embree's streams miss,
// goes alone through rtcIntersect1. Streams give
// Embree's packet kernels, whose sphere distances differ from its single-ray
// kernel's in the last bits, and which miss or hit a ray through an edge by
// their own rounding: they are checked against brute force with Embree's
// tolerance, not for equality with rtcIntersect1. An Instanced world is
// traced one ray at a time whatever the setting: Embree 3.13.5 hung in
// rtcOccluded1M (coherent) on such a world of 300 own-scene instances in
// our tests, after streams had run on another device.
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
#include <string_view>
#include <unordered_map>
#include <vector>

#include <glm/vec4.hpp>

#include "accel/accelerator.h"

namespace hgrid {

// The largest ray coordinate Embree accepts (its FLT_LARGE, 1.844e18): a
// query with an origin or direction component beyond it, in the world or
// in a mesh instance's space, fails Embree's `ray.valid()` assertion, which
// aborts the process (fuzz_edits found it: a ray from an object moved 1e20
// away, and one into a mesh instance scaled by 1e-38). EmbreeAccel answers a
// miss for a ray beyond its rayRange(): this limit, lowered at each commit
// so that no mesh instance's transform takes a ray within it past the
// limit. The other structures trace such rays. Geometry past the limit is
// beyond what Embree computes in range too: a hit point there may be missed
// (fuzz_edits: a sphere of radius 1e20, hit at t = 1e20 by our kernels).
inline constexpr float kEmbreeMaxRayCoordinate = 1.844e18f;

}  // namespace hgrid

// Embree's opaque handle types, so this header does not need Embree's.
struct RTCDeviceTy;
struct RTCSceneTy;
struct RTCGeometryTy;

namespace hgrid {

std::string_view embreeModeName(EmbreeMode mode);  // "rebuild", "refit", "instanced"
const std::vector<EmbreeMode>& allEmbreeModes();
std::string_view embreeBuildName(EmbreeBuild build);  // "dynamic", "static-medium", "static-high"
const std::vector<EmbreeBuild>& allEmbreeBuilds();
std::string_view embreeRaysName(EmbreeRays rays);  // "single", "stream"
// The label of an Embree configuration in rows and tests: "embree" for the
// viewport's (rebuild, dynamic, single rays), else "embree" followed by the
// mode when it is not rebuild and by build and rays when they are not the
// viewport's: "embree-refit", "embree-static-high-stream".
std::string embreeConfigLabel(const AccelSettings& settings);

class EmbreeAccel final : public Accelerator {
 public:
  // Throws std::runtime_error when Embree cannot make a device.
  explicit EmbreeAccel(EmbreeMode mode = EmbreeMode::Rebuild);
  explicit EmbreeAccel(const AccelSettings& settings);  // its embree* fields
  ~EmbreeAccel() override;
  EmbreeAccel(const EmbreeAccel&) = delete;
  EmbreeAccel& operator=(const EmbreeAccel&) = delete;

  AccelKind kind() const override { return AccelKind::Embree; }
  // The largest |coordinate| of a ray's origin and direction it traces (see
  // kEmbreeMaxRayCoordinate); past it a query answers a miss.
  float rayRange() const { return m_rayRange; }
  void build(const SceneGeometry& geometry) override;  // and commits
  void insert(GeometryId id) override;
  void remove(GeometryId id) override;
  void update(GeometryId id) override;
  void commit() override;

  // Counters are not filled: Embree does not expose its traversal.
  bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const override;
  bool occluded(const Ray& ray) const override;
  // Streams when the EmbreeRays setting says so, else one call per ray.
  void intersectBatch(std::span<const Ray> rays, std::span<Hit> hits, RayCoherence coherence) const override;
  void occludedBatch(std::span<const Ray> rays, std::span<std::uint8_t> blocked,
                     RayCoherence coherence) const override;
  AccelStats stats() const override;
  // Every live object present once, each instance naming its object.
  void verify() const override;

  EmbreeMode mode() const { return m_mode; }
  EmbreeRays rays() const { return m_rays; }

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
    std::vector<GeometryId> objects;       // primID -> GeometryId
    std::size_t sharedCount = 0;         // the primitive count Embree was last given
    const void* sharedVertices = nullptr;  // and the vertex buffer's address
    bool changed = false;                // contents, count or address changed since commit()
  };
  // One static Embree scene per distinct mesh asset, shared by its instances.
  struct Blas {
    MeshBlasPtr mesh;  // keeps the asset, and so the cache key, alive
    RTCSceneTy* scene = nullptr;
    std::uint32_t users = 0;
  };
  // An instance in the world scene: of a mesh asset's scene, or (Instanced
  // mode) of the object's own scene holding its one sphere or triangle.
  struct Instance {
    RTCGeometryTy* handle = nullptr;
    const MeshBlas* mesh = nullptr;
    RTCSceneTy* own = nullptr;             // the object's own scene (Instanced)
    RTCGeometryTy* ownGeometry = nullptr;  // its one geometry; Embree owns the buffer
    glm::vec4* ownVertices = nullptr;      // that buffer, as for a FlatGeometry
    ShapeKind kind = ShapeKind::Mesh;
    bool ownChanged = false;  // own scene to recommit in commit()
    GeometryId object = kInvalidGeometry;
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

  void addEntry(GeometryId id);
  void removeEntry(GeometryId id);
  // The Embree vertices of a sphere (1: x, y, z, r) or a triangle (3, w = 0);
  // returns how many.
  static unsigned primitiveVertices(const Shape& shape, glm::vec4* v);
  void writePrimitive(FlatGeometry& flat, std::uint32_t slot, const Shape& shape);
  bool instanced(ShapeKind kind) const { return kind == ShapeKind::Mesh || m_mode == EmbreeMode::Instanced; }
  std::uint32_t addInstance(GeometryId id, const Shape& shape);
  void setInstance(Instance& inst, const MeshInstance& instance);
  void makeOwnScene(std::uint32_t slot, const Shape& shape);
  void setOwnShape(std::uint32_t slot, const Shape& shape);
  void removeInstance(std::uint32_t slot);
  RTCSceneTy* acquireBlas(const MeshBlasPtr& mesh);
  void releaseBlas(const MeshBlas* mesh);
  void syncFlat(FlatGeometry& flat, int type);
  void commitOwnScenes();
  void releaseWorld();
  void throwIfFailed(const char* where);
  // Our hit from Embree's: the instance or geometry and primitive it names,
  // Embree's barycentrics where they are ours, at distance t.
  Hit hitFromEmbree(unsigned instID, unsigned geomID, unsigned primID, float u, float v, float t) const;
  FlatGeometry& flatFor(ShapeKind kind) { return kind == ShapeKind::Sphere ? m_spheres : m_triangles; }
  bool tracesStreams() const { return m_rays == EmbreeRays::Stream && m_mode != EmbreeMode::Instanced && m_scene; }
  std::size_t hostBytes() const;
  float rayRangeOfInstances() const;

  // Embree's device callbacks, defined with Embree's own signatures in embree_accel.cpp.
  struct Callbacks;
  friend struct Callbacks;

  EmbreeMode m_mode;
  EmbreeBuild m_build = EmbreeBuild::Dynamic;
  EmbreeRays m_rays = EmbreeRays::Single;
  const SceneGeometry* m_geometry = nullptr;
  RTCDeviceTy* m_device = nullptr;
  RTCSceneTy* m_scene = nullptr;
  FlatGeometry m_spheres, m_triangles;
  std::vector<Instance> m_instances;          // by geomID - kFirstInstanceGeomID; holes are free
  std::vector<std::uint32_t> m_freeInstances;  // reusable instance slots
  std::vector<std::uint32_t> m_ownChanged;     // slots whose own scene awaits commit()
  std::unordered_map<const MeshBlas*, Blas> m_blas;
  std::vector<Entry> m_entries;  // by GeometryId
  float m_rayRange = kEmbreeMaxRayCoordinate;  // rayRange(), set by commit()
  std::size_t m_liveCount = 0;

  std::atomic<std::int64_t> m_embreeBytes{0};  // from the memory monitor, all threads
  std::mutex m_errorMutex;                     // Embree may report from its build threads
  std::string m_firstError;
};

}  // namespace hgrid
