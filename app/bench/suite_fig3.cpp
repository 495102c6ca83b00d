// Suite `fig3`: the paper's Fig. 3 (section 5): frames per second of the
// static grid, the interactive grid and the hierarchical grid over their
// resolution parameter, beside the BVH and Embree, on the two static test
// scenes, rendered as the viewport renders them (the scenes' shading, 1 spp).
// Every structure of a scene is timed interleaved with every other, so the
// ratios to the best grid setting are measured side by side.
#include <algorithm>
#include <cmath>
#include <limits>

#include "check/ray_families.h"
#include "bench/bench_suites.h"

namespace hgrid::bench {

namespace {

// One structure and its parameters. `resolution` 0 is the automatic choice;
// `levels` 0 is every level the resolution allows (hgrid only).
struct Setting {
  AccelKind kind;
  int resolution = 0;
  int levels = 0;
};

// The line a setting belongs to in the plot: hgrid with a capped level count
// is a structure of its own, as the paper's level parameter is.
std::string structureLabel(const Setting& s) {
  std::string label(accelName(s.kind));
  if (s.levels > 0) label += " L" + std::to_string(s.levels);
  return label;
}

// The sweep brackets each scene's best resolution. The sphereflake's floor
// (24 x 24) is 16 times the flake's width, so the flake's 7,381 spheres fill
// few cells until the longest axis has a hundred or more; below 64 a frame
// takes seconds and says nothing new.
std::vector<int> resolutions(std::string_view scene, bool quick) {
  if (scene == "sphereflake")
    return quick ? std::vector<int>{0, 64, 128, 256} : std::vector<int>{0, 64, 128, 256, 512};
  return quick ? std::vector<int>{0, 16, 32, 64, 128} : std::vector<int>{0, 16, 32, 64, 128, 256};
}

std::vector<Setting> settings(std::string_view scene, bool quick) {
  const std::vector<int> sweep = resolutions(scene, quick);
  std::vector<Setting> out;
  for (AccelKind kind : {AccelKind::Grid, AccelKind::InteractiveGrid, AccelKind::HierarchicalGrid})
    for (int r : sweep) out.push_back({kind, r, 0});
  // Levels capped at 3: the ground plane or floor no longer sits alone at
  // the top, so the ancestor walk is shorter, and costs more cells instead.
  for (int r : sweep) out.push_back({AccelKind::HierarchicalGrid, r, 3});
  out.push_back({AccelKind::Bvh});
  out.push_back({AccelKind::Embree});
  return out;
}

// The smallest median frame time among the settings of `kind`.
double bestSeconds(const std::vector<Setting>& all, const std::vector<Timing>& timings, AccelKind kind) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i].kind == kind) best = std::min(best, timings[i].median());
  return best;
}

BenchReport runFig3Suite(const BenchContext& context) {
  BenchReport report("fig3");
  // The full run renders 512 x 512, as the paper does (about 40 structures,
  // 9 frames each: tens of minutes on two cores); --quick a 96 x 96 frame.
  const int side = context.quick ? 96 : 512;
  const RenderOptions options = frameOptions(side, side, 1);

  for (const char* sceneName : {"sphereflake", "triangles"}) {
    const std::vector<Setting> all = settings(sceneName, context.quick);
    const LoadedScene scene = loadBenchScene(std::string("builtin:") + sceneName);
    std::vector<std::unique_ptr<Accelerator>> accels;
    std::vector<std::function<void()>> jobs;
    for (const Setting& s : all) {
      accels.push_back(
          buildAccel(s.kind, scene.geometry(), paperSettings({.resolution = s.resolution, .levels = s.levels})));
      jobs.push_back([&, a = accels.back().get()] { renderFrame(scene, *a, options); });
    }
    context.log << "  " << sceneName << ": " << all.size() << " structures, " << side << "x" << side << "\n";
    const std::vector<Timing> timings = timeInterleaved(jobs, context.repeats());
    // The frame's camera rays, one per pixel centre, for the counters.
    const std::vector<Ray> cameraRays = hgrid::cameraRays(scene.scene.camera, side, side);

    const double gridBest = bestSeconds(all, timings, AccelKind::Grid);
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Setting& s = all[i];
      const AccelStats stats = accels[i]->stats();
      const double seconds = timings[i].median();
      Json row{{"scene", sceneName},
               {"accel", accelName(s.kind)},
               {"structure", structureLabel(s)},
               // bvh and embree have no resolution: their one setting is automatic.
               {"setting", s.resolution == 0 ? "automatic" : "sweep"},
               {"resolution", s.resolution},
               {"log2_resolution", s.resolution > 0 ? std::log2(double(s.resolution)) : 0.0},
               {"levels", s.levels},
               {"fps", 1.0 / seconds},
               {"frame_ms", 1e3 * seconds},
               {"speed_vs_grid_best", gridBest / seconds}};
      // What the request became: the leaf cells (after memory caps and the
      // hgrid's power-of-branching rounding) and the levels built.
      row["leaf_cells"] = stats.levels.empty() ? 0 : stats.levels.front().cells;
      row["levels_built"] = stats.levels.size();
      addTraversalCounts(row, *accels[i], cameraRays);
      report.addRow(std::move(row));
    }

    const std::string suffix = std::string("_") + sceneName;
    const double igridBest = bestSeconds(all, timings, AccelKind::InteractiveGrid);
    const double hgridBest = bestSeconds(all, timings, AccelKind::HierarchicalGrid);
    report.setHeadline("igrid_vs_grid" + suffix, gridBest / igridBest);
    report.setHeadline("hgrid_vs_grid" + suffix, gridBest / hgridBest);
    report.setHeadline("hgrid_vs_bvh" + suffix, bestSeconds(all, timings, AccelKind::Bvh) / hgridBest);
    report.setHeadline("hgrid_vs_embree" + suffix, bestSeconds(all, timings, AccelKind::Embree) / hgridBest);
    if (std::string_view(sceneName) == "triangles") {
      report.setHeadline("igrid_vs_grid", gridBest / igridBest);
      report.setHeadline("hgrid_vs_grid", gridBest / hgridBest);
    }
  }

  report.addPlot({.file = "fig3.png",
                  .title = "Frames per second against grid resolution (paper Fig. 3)",
                  .x = "log2_resolution",
                  .y = "fps",
                  .xLabel = "log2 of the leaf cells along the longest axis (requested)",
                  .yLabel = "frames per second",
                  .series = {"structure"},
                  .panel = "scene",
                  .where = {{"setting", "sweep"}}});
  report.addPlot({.file = "fig3-automatic.png",
                  .title = "Frames per second at the automatic resolution, beside the BVH and Embree",
                  .x = "structure",
                  .y = "fps",
                  .xLabel = "structure",
                  .yLabel = "frames per second",
                  .panel = "scene",
                  .where = {{"setting", "automatic"}},
                  .kind = "bar"});
  report.addNote("X_vs_grid = best grid median frame time / best X median frame time over all settings "
                 "(levels capped or not); below 1 means X is slower. The main keys are the triangles scene's.");
  report.addNote("The paper (30 processors, SGI Origin 2000) reports the interactive grid 12-16% and the "
                 "hierarchical grid 21-25% slower than the grid (igrid_vs_grid about 0.84-0.88, hgrid_vs_grid "
                 "about 0.75-0.79), and on the triangles scene the hgrid at 16.0 fps about equal to the BVH's "
                 "16.4 fps (hgrid_vs_bvh_triangles about 0.98); on the sphereflake every grid beats the BVH "
                 "over a range of resolutions.");
  report.addNote("structure 'hgrid Ln' is the hgrid with its levels capped at n (AccelSettings.levels).");
  report.addNote("resolution 0 is each structure's automatic choice; leaf_cells and levels_built are what "
                 "the request became after memory caps and the hgrid's power-of-branching rounding.");
  return report;
}

const SuiteRegistration kSuite{
    {10, "fig3", "paper Fig. 3: fps over grid resolution, grid/igrid/hgrid beside bvh and embree", runFig3Suite}};

}  // namespace

}  // namespace hgrid::bench
