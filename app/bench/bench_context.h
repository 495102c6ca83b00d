// What every benchmark suite gets and the helpers they share: the run's
// options, the scenes (built-ins and the meshes of HGRID_DATA_DIR), a
// structure built over a scene with given settings, the named structures the
// edit benchmarks compare, and a rendered frame's time. Suites are functions
// from a context to a report (bench_suites.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "accel/accelerator.h"
#include "bench/bench_report.h"
#include "bench/bench_timing.h"
#include "render/progressive_renderer.h"
#include "scene/scene.h"
#include "scene/scene_shapes.h"

namespace hgrid::bench {

struct BenchContext {
  bool quick = false;  // the --quick sizes: every suite under a minute
  std::ostream& log;   // progress lines (stderr)
  std::optional<std::filesystem::path> dataDir;  // HGRID_DATA_DIR, if it exists
  std::optional<std::uint64_t> edits;            // --edits: the soak's edit count instead of its default

  RepeatPolicy repeats() const { return quick ? RepeatPolicy{1, 3} : RepeatPolicy{2, 7}; }
  // The mesh file, or nullopt (and a line on the log saying it is skipped)
  // when the data folder or the file is missing.
  std::optional<std::filesystem::path> dataFile(std::string_view name) const;
};

// HGRID_DATA_DIR, else ../shared/data beside the source tree; nullopt when
// the folder does not exist.
std::optional<std::filesystem::path> findDataDir();

// A scene model with its engine geometry. The geometry lives on the heap so
// a structure built over it survives moves of the LoadedScene.
struct LoadedScene {
  std::string name;
  Scene scene;
  std::unique_ptr<SceneGeometryView> view;
  SceneGeometry& geometry() { return view->geometry; }
  const SceneGeometry& geometry() const { return view->geometry; }
};

// "builtin:NAME[:ARG]" or a mesh file (one triangle object per triangle, or
// mesh instances with `asInstances`), with a framing camera for mesh files.
LoadedScene loadBenchScene(std::string_view spec, bool asInstances = false);

// A structure of `kind` built over the scene's geometry and committed.
std::unique_ptr<Accelerator> buildAccel(AccelKind kind, const SceneGeometry& geometry,
                                        const AccelSettings& settings = {});

// One full-resolution frame (no previews) of `spp` samples, as the viewport
// renders it: the scene's shading, all threads.
RenderOptions frameOptions(int width, int height, int spp = 1);
void renderFrame(const LoadedScene& scene, const Accelerator& accel, const RenderOptions& options);

// A structure under the name its rows and headline keys use: "hgrid", or
// "embree-refit" for Embree in one of its edit modes.
struct AccelVariant {
  std::string label;
  AccelKind kind;
  AccelSettings settings;
};

// The paper's pure hierarchical grid, without bricks, labelled "hgrid-pure".
AccelVariant pureHgridVariant();
// The settings the paper's figures use: every default, the hgrid pure.
inline AccelSettings paperSettings(AccelSettings s = {}) {
  s.bricks = false;
  return s;
}

// `kinds` with their default settings, in that order, then Embree in each of
// its edit modes (embree_accel.h): the structures of the edit benchmarks.
std::vector<AccelVariant> withEmbreeModes(std::initializer_list<AccelKind> kinds);

// A label as a headline key: "embree-refit" -> "embree_refit".
std::string headlineName(std::string label);

// The object with the largest bounding box (by diagonal): the ground plane
// of builtin:triangles.
GeometryId largestObject(const SceneGeometry& geometry);

// total / count, or 0 when there are no items, for rows.
inline double perItem(double total, double count) { return count > 0 ? total / count : 0.0; }

// Per-ray averages of a structure's traversal counters (countClosest over
// `rays`) as row fields: cells, leaf steps, objects tested, duplicates the
// mailbox skipped, retests it let through; and, for a structure that walks
// packets (the grids), what the same rays cost as one coherent batch:
// slices, cells and objects per packet, object-ray tests per ray, lane fill.
// Nothing for a structure that does not count (Embree): its fields stay out
// of the row.
void addTraversalCounts(Json& row, const Accelerator& accel, std::span<const Ray> rays);

}  // namespace hgrid::bench
