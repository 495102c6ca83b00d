// Suite `update-vs-rebuild`: the paper's comparison of updating the moved
// objects against rebuilding the structure from scratch (Reinhard, Smits,
// Hansen, EGWR 2000, section 5: "200 out of 201 objects" of the triangles
// scene, a factor of two; 81 spheres of the sphereflake, two; 9 spheres, ten).
// The cases:
//  * triangles200: builtin:triangles, the 200 small triangles move, the
//    ground plane stays (200 of 201 objects);
//  * spheres81 / spheres9: builtin:sphereflake (level 4, 7,381 spheres and
//    the two floor triangles), the 81 spheres of level 2 (radius 1/18, the
//    grandchildren of the root) or the 9 spheres of level 1 (radius 1/6, its
//    children) move. The paper does not say which spheres; these are the only
//    levels with 81 and 9 spheres.
// One frame of the update path: geometry.set + update for each moved object,
// then commit. One frame of the rebuild path: the same geometry.set calls,
// then build() over the whole scene and commit (which for the grids frees and
// reallocates every cell list, the cost the paper blames). Each moved object
// steps its own bounding-box diagonal along +x and back on alternate frames,
// so it changes cells as an animated object does, and the scene does not
// drift (an even number of frames per run). Structures: igrid, hgrid, bvh
// (update = refit at commit), and Embree in its three edit modes: rebuild
// (commit rebuilds the changed geometry's BVH), refit (commit refits the
// triangles; Embree has no refit for points, so spheres are rebuilt) and
// instanced (each object its own scene, commit rebuilds the top level).
#include <cmath>
#include <string>

#include "check/random_edits.h"
#include "bench/bench_suites.h"

namespace hgrid::bench {

namespace {

struct MovingSet {
  std::vector<GeometryId> ids;
  std::vector<Shape> base, moved;  // by position in ids
};

MovingSet movingSet(const SceneGeometry& geometry, const std::vector<GeometryId>& ids) {
  MovingSet set;
  set.ids = ids;
  for (GeometryId id : ids) {
    set.base.push_back(geometry.shape(id));
    set.moved.push_back(translated(geometry.shape(id), {geometry.bounds(id).diagonal(), 0.0f, 0.0f}));
  }
  return set;
}

// The triangles of builtin:triangles but the ground plane (the largest).
std::vector<GeometryId> smallTriangles(const SceneGeometry& geometry) {
  std::vector<GeometryId> ids = geometry.liveIds();
  std::erase(ids, largestObject(geometry));
  return ids;
}

// The sphereflake's spheres of one level (radius 0.5 / 3^level).
std::vector<GeometryId> spheresOfLevel(const SceneGeometry& geometry, int level) {
  const float radius = 0.5f / std::pow(3.0f, float(level));
  std::vector<GeometryId> ids;
  for (GeometryId id : geometry.liveIds())
    if (const auto* s = std::get_if<Sphere>(&geometry.shape(id)); s && std::abs(s->radius - radius) < 1e-3f * radius)
      ids.push_back(id);
  return ids;
}

// `frames` frames of the moving set, on alternate frames moved and back;
// each frame ends with an update and commit, or with a rebuild.
void animate(SceneGeometry& geometry, Accelerator& accel, const MovingSet& set, bool rebuild, int frames) {
  for (int f = 0; f < frames; ++f) {
    const std::vector<Shape>& shapes = (f & 1) ? set.base : set.moved;
    for (std::size_t i = 0; i < set.ids.size(); ++i) {
      geometry.set(set.ids[i], shapes[i]);
      if (!rebuild) accel.update(set.ids[i]);
    }
    if (rebuild) accel.build(geometry);
    accel.commit();
  }
}

struct Case {
  std::string name;
  std::string scene;
  std::vector<GeometryId> (*pick)(const SceneGeometry&);
};

BenchReport runUpdateVsRebuildSuite(const BenchContext& context) {
  BenchReport report("update-vs-rebuild");
  const double target = context.quick ? 0.02 : 0.06;  // seconds per timed run
  const std::vector<Case> cases{
      {"triangles200", "builtin:triangles", smallTriangles},
      {"spheres81", "builtin:sphereflake", [](const SceneGeometry& g) { return spheresOfLevel(g, 2); }},
      {"spheres9", "builtin:sphereflake", [](const SceneGeometry& g) { return spheresOfLevel(g, 1); }},
  };
  for (const Case& c : cases) {
    LoadedScene scene = loadBenchScene(c.scene);
    SceneGeometry& geometry = scene.geometry();
    const MovingSet set = movingSet(geometry, c.pick(geometry));
    const std::vector<AccelVariant> vs =
        withEmbreeModes({AccelKind::InteractiveGrid, AccelKind::HierarchicalGrid, AccelKind::Bvh});

    // Jobs 2v (update) and 2v+1 (rebuild) of variant v, all interleaved.
    std::vector<std::unique_ptr<Accelerator>> accels;
    std::vector<int> frames;
    std::vector<std::function<void()>> jobs;
    for (const AccelVariant& v : vs) {
      accels.push_back(buildAccel(v.kind, geometry, v.settings));
      Accelerator* accel = accels.back().get();
      for (bool rebuild : {false, true}) {
        // An even number of frames: the moved objects end where they began.
        frames.push_back(
            calibrateCount([&, accel, rebuild](int n) { animate(geometry, *accel, set, rebuild, n); }, target, 2));
        jobs.push_back([&, accel, rebuild, n = frames.back()] { animate(geometry, *accel, set, rebuild, n); });
      }
    }
    const std::vector<Timing> timings = timeInterleaved(jobs, context.repeats());

    for (std::size_t v = 0; v < vs.size(); ++v) {
      const double updateMs = 1e3 * timings[2 * v].median() / frames[2 * v];
      const double rebuildMs = 1e3 * timings[2 * v + 1].median() / frames[2 * v + 1];
      // The update path alone once more, for its automatic-rebuild count.
      accels[v]->build(geometry);
      accels[v]->commit();
      animate(geometry, *accels[v], set, false, frames[2 * v]);
      const AccelStats stats = accels[v]->stats();
      for (bool rebuild : {false, true})
        report.addRow({{"case", c.name},
                       {"accel", vs[v].label},
                       {"op", rebuild ? "rebuild" : "update"},
                       {"objects", geometry.liveCount()},
                       {"moved", set.ids.size()},
                       {"frames_per_run", frames[2 * v + (rebuild ? 1 : 0)]},
                       {"ms_per_frame", rebuild ? rebuildMs : updateMs},
                       {"us_per_moved_object", 1e3 * (rebuild ? rebuildMs : updateMs) / double(set.ids.size())},
                       {"rebuild_over_update", rebuildMs / updateMs},
                       {"update_path_rebuilds", stats.rebuilds},
                       {"memory_bytes", stats.memoryBytes}});
      report.setHeadline(headlineName(vs[v].label) + "_rebuild_over_update_" + c.name, rebuildMs / updateMs);
      context.log << "  " << c.name << " " << vs[v].label << ": update " << updateMs << " ms, rebuild " << rebuildMs
                  << " ms\n";
    }
  }
  report.addPlot({.file = "update-vs-rebuild.png",
                  .title = "Rebuild time / update time of the moved objects (paper: 2, 2, 10)",
                  .x = "case",
                  .y = "rebuild_over_update",
                  .xLabel = "moving objects",
                  .yLabel = "rebuild / update",
                  .series = {"accel"},
                  .where = {{"op", "update"}},
                  .logY = true,
                  .kind = "bar"});
  report.addPlot({.file = "update-vs-rebuild-ms.png",
                  .title = "Time per frame: update the moved objects, or rebuild",
                  .x = "accel",
                  .y = "ms_per_frame",
                  .xLabel = "structure",
                  .yLabel = "ms per frame",
                  .series = {"op"},
                  .panel = "case",
                  .logY = true,
                  .kind = "bar"});
  report.addNote("update frame = geometry.set + update per moved object, then commit; rebuild frame = the same "
                 "geometry.set calls, then build() + commit; each moved object steps its diagonal along +x and back");
  report.addNote("spheres81 = the sphereflake's level-2 spheres (radius 1/18), spheres9 = its level-1 spheres "
                 "(radius 1/6); sphereflake level 4, 7,383 objects");
  report.addNote("update_path_rebuilds = automatic rebuilds during the update path (BVH: SAH-triggered)");
  return report;
}

const SuiteRegistration kSuite{{40, "update-vs-rebuild",
                                "time to update k of N objects vs rebuilding: 200 of 201 triangles, 81 and 9 spheres",
                                runUpdateVsRebuildSuite}};

}  // namespace

}  // namespace hgrid::bench
