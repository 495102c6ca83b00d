#include "check_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include <tbb/global_control.h>

#include "accel/accelerator.h"
#include "check/hit_check.h"
#include "check/random_edits.h"
#include "check/ray_families.h"
#include "check/timing.h"
#include "base/check.h"
#include "cli_args.h"
#include "geometry/input_check.h"
#include "rays_file.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_checks.h"
#include "scene/scene_shapes.h"
#include "scene_loader.h"

namespace hgrid::cli {

namespace {

constexpr int kCameraRaysPerAxis = 256;  // camera rays: a 256 x 256 image
constexpr std::uint64_t kDefaultRandomRays = 100000;

constexpr OptionSpec kOptions[] = {
    {"--accel", "A[,B..]|all", "structures to check (default all: every one but brute and the oracle)"},
    {"--oracle", "brute|embree", "the reference answers (default brute)"},
    {"--rays", "N", "random rays (default 100000), besides camera and hard-case rays"},
    {"--seed", "S", "seed of the random rays, hard cases and edits (default 1)"},
    {"--edits", "K", "random add/move/scale/delete edits before tracing (default 0)"},
    {"--rays-file", "F", "fire only the rays of F: 'ox oy oz dx dy dz [tmin tmax]' a line"},
    {"--dump-hits", "F", "write 'hit T' or 'miss' per ray of the first structure checked"},
    {"--resolution", "R", "grid cells along the longest axis (default automatic)"},
    {"--branching", "2|4", "hierarchical grid children per axis (default 2)"},
    {"--bricks", "on|off", "hierarchical grid: the leaf level's objects in small BVHs (default: the viewport's)"},
    {"--threads", "N", "worker threads (default all cores)"},
    {"--batches", "single|incoherent|coherent",
     "how the structures answer: one call per ray (default), or batch calls with that hint"},
    {"--as-instance", "", "load a mesh file as one mesh instance, not one object per triangle"},
    {"--help", "", "this text"},
};

struct CheckOptions {
  std::string scene;
  std::vector<AccelKind> accels;
  AccelKind oracle = AccelKind::Brute;
  std::uint64_t randomRays = kDefaultRandomRays;
  std::uint64_t seed = 1;
  std::uint64_t edits = 0;
  std::optional<std::string> raysFile, dumpHits;
  AccelSettings settings;
  std::optional<std::uint64_t> threads;
  bool asInstance = false;
  std::optional<RayCoherence> batches;  // nullopt: single-ray calls
};

AccelKind parseKind(const std::string& name, std::string_view option) {
  if (const auto kind = parseAccelKind(name)) return *kind;
  std::string known;
  for (AccelKind k : allAccelKinds()) known.append(accelName(k)).append(", ");
  throw InputError(std::string(option) + ": unknown structure '" + name + "' (known: " + known + "all)");
}

// "all" is every acceleration structure but the oracle. Brute force is not
// one (it is the other oracle) and on a 69k-object mesh it would take longer
// than all the rest together, so it is checked only when named. A list is
// taken as given, once each.
std::vector<AccelKind> parseAccelList(const std::string& text, AccelKind oracle) {
  std::vector<AccelKind> kinds;
  if (text == "all") {
    for (AccelKind k : comparedAccelKinds())
      if (k != oracle) kinds.push_back(k);
    return kinds;
  }
  for (const std::string& name : splitList(text)) {
    const AccelKind k = parseKind(name, "--accel");
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  }
  if (kinds.empty()) throw InputError("--accel: no structure named");
  return kinds;
}

CheckOptions parseCheckOptions(const ParsedArgs& args) {
  if (args.positional.size() != 1)
    throw InputError("expected one SCENE, got " + std::to_string(args.positional.size()) + " arguments");
  CheckOptions o;
  o.scene = args.positional.front();
  o.oracle = parseKind(args.valueOr("--oracle", "brute"), "--oracle");
  if (o.oracle != AccelKind::Brute && o.oracle != AccelKind::Embree)
    throw InputError("--oracle: must be brute or embree, got " + std::string(accelName(o.oracle)));
  o.accels = parseAccelList(args.valueOr("--accel", "all"), o.oracle);
  if (args.has("--rays") && args.has("--rays-file"))
    throw InputError("--rays and --rays-file exclude each other: a rays file gives all the rays");
  o.randomRays = args.unsignedOr("--rays", kDefaultRandomRays, 0, 1'000'000'000);
  o.seed = args.unsignedOr("--seed", 1);
  o.edits = args.unsignedOr("--edits", 0, 0, 100'000'000);
  o.raysFile = args.value("--rays-file");
  o.dumpHits = args.value("--dump-hits");
  o.settings.resolution = int(args.unsignedOr("--resolution", 0, 1, kMaxAccelResolution));
  o.settings.branching = int(args.unsignedOr("--branching", 2, 2, 4));
  if (!isValidBranching(o.settings.branching)) throw InputError("--branching: must be 2 or 4, got 3");
  if (const auto bricks = args.value("--bricks")) {
    if (*bricks != "on" && *bricks != "off") throw InputError("--bricks: must be on or off, got '" + *bricks + "'");
    o.settings.bricks = *bricks == "on";
  }
  if (args.has("--threads")) o.threads = args.unsignedOr("--threads", 0, 1, 4096);
  o.asInstance = args.has("--as-instance");
  const std::string batches = args.valueOr("--batches", "single");
  if (batches == "coherent")
    o.batches = RayCoherence::Coherent;
  else if (batches == "incoherent")
    o.batches = RayCoherence::Incoherent;
  else if (batches != "single")
    throw InputError("--batches: must be single, incoherent or coherent, got '" + batches + "'");
  return o;
}

struct Candidate {
  AccelKind kind;
  std::unique_ptr<Accelerator> accel;  // null when it failed to build
  std::string failure;
  double buildMs = 0.0;
};

// The scene as check uses it: the engine's geometry, which --edits changes in
// place, the camera of the camera rays, and the mesh random adds instance.
struct CheckScene {
  std::string name;
  SceneGeometry geometry;
  Camera camera;
  MeshBlasPtr mesh;  // the first mesh of the scene, else null
};

CheckScene loadCheckScene(const CheckOptions& o) {
  Scene scene = loadSceneSpec(o.scene, {o.asInstance});
  CheckScene loaded{scene.name, {}, scene.camera, scene.meshes.empty() ? nullptr : scene.meshes.front().blas};
  try {
    loaded.geometry = buildGeometry(scene).geometry;
  } catch (const InvalidGeometry& e) {
    throw InputError(o.scene + ": " + e.what());
  }
  return loaded;
}

Candidate buildCandidate(AccelKind kind, const AccelSettings& settings, const SceneGeometry& geometry) {
  Candidate c{kind, nullptr, {}, 0.0};
  const auto start = std::chrono::steady_clock::now();
  try {
    auto accel = makeAccelerator(kind, settings);
    accel->build(geometry);
    c.accel = std::move(accel);
  } catch (const std::exception& e) {
    c.failure = e.what();
  }
  c.buildMs = 1e3 * secondsSince(start);
  return c;
}

// The generated rays: random ones, the default camera's, and the hard cases
// of the scene as it is after the edits.
std::vector<Ray> makeRays(const CheckOptions& o, const CheckScene& scene, std::ostream& log) {
  std::vector<Ray> rays = randomRays(scene.geometry.sceneBounds(), o.randomRays, o.seed);
  const std::vector<Ray> camera = cameraRays(scene.camera, kCameraRaysPerAxis, kCameraRaysPerAxis);
  const std::vector<Ray> hard = hardCaseRays(scene.geometry, o.seed);
  log << "rays: " << rays.size() << " random + " << camera.size() << " camera (" << kCameraRaysPerAxis << "x"
      << kCameraRaysPerAxis << ") + " << hard.size() << " hard cases = " << rays.size() + camera.size() + hard.size()
      << "\n";
  rays.insert(rays.end(), camera.begin(), camera.end());
  rays.insert(rays.end(), hard.begin(), hard.end());
  return rays;
}

// One line a ray, `hit T` (9 significant digits) or `miss`, in ray order.
void writeHits(std::ofstream& out, const Accelerator& accel, const std::vector<Ray>& rays) {
  char line[32];
  for (const Answer& a : closestHits(accel, rays)) {
    if (a.hit)
      std::snprintf(line, sizeof line, "hit %.9g\n", double(a.data.t));
    else
      std::snprintf(line, sizeof line, "miss\n");
    out << line;
  }
}

std::string joinNames(const std::vector<Candidate>& candidates) {
  std::string names;
  for (const Candidate& c : candidates) names.append(names.empty() ? "" : ",").append(accelName(c.kind));
  return names;
}

// The same random edits, in the same order, to the geometry, the oracle and
// every structure that built; then each commits the batch.
void applyEdits(const CheckOptions& o, CheckScene& scene, Candidate& oracle, std::vector<Candidate>& candidates) {
  RandomEditor editor(scene.geometry, o.seed, scene.mesh);
  editor.addStructure(*oracle.accel);
  for (Candidate& c : candidates)
    if (c.accel) editor.addStructure(*c.accel);
  editor.run(o.edits);
  oracle.accel->commit();
  for (Candidate& c : candidates)
    if (c.accel) c.accel->commit();
  const EditCounts& n = editor.counts();
  std::cout << "edits: " << o.edits << " (" << n.adds << " adds, " << n.moves << " moves of which " << n.farMoves
            << " far, " << n.scales << " scales, " << n.deletes << " deletes); now "
            << describeContents(scene.geometry) << "\n";
}

// One line per structure, then the first few mismatches it had.
void printReport(const Candidate& c, const CheckReport& r, Tolerance tolerance, double checkMs) {
  std::cout << accelName(c.kind) << ": " << r.rays << " rays, " << r.mismatches + r.occlusionMismatches
            << " mismatches (" << r.mismatches << " closest hit, " << r.occlusionMismatches << " occlusion), "
            << r.ties << " ties, " << r.ambiguous << " ambiguous, tolerance " << tolerance.relative
            << (tolerance.sameKernels() ? "" : " (different kernels)") << "  [build " << std::fixed << std::setprecision(1)
            << c.buildMs << " ms, check " << checkMs << " ms]\n"
            << std::defaultfloat;
  for (const std::string& example : r.examples) std::cout << "  mismatch: " << example << "\n";
}

int check(const CheckOptions& o) {
  std::optional<tbb::global_control> threadLimit;
  if (o.threads) threadLimit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(*o.threads));
  // Bad output paths and rays files fail before minutes of loading and tracing.
  std::ofstream dump;
  if (o.dumpHits) {
    dump.open(*o.dumpHits);
    if (!dump) throw InputError("--dump-hits: cannot write " + *o.dumpHits);
  }
  std::vector<Ray> fileRays;
  if (o.raysFile) fileRays = readRaysFile(*o.raysFile);

  CheckScene scene = loadCheckScene(o);
  std::cout << "scene " << scene.name << ": " << describeContents(scene.geometry) << "\n";

  // The oracle must work; a structure that fails to build is reported and
  // counted as disagreeing on every ray.
  Candidate oracle = buildCandidate(o.oracle, o.settings, scene.geometry);
  if (!oracle.accel)
    throw std::runtime_error("oracle " + std::string(accelName(o.oracle)) + " failed to build: " + oracle.failure);
  std::vector<Candidate> candidates;
  for (AccelKind kind : o.accels) candidates.push_back(buildCandidate(kind, o.settings, scene.geometry));
  if (o.edits > 0) applyEdits(o, scene, oracle, candidates);

  const std::vector<Ray> rays = o.raysFile ? std::move(fileRays) : makeRays(o, scene, std::cout);
  if (o.raysFile) std::cout << "rays: " << rays.size() << " from " << *o.raysFile << "\n";
  // The oracle answers once for all structures: brute force is the slow part.
  const auto oracleStart = std::chrono::steady_clock::now();
  const std::vector<Answer> expected = closestHits(*oracle.accel, rays);
  std::cout << "oracle " << accelName(o.oracle) << ": " << expected.size() << " rays  [build " << std::fixed
            << std::setprecision(1) << oracle.buildMs << " ms, trace " << 1e3 * secondsSince(oracleStart)
            << " ms]\n"
            << std::defaultfloat;

  std::uint64_t totalRays = 0, totalMismatches = 0;
  for (const Candidate& c : candidates) {
    totalRays += rays.size();
    if (!c.accel) {
      totalMismatches += rays.size();
      std::cout << accelName(c.kind) << ": FAILED to build (" << c.failure << "): all " << rays.size()
                << " rays count as mismatches\n";
      continue;
    }
    // The structure's own promises (its lists, counts and bounds) first: a
    // broken one fails the structure whatever its hits.
    try {
      c.accel->verify();
    } catch (const CheckFailure& broken) {
      totalMismatches += rays.size();
      std::cout << accelName(c.kind) << ": BROKEN (" << broken.what() << "): all " << rays.size()
                << " rays count as mismatches\n";
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const Tolerance tolerance = toleranceBetween(o.oracle, c.kind);
    const CheckReport r =
        checkAgainstAnswers(scene.geometry, expected, *c.accel, rays, tolerance, true, o.batches);
    totalMismatches += r.mismatches + r.occlusionMismatches;
    printReport(c, r, tolerance, 1e3 * secondsSince(start));
  }

  // --dump-hits records the first structure named, the one a user bisecting
  // a mismatch puts first.
  if (dump.is_open()) {
    const Candidate& first = candidates.front();
    if (first.accel) {
      writeHits(dump, *first.accel, rays);
      std::cout << "hits of " << accelName(first.kind) << " written to " << *o.dumpHits << "\n";
    } else {
      std::cerr << "hgrid check: --dump-hits: " << accelName(first.kind) << " failed to build; nothing written\n";
    }
  }

  std::cout << "checked " << totalRays << " rays on " << joinNames(candidates) << ": " << totalMismatches
            << " mismatches" << std::endl;
  return totalMismatches > 0 ? kExitFailed : kExitOk;
}

}  // namespace

void printCheckUsage(std::ostream& out) {
  out << "usage: hgrid check SCENE [options]\n"
         "  SCENE is builtin:NAME (" << builtinSceneList() << "), a .hgrid project or a mesh file.\n"
         "  Fires random, camera (" << kCameraRaysPerAxis << "x" << kCameraRaysPerAxis
      << ") and hard-case rays, optionally after random\n"
         "  edits, and compares each structure's hits with the oracle's. The last line is\n"
         "  'checked R rays on A: M mismatches', R and M summed over the structures\n"
         "  (a structure that fails to build or whose invariants are broken counts\n"
         "  every ray);\n"
         "  exit 0 when M = 0, 1 when not, 2 on bad arguments or input.\n"
         "options:\n";
  printOptions(out, kOptions);
}

int runCheckCommand(std::span<const std::string> args) {
  const ParsedArgs parsed = parseArgs(args, kOptions);
  if (parsed.has("--help")) {
    printCheckUsage(std::cout);
    return kExitOk;
  }
  return check(parseCheckOptions(parsed));
}

}  // namespace hgrid::cli
