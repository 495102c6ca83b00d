// Suite `embree`: throughput of every structure beside Embree's
// rtcIntersect1 / rtcOccluded1, on the same rays in the same run: Mrays/s of
// primary rays (one per pixel centre) and of shadow rays (from the primary
// hits to every point light), with 1 and 2 threads, on the sphereflake, the
// triangles scene, the Stanford bunny and the Utah teapot (the meshes as one
// triangle object per triangle, which is what the grids index).
#include <utility>

#include "bench/bench_suites.h"
#include "render/ray_batch.h"

namespace hgrid::bench {

namespace {

struct SceneCase {
  std::string label;
  std::string spec;
};

std::vector<SceneCase> sceneCases(const BenchContext& context) {
  std::vector<SceneCase> cases{{"sphereflake", "builtin:sphereflake"}, {"triangles", "builtin:triangles"}};
  for (const auto& [label, file] : {std::pair{"bunny", "stanford-bunny.obj"}, std::pair{"teapot", "teapot.obj"}})
    if (const auto path = context.dataFile(file)) cases.push_back({label, path->string()});
  return cases;
}

const char* kindName(bool shadow) { return shadow ? "shadow" : "primary"; }

BenchReport runEmbreeSuite(const BenchContext& context) {
  BenchReport report("embree");
  const int side = context.quick ? 256 : 512;
  const std::vector<AccelKind>& kinds = comparedAccelKinds();  // Embree last
  for (const SceneCase& sceneCase : sceneCases(context)) {
    const LoadedScene scene = loadBenchScene(sceneCase.spec);
    std::vector<std::unique_ptr<Accelerator>> accels;
    for (AccelKind kind : kinds) accels.push_back(buildAccel(kind, scene.geometry()));
    const RayBatch batch = makeRayBatch(scene.scene, *scene.view, *accels.back(), scene.scene.camera, side, side);
    context.log << "  " << sceneCase.label << ": " << batch.primary.size() << " primary, " << batch.shadow.size()
                << " shadow rays\n";

    for (int threads : {1, 2})
      for (bool shadow : {false, true}) {
        const std::vector<Ray>& rays = shadow ? batch.shadow : batch.primary;
        std::vector<std::function<void()>> jobs;
        for (const auto& accel : accels)
          jobs.push_back([&, a = accel.get()] {
            shadow ? traceOccluded(*a, rays, threads) : traceClosest(*a, rays, threads);
          });
        const std::vector<Timing> timings = timeInterleaved(jobs, context.repeats());
        const double embreeSeconds = timings.back().median();
        for (std::size_t k = 0; k < kinds.size(); ++k) {
          const double seconds = timings[k].median();
          Json row{{"scene", sceneCase.label},
                   {"rays", kindName(shadow)},
                   {"threads", threads},
                   {"accel", accelName(kinds[k])},
                   {"ray_count", rays.size()},
                   {"median_s", seconds},
                   {"mrays_per_s", mraysPerSecond(rays.size(), seconds)},
                   {"speed_vs_embree", embreeSeconds / seconds}};
          // Why a structure is as fast as it is: its work per primary ray.
          if (!shadow && threads == 1) addTraversalCounts(row, *accels[k], rays);
          report.addRow(std::move(row));
          if (kinds[k] == AccelKind::HierarchicalGrid && threads == 2)
            report.setHeadline("hgrid_vs_embree_" + std::string(kindName(shadow)) + "_" + sceneCase.label,
                               embreeSeconds / seconds);
        }
      }
  }
  for (const char* rays : {"primary", "shadow"})
    report.addPlot({.file = std::string("embree-") + rays + ".png",
                    .title = std::string("Mrays/s of ") + rays + " rays, same rays for every structure",
                    .x = "accel",
                    .y = "mrays_per_s",
                    .xLabel = "structure",
                    .yLabel = "Mrays/s",
                    .series = {"threads"},
                    .panel = "scene",
                    .where = {{"rays", rays}},
                    .kind = "bar"});
  report.addNote("speed_vs_embree = Embree's median time / the structure's median time on the same rays");
  return report;
}

const SuiteRegistration kSuite{
    {80, "embree", "Mrays/s of primary and shadow rays, every structure, 1 and 2 threads", runEmbreeSuite}};

}  // namespace

}  // namespace hgrid::bench
