// Suite `convergence`: speed against error, so that no speed is shown
// without the accuracy that goes with it.
//
// * A converged reference of the sphereflake and of the triangles scene:
//   kReferenceSpp full passes with Embree (the fastest structure), kept in
//   memory, with its own seed so that its noise is independent of the
//   curves'.
// * Convergence: the viewport's progressive schedule (previews at 1/8, 1/4,
//   1/2, then full passes) on every structure, one row per pass with the
//   wall time since the start of the schedule and the relative MSE of the
//   displayed image against the reference; hgrid also without previews, to
//   show what the previews buy. The structures advance round-robin, pass k of
//   each before pass k+1 of any, so a noisy neighbour slows all alike; the
//   schedule runs several rounds and each elapsed time is the median over
//   them. The curves all use one seed, so a correct structure gives exactly
//   the same image as any other: the suite compares the final images and
//   says how far apart they are.
// * Accuracy beside speed: per structure and scene, Mrays/s of primary rays
//   and the mismatch, tie and ambiguous rates against brute force on camera,
//   random and hard-case rays (the rule of hit_check.h).
#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <sstream>

#include "check/hit_check.h"
#include "check/ray_families.h"
#include "bench/bench_suites.h"
#include "check/ray_batch.h"

namespace hgrid::bench {

namespace {

constexpr int kReferenceSpp = 1024;
constexpr std::uint64_t kCurveSeed = 1;
constexpr std::uint64_t kReferenceSeed = 0x5eedf00d;  // any seed but the curves'
constexpr std::uint64_t kRaySeed = 7;                 // random and hard-case rays of the accuracy table
// The error of the headline's "seconds to 1 % relative MSE" (a relative RMSE
// of 10 %): reached after some 6 samples per pixel on the sphereflake and 11
// on the triangles; a relative RMSE of 1 % would take some 600 and 1000.
constexpr double kHeadlineRelativeMse = 1e-2;

struct Sizes {
  int side = 0;            // convergence images and reference: side x side
  int sphereflakeSpp = 0;  // full passes of each convergence schedule, per scene
  int trianglesSpp = 0;
  int rounds = 0;          // schedules timed per structure; elapsed times are their median
  int mraysSide = 0;       // camera rays of the Mrays/s figure: side x side
  std::size_t randomRays = 0;  // random rays of the accuracy check
  int accuracySide = 0;    // camera rays of the accuracy check: side x side
};

// What fits the budgets with the grids' time per sample on the sphereflake
// (about 0.07 CPU-seconds per 64 x 64 sample, ten times Embree's): full,
// 128 x 128 and 32 samples (a 256 x 256 reference alone would take some four
// minutes of both cores); quick, 48 x 48, 10 samples (16 on the cheaper
// triangles, whose noise is larger) and two timed rounds, to stay under a
// minute on a busy machine.
Sizes sizesFor(const BenchContext& context) {
  if (context.quick)
    return {.side = 48, .sphereflakeSpp = 10, .trianglesSpp = 16, .rounds = 2, .mraysSide = 128,
            .randomRays = 10000, .accuracySide = 64};
  return {.side = 128, .sphereflakeSpp = 32, .trianglesSpp = 32, .rounds = 3, .mraysSide = 256,
          .randomRays = 100000, .accuracySide = 128};
}

// Relative MSE: the mean over pixels and channels of (x - ref)^2 / (ref^2 + eps).
// Dividing by the reference's square weighs an error by the brightness it
// sits on, as the eye does, so the dim shadows of the sphereflake count as
// much as its highlights, which a plain MSE would let dominate; eps = 1e-2
// keeps black pixels (the unlit background, umbrae) from dividing by zero
// while counting their errors against a brightness of 0.1. Its square root
// is the relative RMSE.
constexpr double kRelativeMseEpsilon = 1e-2;

double relativeMse(const Image& image, const Image& reference) {
  double sum = 0.0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = image.pixels[i][c], r = reference.pixels[i][c];
      sum += (x - r) * (x - r) / (r * r + kRelativeMseEpsilon);
    }
  return image.pixels.empty() ? 0.0 : sum / (3.0 * double(image.pixels.size()));
}

struct ImageDifference {
  double maxAbs = 0.0;        // largest channel difference
  std::size_t pixels = 0;     // pixels that differ in any channel
};

ImageDifference compareImages(const Image& a, const Image& b) {
  ImageDifference d;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const glm::vec3 diff = glm::abs(a.pixels[i] - b.pixels[i]);
    const double largest = std::max({diff.x, diff.y, diff.z});
    d.maxAbs = std::max(d.maxAbs, largest);
    d.pixels += largest > 0.0;
  }
  return d;
}

std::string passKind(const PassResult& pass) {
  return pass.kind == PassResult::Kind::Preview ? "preview " + std::to_string(pass.blockSize) : "full";
}

const char* scheduleName(bool previews) { return previews ? "previews" : "no previews"; }

// One progressive schedule: a structure, with or without previews.
struct Track {
  AccelKind kind;
  bool previews;
  std::unique_ptr<ProgressiveRenderer> renderer;
  std::vector<std::string> passKinds;          // per pass
  std::vector<int> spp;                        // per pass: full samples after it
  std::vector<double> relMse;                  // per pass: of the displayed image
  std::vector<std::vector<double>> elapsed;    // per round, per pass: seconds since the schedule began
  Image finalImage;
};

// Every track's schedule `rounds` times, round-robin by pass. Only the
// passes are timed; the error of the displayed image is measured in the
// first round (the images are the same in every round).
void runSchedules(std::vector<Track>& tracks, int rounds, const Image& reference) {
  for (int round = 0; round < rounds; ++round) {
    for (Track& track : tracks) {
      track.renderer->restart();
      track.elapsed.emplace_back();
    }
    for (bool running = true; running;) {
      running = false;
      for (Track& track : tracks) {
        if (track.renderer->finished()) continue;
        running = true;
        const auto start = std::chrono::steady_clock::now();
        const PassResult pass = track.renderer->renderPass();
        const double seconds = secondsSince(start);
        std::vector<double>& elapsed = track.elapsed.back();
        elapsed.push_back((elapsed.empty() ? 0.0 : elapsed.back()) + seconds);
        if (round > 0) continue;
        track.passKinds.push_back(passKind(pass));
        track.spp.push_back(pass.samplesPerPixel);
        track.relMse.push_back(relativeMse(track.renderer->image(), reference));
      }
    }
    if (round == 0)
      for (Track& track : tracks) track.finalImage = track.renderer->rawImage();
  }
}

double medianElapsed(const Track& track, std::size_t pass) {
  std::vector<double> values;
  for (const std::vector<double>& round : track.elapsed) values.push_back(round[pass]);
  return median(values);
}

std::string formatted(double value, int precision = 3) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

double rate(std::uint64_t count, std::uint64_t rays) { return rays ? double(count) / double(rays) : 0.0; }

struct SceneCase {
  std::string label;
  std::string spec;
  int curveSpp = 0;
};

struct Totals {
  std::uint64_t rays = 0, mismatches = 0;
};

BenchReport runConvergenceSuite(const BenchContext& context) {
  BenchReport report("convergence");
  const Sizes sizes = sizesFor(context);
  const std::vector<AccelKind>& kinds = comparedAccelKinds();  // Embree last
  const int threads = resolveThreads(0);  // every core
  std::map<AccelKind, Totals> totals;

  for (const SceneCase& sceneCase : {SceneCase{"sphereflake", "builtin:sphereflake", sizes.sphereflakeSpp},
                                     SceneCase{"triangles", "builtin:triangles", sizes.trianglesSpp}}) {
    const int curveSpp = sceneCase.curveSpp;
    const LoadedScene scene = loadBenchScene(sceneCase.spec);
    std::vector<std::unique_ptr<Accelerator>> accels;
    std::vector<double> buildSeconds;
    for (AccelKind kind : kinds) {
      const auto start = std::chrono::steady_clock::now();
      accels.push_back(buildAccel(kind, scene.geometry()));
      buildSeconds.push_back(secondsSince(start));
    }
    const Accelerator& embree = *accels.back();

    // The converged reference.
    RenderOptions referenceOptions = frameOptions(sizes.side, sizes.side, kReferenceSpp);
    referenceOptions.seed = kReferenceSeed;
    const auto referenceStart = std::chrono::steady_clock::now();
    const Image reference = render(scene.scene, *scene.view, embree, referenceOptions);
    const double referenceSeconds = secondsSince(referenceStart);
    context.log << "  " << sceneCase.label << ": reference " << sizes.side << "x" << sizes.side << " at "
                << kReferenceSpp << " spp with embree in " << formatted(referenceSeconds) << " s\n";
    report.addRow({{"table", "reference"},
                   {"scene", sceneCase.label},
                   {"accel", "embree"},
                   {"kind", "reference"},
                   {"spp", kReferenceSpp},
                   {"elapsed_s", referenceSeconds}});

    // Convergence: every structure with previews, hgrid also without.
    std::vector<Track> tracks;
    for (std::size_t k = 0; k < kinds.size(); ++k)
      for (bool previews : {true, false}) {
        if (!previews && kinds[k] != AccelKind::HierarchicalGrid) continue;
        RenderOptions options = frameOptions(sizes.side, sizes.side, curveSpp);
        options.previews = previews;
        options.seed = kCurveSeed;
        tracks.push_back({kinds[k], previews,
                          std::make_unique<ProgressiveRenderer>(scene.scene, *scene.view, *accels[k], options)});
      }
    const auto schedulesStart = std::chrono::steady_clock::now();
    runSchedules(tracks, sizes.rounds, reference);
    context.log << "  " << sceneCase.label << ": " << tracks.size() << " schedules of " << curveSpp
                << " spp, " << sizes.rounds << " rounds, in " << formatted(secondsSince(schedulesStart)) << " s\n";

    std::string thresholdTimes;
    for (const Track& track : tracks) {
      std::optional<double> toThreshold;
      for (std::size_t p = 0; p < track.relMse.size(); ++p) {
        const double elapsed = medianElapsed(track, p);
        report.addRow({{"table", "convergence"},
                       {"scene", sceneCase.label},
                       {"accel", accelName(track.kind)},
                       {"schedule", scheduleName(track.previews)},
                       {"pass", p + 1},
                       {"kind", track.passKinds[p]},
                       {"spp", track.spp[p]},
                       {"elapsed_s", elapsed},
                       {"rel_mse", track.relMse[p]}});
        if (!toThreshold && track.relMse[p] < kHeadlineRelativeMse) toThreshold = elapsed;
      }
      const std::string name(accelName(track.kind));
      thresholdTimes += (thresholdTimes.empty() ? "" : ", ") + name + " (" + scheduleName(track.previews) + ") " +
                        (toThreshold ? formatted(*toThreshold) + " s"
                                     : "not reached in " + std::to_string(curveSpp) + " spp");
      if (toThreshold && track.previews &&
          (track.kind == AccelKind::HierarchicalGrid || track.kind == AccelKind::Embree))
        report.setHeadline(name + "_seconds_to_1pct_rel_mse_" + sceneCase.label, *toThreshold);
    }
    report.addNote(sceneCase.label + ": seconds to rel_mse < " + formatted(kHeadlineRelativeMse) + ": " +
                   thresholdTimes);

    // The same image from every structure: same seed, same samples, so any
    // difference is a ray answered differently.
    const Track& embreeTrack = *std::find_if(tracks.begin(), tracks.end(), [](const Track& t) {
      return t.kind == AccelKind::Embree;
    });
    const Track& bvhTrack = *std::find_if(tracks.begin(), tracks.end(), [](const Track& t) {
      return t.kind == AccelKind::Bvh;
    });
    std::string differences;
    for (const Track& track : tracks) {
      if (!track.previews) continue;
      const ImageDifference vsEmbree = compareImages(track.finalImage, embreeTrack.finalImage);
      const ImageDifference vsBvh = compareImages(track.finalImage, bvhTrack.finalImage);
      report.addRow({{"table", "image_check"},
                     {"scene", sceneCase.label},
                     {"accel", accelName(track.kind)},
                     {"kind", "image_check"},
                     {"spp", curveSpp},
                     {"max_abs_diff_vs_embree", vsEmbree.maxAbs},
                     {"pixels_differing_vs_embree", vsEmbree.pixels},
                     {"max_abs_diff_vs_bvh", vsBvh.maxAbs},
                     {"pixels_differing_vs_bvh", vsBvh.pixels},
                     {"rel_mse_vs_embree", relativeMse(track.finalImage, embreeTrack.finalImage)},
                     {"rel_mse", relativeMse(track.finalImage, reference)}});
      differences += std::string(differences.empty() ? "" : "; ") + std::string(accelName(track.kind)) + " " +
                     formatted(vsEmbree.maxAbs) + " (" + std::to_string(vsEmbree.pixels) + " px, rel MSE " +
                     formatted(relativeMse(track.finalImage, embreeTrack.finalImage)) + ") / " +
                     formatted(vsBvh.maxAbs) + " (" + std::to_string(vsBvh.pixels) + " px)";
    }
    const std::string differenceNote = sceneCase.label + ": max pixel difference of each structure's " +
                                       std::to_string(curveSpp) + "-spp image against embree's / bvh's (same seed, " +
                                       std::to_string(sizes.side * sizes.side) + " pixels): " + differences;
    context.log << "  " << differenceNote << "\n";
    report.addNote(differenceNote);

    // Accuracy beside speed: brute force answers once, every structure
    // against them.
    const Camera& camera = scene.scene.camera;
    std::vector<Ray> rays = cameraRays(camera, sizes.accuracySide, sizes.accuracySide);
    const std::vector<Ray> random = randomRays(scene.geometry().sceneBounds(), sizes.randomRays, kRaySeed);
    const std::vector<Ray> hard = hardCaseRays(scene.geometry(), kRaySeed);
    rays.insert(rays.end(), random.begin(), random.end());
    rays.insert(rays.end(), hard.begin(), hard.end());
    const auto bruteStart = std::chrono::steady_clock::now();
    const std::unique_ptr<Accelerator> brute = buildAccel(AccelKind::Brute, scene.geometry());
    const std::vector<Answer> answers = closestHits(*brute, rays);
    context.log << "  " << sceneCase.label << ": " << rays.size() << " rays (" << hard.size()
                << " hard cases) by brute force in " << formatted(secondsSince(bruteStart)) << " s\n";

    const std::vector<Ray> primary = cameraRays(camera, sizes.mraysSide, sizes.mraysSide);
    std::vector<std::function<void()>> jobs;
    for (const auto& accel : accels) jobs.push_back([&, a = accel.get()] { traceClosest(*a, primary, threads); });
    const std::vector<Timing> timings = timeInterleaved(jobs, context.repeats());

    for (std::size_t k = 0; k < kinds.size(); ++k) {
      const CheckReport check = checkAgainstAnswers(scene.geometry(), answers, *accels[k], rays, toleranceBetween(AccelKind::Brute, kinds[k]));
      const double mrays = mraysPerSecond(primary.size(), timings[k].median());
      const std::string name(accelName(kinds[k]));
      report.addRow({{"table", "accuracy"},
                     {"scene", sceneCase.label},
                     {"accel", name},
                     {"kind", "accuracy"},
                     {"threads", threads},
                     {"primary_rays", primary.size()},
                     {"median_s", timings[k].median()},
                     {"mrays_per_s", mrays},
                     {"build_s", buildSeconds[k]},
                     {"checked_rays", check.rays},
                     {"mismatches", check.mismatches},
                     {"ties", check.ties},
                     {"ambiguous", check.ambiguous},
                     {"occlusion_mismatches", check.occlusionMismatches},
                     {"mismatch_rate", rate(check.mismatches, check.rays)},
                     {"mismatches_per_million", 1e6 * rate(check.mismatches, check.rays)},
                     {"tie_rate", rate(check.ties, check.rays)},
                     {"ambiguous_rate", rate(check.ambiguous, check.rays)}});
      totals[kinds[k]].rays += check.rays;
      totals[kinds[k]].mismatches += check.mismatches + check.occlusionMismatches;
      for (const std::string& example : check.examples)
        report.addNote(sceneCase.label + ", " + name + " mismatch: " + example);
      if (kinds[k] == AccelKind::HierarchicalGrid || kinds[k] == AccelKind::Embree)
        report.setHeadline(name + "_mrays_" + sceneCase.label, mrays);
    }
  }
  for (AccelKind kind : kinds)
    report.setHeadline(std::string(accelName(kind)) + "_mismatch_rate",
                       rate(totals[kind].mismatches, totals[kind].rays));

  report.addPlot({.file = "convergence.png",
                  .title = "Relative MSE against a " + std::to_string(kReferenceSpp) +
                           "-spp reference, progressive schedule with previews, " + std::to_string(sizes.side) +
                           "x" + std::to_string(sizes.side),
                  .x = "elapsed_s",
                  .y = "rel_mse",
                  .xLabel = "wall time (s, median of rounds)",
                  .yLabel = "relative MSE",
                  .series = {"accel"},
                  .panel = "scene",
                  .where = {{"table", "convergence"}, {"schedule", "previews"}},
                  .logX = true,
                  .logY = true});
  report.addPlot({.file = "convergence-previews.png",
                  .title = "hgrid: previews (1/8, 1/4, 1/2) first or full passes only",
                  .x = "elapsed_s",
                  .y = "rel_mse",
                  .xLabel = "wall time (s, median of rounds)",
                  .yLabel = "relative MSE",
                  .series = {"schedule"},
                  .panel = "scene",
                  .where = {{"table", "convergence"}, {"accel", "hgrid"}},
                  .logX = true,
                  .logY = true});
  report.addPlot({.file = "convergence-accuracy.png",
                  .title = "Primary-ray Mrays/s against the mismatch rate with brute force",
                  .x = "mismatches_per_million",
                  .y = "mrays_per_s",
                  .xLabel = "closest-hit mismatches with brute force per million rays",
                  .yLabel = "primary Mrays/s",
                  .series = {"accel"},
                  .panel = "scene",
                  .where = {{"table", "accuracy"}},
                  .logY = true,
                  .kind = "scatter"});
  report.addNote("rel_mse = mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01); *_seconds_to_1pct_rel_mse_* "
                 "is the median elapsed_s of the first pass with rel_mse < 0.01. The reference is Embree's " + std::to_string(kReferenceSpp) +
                 "-spp render with its own seed, so its noise (about rel_mse at 1 spp / " +
                 std::to_string(kReferenceSpp) + ") is a floor of every curve");
  report.addNote("elapsed_s: wall time of the passes only (not the structure's build, not the error measurement), "
                 "the median over " + std::to_string(sizes.rounds) + " rounds run round-robin with the other "
                 "structures; sizes: " + std::to_string(sizes.side) + "x" + std::to_string(sizes.side) + ", " +
                 std::to_string(sizes.sphereflakeSpp) + " spp per schedule on the sphereflake, " +
                 std::to_string(sizes.trianglesSpp) + " on the triangles");
  report.addNote("accuracy: camera rays (" + std::to_string(sizes.accuracySide) + "x" +
                 std::to_string(sizes.accuracySide) + "), " + std::to_string(sizes.randomRays) +
                 " random rays and the hard cases against brute force; tolerance kBruteTolerance for ours, "
                 "kEmbreeTolerance for embree; *_mismatch_rate counts closest-hit and occlusion mismatches over "
                 "both scenes; Mrays/s of " + std::to_string(sizes.mraysSide) + "x" +
                 std::to_string(sizes.mraysSide) + " primary rays on " + std::to_string(threads) + " threads");
  return report;
}

const SuiteRegistration kSuite{
    {90, "convergence", "speed against error: relative MSE vs time per structure, Mrays/s beside mismatch rate",
     runConvergenceSuite}};

}  // namespace

}  // namespace hgrid::bench
