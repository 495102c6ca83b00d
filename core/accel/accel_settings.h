// Which acceleration structure a scene uses and how it is set up, as plain
// data: the scene model (scene/scene.h) and the project files hold these
// without the structures' own headers. The limits the settings must keep are
// checked in scene/scene_checks.h; accelerator.h makes the structures.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace hgrid {

enum class AccelKind { Brute, Grid, InteractiveGrid, HierarchicalGrid, Bvh, Embree };

// The kinds' names ("hgrid", "bvh", ...), as the command line and the
// project files spell them (defined with makeAccelerator, accelerator.cpp).
std::string_view accelName(AccelKind kind);
std::optional<AccelKind> parseAccelKind(std::string_view name);
const std::vector<AccelKind>& allAccelKinds();
// Every structure but brute force, the oracle they are checked against: what
// `hgrid check` checks by default, the benchmarks set side by side and the
// studio compares. In the order of allAccelKinds, so Embree comes last.
const std::vector<AccelKind>& comparedAccelKinds();

// How the Embree adapter hands edits to Embree (embree_accel.h says what
// Embree does in each): rebuild the flat geometries, refit them, or give
// every object its own scene under a two-level instance scene.
enum class EmbreeMode { Rebuild, Refit, Instanced };

// How Embree builds the world scene: Dynamic is what the viewport edits
// (ROBUST | DYNAMIC at LOW quality, a fast commit); the static builds drop
// DYNAMIC and build at MEDIUM or HIGH quality (Embree's best trees for a
// frame that does not change, every commit a full build). All stay ROBUST,
// the watertight answers the grids give.
enum class EmbreeBuild { Dynamic, StaticMedium, StaticHigh };

// How the Embree adapter answers a batch of rays (Accelerator::intersectBatch):
// one rtcIntersect1 / rtcOccluded1 per ray, or ray streams
// (rtcIntersect1M / rtcOccluded1M), which Embree traces as packets when the
// batch is marked coherent.
enum class EmbreeRays { Single, Stream };

struct AccelSettings {
  int resolution = 0;             // cells along the longest axis (leaf level); 0 = automatic
  int levels = 0;                 // hgrid: number of levels; 0 = from the resolution
  int branching = 2;              // hgrid: children per axis, 2 or 4
  float rebuildThreshold = 2.0f;  // igrid/hgrid: rebuild when logical/physical diagonal exceeds this
  bool skipEmptySpace = true;     // hgrid: jump over cells with nothing below them (ours, not the paper's)
  // hgrid: an object lives at the finest level where it overlaps at most
  // this many cells per axis (2..4). 2 is the paper's rule (8 cells at most).
  // 3 (27 at most, still a constant) is ours: a mesh's triangles stay in
  // cells their own size, so a ray meets a third as many of them
  // (performance.md), for 6 % more memory and 1.25 times the cost of
  // inserting the largest object rather than the smallest.
  int cellsPerAxis = 3;
  // hgrid: the leaf level's objects in bricks, small BVHs under the grid
  // (grid_bricks.h); off, the paper's pure hierarchical grid.
  bool bricks = true;
  EmbreeMode embreeMode = EmbreeMode::Rebuild;  // embree: how edits reach Embree
  EmbreeBuild embreeBuild = EmbreeBuild::Dynamic;  // embree: how the world scene is built
  EmbreeRays embreeRays = EmbreeRays::Single;      // embree: how batches are traced

  bool operator==(const AccelSettings&) const = default;
};

// The interactive and hierarchical grids: a logical box over a wrapped
// physical one, and the rebuild threshold.
inline bool isWrappedGrid(AccelKind kind) {
  return kind == AccelKind::InteractiveGrid || kind == AccelKind::HierarchicalGrid;
}

}  // namespace hgrid
