// Suite `fig4-update`: the paper's Fig. 4 (left) (Reinhard, Smits, Hansen,
// EGWR 2000, section 5): updates per second for moving the ground plane and
// for moving one small triangle of builtin:triangles, for the interactive
// and the hierarchical grid, against the grid size (AccelSettings.resolution,
// leaf cells along the longest axis). The paper: one to two orders of
// magnitude between plane and triangle for the interactive grid, about
// constant for the hierarchical grid.
//
// Two edits, each moving the object 0.01 up and back (an even number of
// times per run, so the scene does not drift and no rebuild triggers; the
// rows report stats().rebuilds to show it):
//  * `reinsert`: geometry.set + remove + insert + commit, the paper's update
//    (the object is taken out and put back): every cell of the object is
//    rewritten. This is Fig. 4, and the headline.
//  * `drag`: geometry.set + update + commit, the editor's path for a small
//    move: when the object stays in its cells the grids may keep them, so
//    this is the floor of an update rather than Fig. 4.
// Commit is a no-op for the grids. One update takes microseconds, too short
// for one clock read, so each timed run does many updates and the figure is
// the median over repeats of run time / updates.
#include <algorithm>
#include <cmath>
#include <string>

#include "check/random_edits.h"
#include "accel/grid/wrapped_grid.h"
#include "bench/bench_suites.h"

namespace hgrid::bench {

namespace {

struct MovedObject {
  std::string name;  // "plane" or "triangle"
  GeometryId id = kInvalidGeometry;
  Shape base, moved;
};

// The ground plane (the largest object) and one of the small triangles.
std::vector<MovedObject> movedObjects(const SceneGeometry& geometry) {
  const std::vector<GeometryId> ids = geometry.liveIds();
  const GeometryId plane = largestObject(geometry);
  const GeometryId triangle = plane == ids.front() ? ids[1] : ids.front();
  // A hundredth of a scene unit up: both stay inside the physical box.
  const glm::vec3 offset(0.0f, 0.0f, 0.01f);
  std::vector<MovedObject> objects;
  for (const auto& [name, id] : {std::pair{"plane", plane}, std::pair{"triangle", triangle}})
    objects.push_back({name, id, geometry.shape(id), translated(geometry.shape(id), offset)});
  return objects;
}

enum class Edit { Reinsert, Drag };
const char* editName(Edit edit) { return edit == Edit::Reinsert ? "reinsert" : "drag"; }

// `count` updates of one object, alternating the moved and the base shape
// (count is even: the object ends where it started). No structure: the
// geometry.set alone.
void moveBackAndForth(SceneGeometry& geometry, Accelerator* accel, Edit edit, const MovedObject& object, int count) {
  for (int i = 0; i < count; ++i) {
    geometry.set(object.id, (i & 1) ? object.base : object.moved);
    if (!accel) continue;
    if (edit == Edit::Reinsert) {
      accel->remove(object.id);
      accel->insert(object.id);
    } else {
      accel->update(object.id);
    }
    accel->commit();
  }
}

int longestAxisCells(const Accelerator& accel) {
  const auto& grid = dynamic_cast<const WrappedGridAccelerator&>(accel).grid();
  const glm::ivec3 n = grid.level(0).resolution();
  return std::max({n.x, n.y, n.z});
}

BenchReport runFig4UpdateSuite(const BenchContext& context) {
  BenchReport report("fig4-update");
  LoadedScene scene = loadBenchScene("builtin:triangles");
  SceneGeometry& geometry = scene.geometry();
  const std::vector<MovedObject> objects = movedObjects(geometry);
  const double target = context.quick ? 0.01 : 0.025;  // seconds per timed run
  const std::vector<int> resolutions =
      context.quick ? std::vector<int>{0, 8, 32, 128} : std::vector<int>{0, 4, 8, 16, 32, 64, 128, 256};
  const std::vector<AccelKind> kinds{AccelKind::InteractiveGrid, AccelKind::HierarchicalGrid};

  // The geometry side alone (set, no structure), the floor under every update.
  {
    std::vector<std::function<void()>> jobs;
    std::vector<int> counts;
    for (const MovedObject& object : objects) {
      const auto job = [&, o = &object](int count) { moveBackAndForth(geometry, nullptr, Edit::Drag, *o, count); };
      counts.push_back(calibrateCount(job, target, 2));
      jobs.push_back([job, count = counts.back()] { job(count); });
    }
    const std::vector<Timing> timings = timeInterleaved(jobs, context.repeats());
    for (std::size_t o = 0; o < objects.size(); ++o)
      report.setHeadline("geometry_set_us_" + objects[o].name, 1e6 * timings[o].median() / counts[o]);
  }

  // Headline figures, of the reinsert edit: [accel kind].
  double planeOverTriangleMax[2] = {0.0, 0.0};
  double hgridWorst = 0.0;
  for (int resolution : resolutions) {
    struct Job {
      std::size_t kind;  // index into kinds
      Edit edit;
      const MovedObject* object;
      Accelerator* accel;
      int count;
    };
    std::vector<std::unique_ptr<Accelerator>> accels;
    std::vector<Job> plan;
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      accels.push_back(buildAccel(kinds[k], geometry, paperSettings({.resolution = resolution})));
      Accelerator* accel = accels.back().get();
      for (Edit edit : {Edit::Reinsert, Edit::Drag})
        for (const MovedObject& object : objects) {
          const int count = calibrateCount(
              [&, accel, edit, o = &object](int n) { moveBackAndForth(geometry, accel, edit, *o, n); }, target, 2);
          plan.push_back({k, edit, &object, accel, count});
        }
    }
    std::vector<std::function<void()>> jobs;
    for (const Job& job : plan)
      jobs.push_back([&, job] { moveBackAndForth(geometry, job.accel, job.edit, *job.object, job.count); });
    const std::vector<Timing> timings = timeInterleaved(jobs, context.repeats());

    double reinsertUs[2][2] = {};  // [kind][object]; objects[0] is the plane
    for (std::size_t j = 0; j < plan.size(); ++j) {
      const Job& job = plan[j];
      // One more edit of this object, so lastInsertCellCount is its own.
      moveBackAndForth(geometry, job.accel, job.edit, *job.object, 2);
      const AccelStats stats = job.accel->stats();
      const double us = 1e6 * timings[j].median() / job.count;
      report.addRow({{"accel", std::string(accelName(kinds[job.kind]))},
                     {"resolution", resolution},
                     {"auto", resolution == 0},
                     {"grid_size", longestAxisCells(*job.accel)},
                     {"levels", stats.levels.size()},
                     {"edit", editName(job.edit)},
                     {"object", job.object->name},
                     {"updates_per_run", job.count},
                     {"us_per_update", us},
                     {"us_p10", 1e6 * timings[j].quantile(0.1) / job.count},
                     {"us_p90", 1e6 * timings[j].quantile(0.9) / job.count},
                     {"updates_per_s", 1e6 / us},
                     {"cells_written", job.accel->lastInsertCellCount()},
                     {"rebuilds", stats.rebuilds}});
      if (job.edit != Edit::Reinsert) continue;
      reinsertUs[job.kind][job.object == &objects[0] ? 0 : 1] = us;
      if (kinds[job.kind] == AccelKind::HierarchicalGrid) hgridWorst = std::max(hgridWorst, us);
    }
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      const double ratio = reinsertUs[k][0] / reinsertUs[k][1];
      planeOverTriangleMax[k] = std::max(planeOverTriangleMax[k], ratio);
      if (resolution == 0) report.setHeadline(std::string(accelName(kinds[k])) + "_plane_over_triangle", ratio);
    }
    context.log << "  resolution " << (resolution ? std::to_string(resolution) : "auto")
                << ": reinsert plane/triangle igrid " << reinsertUs[0][0] / reinsertUs[0][1] << ", hgrid "
                << reinsertUs[1][0] / reinsertUs[1][1] << "\n";
  }
  for (std::size_t k = 0; k < kinds.size(); ++k)
    report.setHeadline(std::string(accelName(kinds[k])) + "_plane_over_triangle_max", planeOverTriangleMax[k]);
  report.setHeadline("hgrid_update_us_max", hgridWorst);

  const auto updatePlot = [&](const char* file, const char* edit, const std::string& title) {
    report.addPlot({.file = file,
                    .title = title,
                    .x = "grid_size",
                    .y = "updates_per_s",
                    .xLabel = "grid size (leaf cells along the longest axis)",
                    .yLabel = "updates per second",
                    .series = {"accel", "object"},
                    .where = {{"auto", false}, {"edit", edit}},
                    .logX = true,
                    .logY = true});
  };
  updatePlot("fig4-update.png", "reinsert", "Fig. 4 (left): updates/s (remove + insert), builtin:triangles");
  updatePlot("fig4-drag.png", "drag", "updates/s of a small move (update), builtin:triangles");
  report.addPlot({.file = "fig4-cells.png",
                  .title = "Cells written by one update, builtin:triangles",
                  .x = "grid_size",
                  .y = "cells_written",
                  .xLabel = "grid size (leaf cells along the longest axis)",
                  .yLabel = "cells written",
                  .series = {"accel", "object"},
                  .where = {{"auto", false}, {"edit", "reinsert"}},
                  .logX = true,
                  .logY = true});
  report.addNote("reinsert = geometry.set + remove + insert + commit (the paper's update, every cell rewritten); "
                 "drag = geometry.set + update + commit; both move the object 0.01 up or back");
  report.addNote("us_per_update = median over repeats of run time / updates per run");
  report.addNote("resolution 0 rows (auto = true) are the automatic resolution; the headline's ratios and "
                 "hgrid_update_us_max are of the reinsert edit");
  report.addNote("geometry_set_us_* = the geometry.set alone, the part of an update no structure can save");
  return report;
}

const SuiteRegistration kSuite{
    {20, "fig4-update", "Fig. 4 left: updates/s of the ground plane and of a triangle vs grid size", runFig4UpdateSuite}};

}  // namespace

}  // namespace hgrid::bench
