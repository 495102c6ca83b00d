// Suite `branching`: the hierarchical grid with 2 against 4 children per
// axis (the paper's section 5, last paragraphs before the expanding scenes:
// "very similar" frame rates, slightly better update rates with 4, since the
// scenes' size differences match that structure better). Measured on both
// static scenes at the automatic resolution and at two that are powers of
// both 2 and 4: frame time, the time of one object's update (small and large
// objects, the interactive grid beside them for reference), memory and levels.
#include <algorithm>

#include <glm/geometric.hpp>

#include "bench/bench_suites.h"
#include "scene/scene_shapes.h"

namespace hgrid::bench {

namespace {

struct Variant {
  AccelKind kind;
  int branching;
};

std::string structureLabel(const Variant& v) {
  return v.kind == AccelKind::HierarchicalGrid ? "hgrid b" + std::to_string(v.branching) : std::string(accelName(v.kind));
}

double diagonal(const Aabb& box) { return glm::length(box.hi - box.lo); }

// Each structure moves objects in its own copy of the geometry, so the
// interleaved jobs never see each other's edits. A run moves the next object
// of `ids` to its other position: out by `offset`, back on the next lap.
struct MoveJob {
  SceneGeometry geometry;
  std::unique_ptr<Accelerator> accel;
  const std::vector<GeometryId>* ids = nullptr;
  const std::vector<Shape>* home = nullptr;
  const std::vector<Shape>* away = nullptr;
  std::size_t runs = 0;

  void operator()() {
    const std::size_t i = runs % ids->size();
    const bool out = (runs / ids->size()) % 2 == 0;
    ++runs;
    geometry.set((*ids)[i], out ? (*away)[i] : (*home)[i]);
    accel->update((*ids)[i]);
    accel->commit();
  }
};

// The objects to move: the `count` with the smallest bounding diagonal, or the
// single largest; their shapes where they are and moved by `offset`.
struct MoveSet {
  std::vector<GeometryId> ids;
  std::vector<Shape> home, away;
};

MoveSet moveSet(const LoadedScene& scene, bool large, std::size_t count, const glm::vec3& offset) {
  const SceneGeometry& geometry = scene.geometry();
  std::vector<GeometryId> ids = geometry.liveIds();
  std::sort(ids.begin(), ids.end(), [&](GeometryId a, GeometryId b) {
    return diagonal(geometry.bounds(a)) < diagonal(geometry.bounds(b));
  });
  if (large)
    ids.erase(ids.begin(), ids.end() - 1);
  else
    ids.resize(std::min(count, ids.size()));
  MoveSet set;
  for (GeometryId id : ids) {
    SceneObject object = scene.scene.objects[scene.view->objectIndex[id]];
    set.ids.push_back(id);
    set.home.push_back(shapeOf(scene.scene, object));
    object.transform.translation += offset;
    set.away.push_back(shapeOf(scene.scene, object));
  }
  return set;
}

BenchReport runBranchingSuite(const BenchContext& context) {
  BenchReport report("branching");
  const int side = context.quick ? 96 : 192;
  const RenderOptions options = frameOptions(side, side, 1);
  const Variant b2{AccelKind::HierarchicalGrid, 2}, b4{AccelKind::HierarchicalGrid, 4};
  // Single moves take microseconds: many of them, so the median is steady.
  const RepeatPolicy movePolicy = context.quick ? RepeatPolicy{50, 400} : RepeatPolicy{200, 2000};

  for (const char* sceneName : {"sphereflake", "triangles"}) {
    const LoadedScene scene = loadBenchScene(std::string("builtin:") + sceneName);
    const std::string suffix = std::string("_") + sceneName;
    // Automatic, and powers of both 2 and 4. The sphereflake's flake is a
    // 16th of its floor: below 64 cells a frame takes seconds (see fig3).
    const std::vector<int> resolutions = std::string_view(sceneName) == "sphereflake" ? std::vector<int>{0, 64, 256}
                                                                                       : std::vector<int>{0, 16, 64};

    // Frame time, memory and levels: every (resolution, branching) of the
    // scene timed interleaved.
    std::vector<std::unique_ptr<Accelerator>> accels;
    std::vector<std::function<void()>> renders;
    for (int r : resolutions)
      for (const Variant& v : {b2, b4}) {
        accels.push_back(buildAccel(v.kind, scene.geometry(), {.resolution = r, .branching = v.branching}));
        renders.push_back([&, a = accels.back().get()] { renderFrame(scene, *a, options); });
      }
    context.log << "  " << sceneName << ": frames of " << renders.size() << " structures\n";
    const std::vector<Timing> frames = timeInterleaved(renders, context.repeats());
    for (std::size_t i = 0; i < accels.size(); ++i) {
      const Variant& v = i % 2 == 0 ? b2 : b4;
      const AccelStats stats = accels[i]->stats();
      const double seconds = frames[i].median();
      const double b2Seconds = frames[i - i % 2].median();
      report.addRow({{"part", "frame"},
                     {"scene", sceneName},
                     {"structure", structureLabel(v)},
                     {"branching", v.branching},
                     {"resolution", resolutions[i / 2]},
                     {"frame_ms", 1e3 * seconds},
                     {"fps", 1.0 / seconds},
                     {"b4_vs_b2", v.branching == 4 ? b2Seconds / seconds : 1.0},
                     {"levels", stats.levels.size()},
                     {"leaf_cells", stats.levels.empty() ? 0 : stats.levels.front().cells},
                     {"memory_mb", double(stats.memoryBytes) / (1024.0 * 1024.0)}});
      if (v.branching == 4 && resolutions[i / 2] == 0) {
        report.setHeadline("b4_vs_b2_frame" + suffix, b2Seconds / seconds);
        report.setHeadline("b4_over_b2_memory" + suffix,
                           double(stats.memoryBytes) / double(accels[i - 1]->stats().memoryBytes));
        report.setHeadline("levels_b2" + suffix, double(accels[i - 1]->stats().levels.size()));
        report.setHeadline("levels_b4" + suffix, double(stats.levels.size()));
      }
    }

    // One object's update: small objects (each in turn) and the largest, at
    // each resolution, hgrid b2, b4 and the igrid interleaved.
    const glm::vec3 offset(0.01f * diagonal(scene.geometry().sceneBounds()), 0.0f, 0.0f);
    for (bool large : {false, true}) {
      const MoveSet set = moveSet(scene, large, 200, offset);
      for (int r : resolutions) {
        const std::vector<Variant> variants{b2, b4, {AccelKind::InteractiveGrid, 0}};
        std::vector<MoveJob> movers(variants.size());
        std::vector<std::function<void()>> jobs;
        for (std::size_t k = 0; k < variants.size(); ++k) {
          MoveJob& job = movers[k];
          job.geometry = scene.geometry();
          job.accel = buildAccel(variants[k].kind, job.geometry,
                                 {.resolution = r, .branching = std::max(2, variants[k].branching)});
          job.ids = &set.ids;
          job.home = &set.home;
          job.away = &set.away;
          jobs.push_back([&job] { job(); });
        }
        const std::vector<Timing> moves = timeInterleaved(jobs, movePolicy);
        const double b2Seconds = moves[0].median();
        for (std::size_t k = 0; k < variants.size(); ++k) {
          const double seconds = moves[k].median();
          report.addRow({{"part", "update"},
                         {"scene", sceneName},
                         {"structure", structureLabel(variants[k])},
                         {"branching", variants[k].branching},
                         {"resolution", r},
                         {"object", large ? "large" : "small"},
                         {"objects_moved", set.ids.size()},
                         {"update_us", 1e6 * seconds},
                         {"b4_vs_b2", b2Seconds / seconds},
                         {"cells_written_last", movers[k].accel->lastInsertCellCount()}});
        }
        if (r == 0) {
          const double ratio = b2Seconds / moves[1].median();
          report.setHeadline(std::string("b4_vs_b2_update") + (large ? "_large" : "") + suffix, ratio);
          if (!large && std::string_view(sceneName) == "triangles") report.setHeadline("b4_vs_b2_update", ratio);
        }
      }
    }
  }

  report.addPlot({.file = "branching-frame.png",
                  .title = "hgrid, 2 or 4 children per axis: frames per second",
                  .x = "resolution",
                  .y = "fps",
                  .xLabel = "requested resolution (0 = automatic)",
                  .yLabel = "frames per second",
                  .series = {"structure"},
                  .panel = "scene",
                  .where = {{"part", "frame"}},
                  .kind = "bar"});
  report.addPlot({.file = "branching-update.png",
                  .title = "One object's update (median of single moves)",
                  .x = "resolution",
                  .y = "update_us",
                  .xLabel = "requested resolution (0 = automatic)",
                  .yLabel = "microseconds per update",
                  .series = {"structure", "object"},
                  .panel = "scene",
                  .where = {{"part", "update"}},
                  .logY = true,
                  .kind = "bar"});
  report.addPlot({.file = "branching-memory.png",
                  .title = "hgrid memory, 2 or 4 children per axis",
                  .x = "resolution",
                  .y = "memory_mb",
                  .xLabel = "requested resolution (0 = automatic)",
                  .yLabel = "MiB",
                  .series = {"structure"},
                  .panel = "scene",
                  .where = {{"part", "frame"}},
                  .kind = "bar"});
  report.addNote("b4_vs_b2 = b2's median time / b4's median time, measured interleaved: above 1 means 4 children "
                 "per axis is faster. Headline keys are at the automatic resolution; b4_vs_b2_update is the "
                 "triangles scene's small objects.");
  report.addNote("An update is SceneGeometry::set of a precomputed shape (the same for every structure), "
                 "update() and commit(); small = the 200 objects with the smallest bounds, each in turn, moved "
                 "by 1% of the scene's diagonal and back; large = the largest object (the ground plane or floor). "
                 "cells_written_last = the cells the last moved object went into.");
  report.addNote("The paper: frame rates with 4 per axis very similar to 2; update rates slightly better with 4.");
  return report;
}

const SuiteRegistration kSuite{
    {50, "branching", "hgrid with 2 or 4 children per axis: frame time, update time, memory, levels",
     runBranchingSuite}};

}  // namespace

}  // namespace hgrid::bench
