// The one interface of every acceleration structure (design.md): build from
// the scene's objects, insert, remove and update one object, commit a batch
// of edits, closest-hit and any-hit queries, and statistics. The renderer,
// `hgrid check`, the tests and the benchmarks swap structures through it.
//
// The word: the concept is a "structure" (an acceleration structure) in
// prose, messages and the studio; its interface is the type Accelerator, and
// `accel` is the short form in identifiers (AccelKind, AccelSettings, a
// variable `accel`) and the key by which users name one (--accel, the
// project file's "accel").
//
// Protocol: the structure keeps a reference to the SceneGeometry it was built
// from. To add an object, add it to the geometry, then insert(id). To move or
// scale it, set() it in the geometry, then update(id). To delete it, remove(id)
// here first, then remove it from the geometry. Call commit() after a batch of
// edits and before tracing. Queries are const and thread-safe between a
// commit() and the next edit; no query may run during an edit or between an
// edit and its commit() (Embree shares its buffers with the structure, and a
// grid is mid-update then): the caller stops tracing to edit.
//
// Batch queries (intersectBatch, occludedBatch) answer many rays in one
// virtual call, exactly as the single-ray calls would; the default loops over
// them, a structure with a faster path for many rays (Embree's streams)
// overrides them. They have their own names, not overloads of intersect, so
// the single-ray override of a structure does not hide them.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "accel/accel_settings.h"
#include "accel/bvh/bvh_tree.h"
#include "accel/scene_geometry.h"
#include "geometry/hit.h"
#include "math/ray.h"

namespace hgrid {

struct LevelStats {
  int level = 0;
  std::uint64_t cells = 0;          // physical cells
  std::uint64_t occupiedCells = 0;
  std::uint64_t references = 0;
  std::uint64_t objects = 0;        // objects whose home is this level
  float cellSize = 0.0f;            // longest-axis cell edge

  bool operator==(const LevelStats&) const = default;
};

struct AccelStats {
  std::uint64_t objects = 0;
  std::uint64_t cells = 0;       // grid cells or BVH nodes
  std::uint64_t references = 0;  // object references in cells or leaves
  std::uint64_t memoryBytes = 0;
  std::uint64_t rebuilds = 0;    // automatic rebuilds since build()
  float logicalOverPhysicalDiagonal = 1.0f;
  std::vector<LevelStats> levels;  // grids only; one entry for a flat grid
  // hgrid with bricks (grid_bricks.h): the bricks, the objects in them, and
  // the most one holds.
  std::uint64_t bricks = 0;
  std::uint64_t brickObjects = 0;
  std::uint64_t largestBrick = 0;
};

// What the studio draws over the viewport for a grid: its physical and
// logical boxes and, per level, the occupied cells as world boxes (at most a
// cap of them, with the full count) and the cells whose lists hold the
// selected object (for a wrapped object: the physical cells its logical
// cells map to, inside the physical box).
struct GridOverlayLevel {
  int level = 0;
  float cellSize = 0.0f;              // longest-axis cell edge
  std::uint64_t occupiedCount = 0;    // all occupied cells of the level
  std::vector<Aabb> occupiedCells;    // the first occupiedCount, capped
  std::vector<Aabb> selectedCells;    // cells holding the selected object
};

struct GridOverlay {
  Aabb physical;
  Aabb logical;               // = physical for the static grid
  int selectedLevel = -1;     // the selected object's level; -1: none or not held
  std::vector<GridOverlayLevel> levels;  // [0] = leaves
};

// Whether the rays of a batch are coherent: neighbours in the batch start
// close together and point alike, as camera rays in pixel order and the
// shadow rays from their hits to one light do; or divergent: neighbours
// start close together but point apart, as a bounce's mirror rays off
// curved surfaces and their hits' shadow rays do. A hint for the traversal
// (Embree's RTC_INTERSECT_CONTEXT_FLAG_COHERENT for coherent batches only);
// it never changes an answer.
enum class RayCoherence { Incoherent, Coherent, Divergent };

class Accelerator {
 public:
  virtual ~Accelerator() = default;

  virtual AccelKind kind() const = 0;
  virtual void build(const SceneGeometry& geometry) = 0;
  virtual void insert(GeometryId id) = 0;
  virtual void remove(GeometryId id) = 0;
  virtual void update(GeometryId id) = 0;
  virtual void commit() {}

  virtual bool intersect(const Ray& ray, Hit& hit, TraversalCounters* counters = nullptr) const = 0;
  virtual bool occluded(const Ray& ray) const = 0;

  // hits[i] = the closest hit of rays[i], Hit{} (invalid) when it misses;
  // blocked[i] = occluded(rays[i]). The spans have the same length.
  virtual void intersectBatch(std::span<const Ray> rays, std::span<Hit> hits, RayCoherence coherence) const;
  virtual void occludedBatch(std::span<const Ray> rays, std::span<std::uint8_t> blocked,
                             RayCoherence coherence) const;
  // What closest-hit queries of `rays` cost as one coherent batch (not
  // timed): by default the single-ray counters summed; the grids count
  // their packet walk.
  virtual TraversalCounters countCoherentBatch(std::span<const Ray> rays) const;

  virtual AccelStats stats() const = 0;
  // The grids' per-level figures of stats().levels, kept up to date as the
  // structure changes, so reading them costs O(levels), not O(cells): what
  // the session publishes with every frame. Empty for structures without cells.
  virtual std::vector<LevelStats> levelStats() const { return {}; }
  // Cells written by the last insert or update (removals excluded): the count
  // behind the constant-time claim. Structures without cells report 0.
  virtual std::uint64_t lastInsertCellCount() const { return 0; }
  // Logical over physical box diagonal (igrid, hgrid; 1 for the others), cheap
  // enough to read after every batch of edits.
  virtual float logicalOverPhysicalDiagonal() const { return 1.0f; }
  // The grids' overlay (nullopt for structures without cells); O(cells).
  virtual std::optional<GridOverlay> overlay(std::size_t cellCapPerLevel,
                                             std::optional<GeometryId> selected = std::nullopt) const {
    (void)cellCapPerLevel;
    (void)selected;
    return std::nullopt;
  }
  // Recount what the structure promises after commit() (its lists, counts
  // and bounds against the geometry it was given) and throw CheckFailure
  // (base/check.h) naming the first broken promise. O(size): for tests,
  // `hgrid check` after each edit, and HGRID_DCHECK at commit.
  virtual void verify() const {}
};

// A new, empty structure of that kind (defined in make_accelerator.cpp).
std::unique_ptr<Accelerator> makeAccelerator(AccelKind kind, const AccelSettings& settings = {});

}  // namespace hgrid
