// Suite `embree`: throughput of every structure beside Embree, on the same
// rays in the same run: Mrays/s of primary rays (one per pixel centre) and of
// shadow rays (from the primary hits to every point light), with 1 and 2
// threads, on the sphereflake, the triangles scene, the Stanford bunny and
// the Utah teapot (the meshes as one triangle object per triangle, which is
// what the grids index). Embree runs as the viewport uses it (`embree`: a
// ROBUST | DYNAMIC scene at LOW quality, rtcIntersect1 per ray) and at its
// best for a static frame: DYNAMIC dropped, MEDIUM or HIGH quality, each
// traced with single rays and with coherent ray streams (the configurations
// are AccelSettings of the one adapter, embree_accel.h). speed_vs_embree is
// against the viewport's configuration, as before; speed_vs_embree_best
// against the fastest Embree configuration of the scene, rays and threads,
// which every row names.
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "accel/embree/embree_accel.h"
#include "bench/bench_suites.h"
#include "check/ray_batch.h"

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

// Every compared structure at its defaults (the viewport's `embree` last of
// them), then Embree's other tracing configurations.
std::vector<AccelVariant> tracedVariants() {
  std::vector<AccelVariant> variants;
  for (AccelKind kind : comparedAccelKinds()) variants.push_back({std::string(accelName(kind)), kind, {}});
  std::vector<AccelSettings> embree{{.embreeRays = EmbreeRays::Stream}};
  for (EmbreeBuild build : {EmbreeBuild::StaticMedium, EmbreeBuild::StaticHigh})
    for (EmbreeRays rays : {EmbreeRays::Single, EmbreeRays::Stream})
      embree.push_back({.embreeBuild = build, .embreeRays = rays});
  for (const AccelSettings& settings : embree)
    variants.push_back({embreeConfigLabel(settings), AccelKind::Embree, settings});
  return variants;
}

std::size_t viewportEmbree(const std::vector<AccelVariant>& variants) {
  for (std::size_t k = 0; k < variants.size(); ++k)
    if (variants[k].kind == AccelKind::Embree && variants[k].settings == AccelSettings{}) return k;
  throw std::logic_error("the embree suite lost the viewport's Embree configuration");
}

BenchReport runEmbreeSuite(const BenchContext& context) {
  BenchReport report("embree");
  const int side = context.quick ? 256 : 512;
  const std::vector<AccelVariant> variants = tracedVariants();
  const std::size_t reference = viewportEmbree(variants);
  for (const SceneCase& sceneCase : sceneCases(context)) {
    const LoadedScene scene = loadBenchScene(sceneCase.spec);
    std::vector<std::unique_ptr<Accelerator>> accels;
    for (const AccelVariant& v : variants) accels.push_back(buildAccel(v.kind, scene.geometry(), v.settings));
    const RayBatch batch =
        makeRayBatch(scene.scene, *scene.view, *accels[reference], scene.scene.camera, side, side);
    context.log << "  " << sceneCase.label << ": " << batch.primary.size() << " primary, " << batch.shadow.size()
                << " shadow rays\n";

    for (int threads : {1, 2})
      for (bool shadow : {false, true}) {
        const std::vector<Ray>& rays = shadow ? batch.shadow : batch.primary;
        std::vector<std::function<void()>> jobs;
        // Both sets are in tile order: coherent (ray_batch.h).
        for (const auto& accel : accels)
          jobs.push_back([&, a = accel.get()] {
            shadow ? traceOccluded(*a, rays, threads, RayCoherence::Coherent)
                   : traceClosest(*a, rays, threads, RayCoherence::Coherent);
          });
        const std::vector<Timing> timings = timeInterleaved(jobs, context.repeats());
        const double embreeSeconds = timings[reference].median();
        std::size_t best = reference;
        for (std::size_t k = 0; k < variants.size(); ++k)
          if (variants[k].kind == AccelKind::Embree && timings[k].median() < timings[best].median()) best = k;
        const double bestSeconds = timings[best].median();
        for (std::size_t k = 0; k < variants.size(); ++k) {
          const double seconds = timings[k].median();
          Json row{{"scene", sceneCase.label},
                   {"rays", kindName(shadow)},
                   {"threads", threads},
                   {"accel", variants[k].label},
                   {"ray_count", rays.size()},
                   {"median_s", seconds},
                   {"mrays_per_s", mraysPerSecond(rays.size(), seconds)},
                   {"speed_vs_embree", embreeSeconds / seconds},
                   {"speed_vs_embree_best", bestSeconds / seconds},
                   {"embree_best", variants[best].label}};
          // Why a structure is as fast as it is: its work per primary ray.
          if (!shadow && threads == 1) addTraversalCounts(row, *accels[k], rays);
          report.addRow(std::move(row));
          if (variants[k].kind == AccelKind::HierarchicalGrid && threads == 2) {
            const std::string suffix = std::string(kindName(shadow)) + "_" + sceneCase.label;
            report.setHeadline("hgrid_vs_embree_" + suffix, embreeSeconds / seconds);
            report.setHeadline("hgrid_vs_embree_best_" + suffix, bestSeconds / seconds);
          }
        }
        if (threads == 2) {
          std::ostringstream note;
          note << "best Embree for " << kindName(shadow) << " rays on " << sceneCase.label
               << " (2 threads): " << variants[best].label << ", " << std::setprecision(3)
               << embreeSeconds / bestSeconds << "x the viewport's embree";
          report.addNote(note.str());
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
  report.addNote("speed_vs_embree = the viewport's Embree (embree: ROBUST | DYNAMIC, LOW quality, rtcIntersect1 "
                 "per ray) median time / the structure's median time on the same rays");
  report.addNote("speed_vs_embree_best = the fastest Embree configuration's median time (named in embree_best) / "
                 "the structure's, for the same scene, rays and threads");
  report.addNote("embree-BUILD-RAYS: BUILD dynamic (as embree), static-medium or static-high (no DYNAMIC flag, "
                 "that build quality); RAYS single (rtcIntersect1 / rtcOccluded1) or stream (rtcIntersect1M / "
                 "rtcOccluded1M, batches of 256 rays flagged RTC_INTERSECT_CONTEXT_FLAG_COHERENT); all ROBUST");
  return report;
}

const SuiteRegistration kSuite{
    {80, "embree",
     "Mrays/s of primary and shadow rays, every structure and Embree's static builds and ray streams, 1 and 2 threads",
     runEmbreeSuite}};

}  // namespace

}  // namespace hgrid::bench
