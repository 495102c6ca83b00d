// Suite `fig4-expand`: the paper's Fig. 4 (right): frame rate over time in
// the expanding triangles scene. The triangles stand still for a few frames,
// then follow their motion paths outwards; every frame moves them to where
// their paths are at time t, tells each structure with update(), and renders.
// The interactive and hierarchical grids wrap the moving triangles into a
// growing logical box until its diagonal passes twice the physical one and
// they rebuild; the static grid is rebuilt every frame (its update() plus
// commit() is a rebuild) as the baseline; the BVH refits, Embree re-commits.
#include <algorithm>

#include "bench/bench_suites.h"
#include "scene/scene_shapes.h"

namespace hgrid::bench {

namespace {

// A triangle with a motion path: its object in the scene and its geometry id.
struct Mover {
  const MotionPath* path;
  std::size_t objectIndex;
  GeometryId geometryId;
};

std::vector<Mover> movers(const LoadedScene& scene) {
  std::vector<Mover> out;
  const std::vector<std::uint32_t>& index = scene.view->objectIndex;
  for (const MotionPath& path : scene.scene.motions)
    for (GeometryId id = 0; id < index.size(); ++id)
      if (scene.scene.objects[index[id]].id == path.object) out.push_back({&path, index[id], id});
  return out;
}

// Puts every mover where its path is at time t, in the scene and in the
// geometry; the structures are told afterwards, each timed on its own.
void moveTo(LoadedScene& scene, const std::vector<Mover>& moving, float t) {
  for (const Mover& m : moving) {
    SceneObject& object = scene.scene.objects[m.objectIndex];
    object.transform.translation = m.path->positionAt(t);
    scene.geometry().set(m.geometryId, shapeOf(scene.scene, object));
  }
}

// Median of `key` over the rows of `accel` with frame in [first, last).
double medianOver(const std::vector<Json>& rows, std::string_view accel, const char* key, int first, int last) {
  std::vector<double> values;
  for (const Json& row : rows)
    if (row["accel"] == accel && row["frame"].get<int>() >= first && row["frame"].get<int>() < last)
      values.push_back(row[key].get<double>());
  return values.empty() ? 0.0 : median(values);
}

BenchReport runFig4ExpandSuite(const BenchContext& context) {
  BenchReport report("fig4-expand");
  // Small frames: every frame renders each structure context.repeats() times.
  const int side = context.quick ? 80 : 128;
  const int stillFrames = context.quick ? 4 : 8;
  const int frames = context.quick ? 45 : 75;
  const float dt = context.quick ? 0.6f : 0.4f;  // scene seconds a frame; the rebuild comes near t = 15
  const int window = context.quick ? 4 : 8;      // frames of the medians before and after the rebuild
  const RenderOptions options = frameOptions(side, side, 1);

  LoadedScene scene = loadBenchScene("builtin:triangles-expanding");
  const std::vector<Mover> moving = movers(scene);
  const std::vector<AccelKind>& kinds = comparedAccelKinds();
  std::vector<std::unique_ptr<Accelerator>> accels;
  std::vector<std::function<void()>> renders;
  for (AccelKind kind : kinds) {
    accels.push_back(buildAccel(kind, scene.geometry(), paperSettings()));
    renders.push_back([&, a = accels.back().get()] { renderFrame(scene, *a, options); });
  }
  context.log << "  " << moving.size() << " moving triangles, " << frames << " frames of " << dt << " s, " << side
              << "x" << side << "\n";

  // Frames at which the igrid or the hgrid rebuilt (the plot's marks), and
  // each structure's first.
  std::vector<double> rebuildFrames;
  std::vector<int> firstRebuild(kinds.size(), -1);
  std::vector<std::uint64_t> rebuildsSoFar(kinds.size(), 0);
  for (int frame = 0; frame < frames; ++frame) {
    const float t = float(std::max(0, frame - stillFrames)) * dt;
    const bool moves = frame > stillFrames;
    if (moves) moveTo(scene, moving, t);

    // The edits, each structure timed once: a frame's update is one event of
    // the series and not repeatable (a rebuild happens once).
    std::vector<double> updateSeconds(kinds.size(), 0.0);
    for (std::size_t k = 0; k < kinds.size() && moves; ++k) {
      const auto start = std::chrono::steady_clock::now();
      for (const Mover& m : moving) accels[k]->update(m.geometryId);
      accels[k]->commit();
      updateSeconds[k] = secondsSince(start);
    }
    // The render is repeatable: the median of interleaved repeats.
    const std::vector<Timing> renderTimings = timeInterleaved(renders, context.repeats());

    const double gridSeconds = updateSeconds[0] + renderTimings[0].median();
    for (std::size_t k = 0; k < kinds.size(); ++k) {
      const AccelStats stats = accels[k]->stats();
      const bool wrapped = isWrappedGrid(kinds[k]);
      if (wrapped && stats.rebuilds > rebuildsSoFar[k]) {
        if (firstRebuild[k] < 0) firstRebuild[k] = frame;
        if (std::find(rebuildFrames.begin(), rebuildFrames.end(), double(frame)) == rebuildFrames.end())
          rebuildFrames.push_back(frame);
      }
      rebuildsSoFar[k] = stats.rebuilds;
      const double frameSeconds = updateSeconds[k] + renderTimings[k].median();
      report.addRow({{"frame", frame},
                     {"t", t},
                     {"accel", accelName(kinds[k])},
                     {"family", wrapped || kinds[k] == AccelKind::Grid ? "grids" : "others"},
                     {"frame_ms", 1e3 * frameSeconds},
                     {"update_ms", moves ? Json(1e3 * updateSeconds[k]) : Json()},  // none when still
                     {"render_ms", 1e3 * renderTimings[k].median()},
                     {"fps", 1.0 / frameSeconds},
                     {"speed_vs_grid", gridSeconds / frameSeconds},
                     {"rebuilds", stats.rebuilds},
                     {"diagonal_ratio", stats.logicalOverPhysicalDiagonal}});
    }
    if (frame % 10 == 0) context.log << "  frame " << frame << " t=" << t << "\n";
  }

  // Frame rates at the start (still), just before and just after the first
  // rebuild, as medians over a few frames.
  const std::vector<Json>& rows = report.rows();
  for (std::size_t k = 1; k <= 2; ++k) {
    const std::string name(accelName(kinds[k]));
    const int rebuild = firstRebuild[k];
    report.setHeadline(name + "_first_rebuild_frame", rebuild);
    if (rebuild < 0) continue;
    report.setHeadline(name + "_first_rebuild_t", float(rebuild - stillFrames) * dt);
    const double start = medianOver(rows, name, "fps", 0, stillFrames + 1);
    const double before = medianOver(rows, name, "fps", rebuild - window, rebuild);
    const double after = medianOver(rows, name, "fps", rebuild + 1, rebuild + 1 + window);
    report.setHeadline(name + "_fps_before_over_start", before / start);
    report.setHeadline(name + "_fps_after_over_before", after / before);
    report.setHeadline(name + "_fps_after_over_start", after / start);
    report.setHeadline(name + "_rebuild_frame_update_ms",
                       medianOver(rows, name, "update_ms", rebuild, rebuild + 1));
    // Against the grid rebuilt every frame the camera's share cancels
    // (triangles leave the view): what the stretched logical box costs, and
    // what the rebuild wins back.
    report.setHeadline(name + "_speed_vs_grid_before",
                       medianOver(rows, name, "speed_vs_grid", rebuild - window, rebuild));
    report.setHeadline(name + "_speed_vs_grid_after",
                       medianOver(rows, name, "speed_vs_grid", rebuild + 1, rebuild + 1 + window));
  }
  // Moving frames: each structure's frame time and update time against the
  // grid rebuilt every frame.
  const double gridFrame = medianOver(rows, "grid", "frame_ms", stillFrames + 1, frames);
  const double gridUpdate = medianOver(rows, "grid", "update_ms", stillFrames + 1, frames);
  for (std::size_t k = 1; k < kinds.size(); ++k) {
    const std::string name(accelName(kinds[k]));
    report.setHeadline(name + "_vs_grid_frame",
                       gridFrame / medianOver(rows, name, "frame_ms", stillFrames + 1, frames));
    report.setHeadline(name + "_vs_grid_update",
                       gridUpdate / medianOver(rows, name, "update_ms", stillFrames + 1, frames));
  }

  report.addPlot({.file = "fig4-expand.png",
                  .title = "Frame rate over time, expanding triangles (paper Fig. 4 right)",
                  .x = "frame",
                  .y = "fps",
                  .xLabel = "frame",
                  .yLabel = "frames per second (update + render)",
                  .series = {"accel"},
                  .where = {{"family", "grids"}},
                  .xMarks = rebuildFrames,
                  .xMarksLabel = "igrid/hgrid rebuild"});
  report.addPlot({.file = "fig4-expand-vs-grid.png",
                  .title = "Speed against the grid rebuilt every frame (same frame)",
                  .x = "frame",
                  .y = "speed_vs_grid",
                  .xLabel = "frame",
                  .yLabel = "grid frame time / frame time",
                  .series = {"accel"},
                  .logY = true,
                  .xMarks = rebuildFrames,
                  .xMarksLabel = "igrid/hgrid rebuild"});
  report.addPlot({.file = "fig4-expand-update.png",
                  .title = "Update time per frame (all moving triangles)",
                  .x = "frame",
                  .y = "update_ms",
                  .xLabel = "frame",
                  .yLabel = "update + commit, ms",
                  .series = {"accel"},
                  .logY = true,
                  .xMarks = rebuildFrames,
                  .xMarksLabel = "igrid/hgrid rebuild"});
  report.addPlot({.file = "fig4-expand-diagonal.png",
                  .title = "Logical over physical diagonal (rebuild above the threshold)",
                  .x = "frame",
                  .y = "diagonal_ratio",
                  .xLabel = "frame",
                  .yLabel = "logical / physical diagonal",
                  .series = {"accel"},
                  .where = {{"family", "grids"}},
                  .xMarks = rebuildFrames,
                  .xMarksLabel = "igrid/hgrid rebuild"});
  report.addNote("frame_ms = update_ms + render_ms (update_ms empty in the still frames). update_ms is timed once per frame (a frame's moves, and a "
                 "rebuild, happen once); render_ms is the median of interleaved repeats of every structure's "
                 "render of that frame. Headline medians are over frames.");
  report.addNote("The first frames are still (no update); the motion starts after them. The static grid's "
                 "update is a full rebuild every frame; the BVH refits (and rebuilds when its SAH cost has grown).");
  report.addNote("speed_vs_grid = the grid's frame time / the structure's, in the same frame: the camera frames "
                 "the cloud at the start, so every structure gets faster as triangles leave the view; the ratio "
                 "isolates what the stretched logical box costs and what the rebuild wins back.");
  report.addNote("The paper: the frame rate drops as soon as the expansion starts, recovers at the rebuild "
                 "(logical box = new physical box), but not to the starting rate, since the objects are more "
                 "spread out (X_fps_after_over_before > 1, X_fps_after_over_start < 1).");
  return report;
}

const SuiteRegistration kSuite{{30, "fig4-expand",
                                "paper Fig. 4 right: frame rate over time in the expanding triangles scene, rebuilds",
                                runFig4ExpandSuite}};

}  // namespace

}  // namespace hgrid::bench
