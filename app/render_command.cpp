#include "render_command.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <optional>

#include <tbb/global_control.h>
#include <unistd.h>

#include "accel/accelerator.h"
#include "cli_args.h"
#include "geometry/input_check.h"
#include "io/image_io.h"
#include "render/progressive_renderer.h"
#include "scene/scene_checks.h"
#include "scene/scene_shapes.h"
#include "scene_loader.h"

namespace hgrid::cli {

namespace {

constexpr int kDefaultSize = 512;
constexpr int kDefaultSpp = 4;  // enough jitter for clean sphereflake edges in a few seconds

constexpr OptionSpec kOptions[] = {
    {"-o", "FILE", "output image: .png (8-bit sRGB) or .pfm (float); required"},
    {"--accel", "A", "acceleration structure (default hgrid)"},
    {"--resolution", "R", "grid cells along the longest axis (default: the scene's setting)"},
    {"--size", "WxH", "image size in pixels (default 512x512)"},
    {"--spp", "N", "samples per pixel (default 4)"},
    {"--threads", "N", "worker threads (default all cores)"},
    {"--mode", "M", "shaded, cost (heat map of cells visited + objects tested) or normals (default shaded)"},
    {"--seed", "S", "seed of the pixel and light samples (default 1)"},
    {"--depth", "D", "mirror bounces (default 5)"},
    {"--cost-scale", "C", "cost mode: the cost shown as white (default: the image's largest)"},
    {"--help", "", "this text"},
};

struct RenderCommandOptions {
  std::string scene;
  std::string output;
  AccelKind accel = AccelKind::HierarchicalGrid;
  std::optional<int> resolution;  // overrides the scene's structure setting
  RenderOptions render;
  std::optional<std::uint64_t> threads;
};

void parseSize(const std::string& text, RenderOptions& o) {
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos) throw InputError("--size: expected WxH, e.g. 640x480, got '" + text + "'");
  o.width = int(parseUnsigned(text.substr(0, x), "--size width", 1, kMaxRenderSide));
  o.height = int(parseUnsigned(text.substr(x + 1), "--size height", 1, kMaxRenderSide));
}

RenderCommandOptions parseRenderOptions(const ParsedArgs& args) {
  if (args.positional.size() != 1)
    throw InputError("expected one SCENE, got " + std::to_string(args.positional.size()) + " arguments");
  RenderCommandOptions o;
  o.scene = args.positional.front();
  if (!args.has("-o")) throw InputError("-o FILE is required");
  o.output = *args.value("-o");
  const std::string accel = args.valueOr("--accel", "hgrid");
  if (const auto kind = parseAccelKind(accel))
    o.accel = *kind;
  else
    throw InputError("--accel: unknown structure '" + accel + "'");
  if (args.has("--resolution"))
    o.resolution = int(args.unsignedOr("--resolution", 0, 1, kMaxAccelResolution));
  o.render.width = o.render.height = kDefaultSize;
  if (const auto size = args.value("--size")) parseSize(*size, o.render);
  o.render.spp = int(args.unsignedOr("--spp", kDefaultSpp, 1, kMaxSamplesPerPixel));
  const std::string mode = args.valueOr("--mode", "shaded");
  if (const auto m = parseRenderMode(mode))
    o.render.mode = *m;
  else
    throw InputError("--mode: must be shaded, cost or normals, got '" + mode + "'");
  o.render.seed = args.unsignedOr("--seed", 1);
  o.render.trace.maxDepth = int(args.unsignedOr("--depth", 5, 0, 64));
  if (const auto scale = args.value("--cost-scale"))
    o.render.costScale = float(parseUnsigned(*scale, "--cost-scale", 1, 1u << 30));
  if (args.has("--threads")) o.threads = args.unsignedOr("--threads", 0, 1, 4096);
  return o;
}

// A bar redrawn in place when stderr is a terminal; otherwise a line at
// every 10% so logs stay short. Called from worker threads.
class ProgressReporter {
 public:
  ProgressReporter() : m_terminal(isatty(STDERR_FILENO) != 0) {}

  void report(std::size_t done, std::size_t total) {
    const int percent = int(100 * done / (total ? total : 1));
    const int step = m_terminal ? 1 : 10;
    int last = m_last.load(std::memory_order_relaxed);
    if (percent / step <= last / step) return;
    if (!m_last.compare_exchange_strong(last, percent)) return;  // another thread reports it
    const std::lock_guard lock(m_mutex);
    if (m_terminal) {
      constexpr int kWidth = 40;
      const int filled = percent * kWidth / 100;
      std::fprintf(stderr, "\rrender [%s%s] %3d%%", std::string(std::size_t(filled), '#').c_str(),
                   std::string(std::size_t(kWidth - filled), ' ').c_str(), percent);
      if (percent == 100) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "render: %d%%\n", percent);
    }
    std::fflush(stderr);
  }

 private:
  bool m_terminal;
  std::atomic<int> m_last{-1};
  std::mutex m_mutex;
};

// An output that cannot be written fails before minutes of tracing.
void requireWritable(const std::string& output) {
  const std::filesystem::path file(output);
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : ".";
  if (!std::filesystem::is_directory(dir)) throw InputError("-o: cannot write " + output + ": no directory " + dir.string());
  if (access(dir.c_str(), W_OK) != 0) throw InputError("-o: cannot write " + output + ": directory not writable");
}

int render(const RenderCommandOptions& o) {
  requireWritable(o.output);
  std::optional<tbb::global_control> threadLimit;
  if (o.threads) threadLimit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(*o.threads));

  // A mesh file renders as the studio shows it: named instances with the
  // file's materials.
  const Scene scene = loadSceneSpec(o.scene, {isMeshFileSpec(o.scene)});
  SceneGeometryView view;
  try {
    view = buildGeometry(scene);
  } catch (const InvalidGeometry& e) {
    throw InputError(o.scene + ": " + e.what());
  }
  std::cout << "scene " << scene.name << ": " << describeContents(view.geometry) << "\n";

  const auto start = std::chrono::steady_clock::now();
  AccelSettings settings = scene.settings.accelSettings;
  if (o.resolution) settings.resolution = *o.resolution;
  const std::unique_ptr<Accelerator> accel = makeAccelerator(o.accel, settings);
  accel->build(view.geometry);
  accel->commit();
  const auto built = std::chrono::steady_clock::now();

  ProgressReporter progress;
  const Image image = hgrid::render(scene, view, *accel, o.render, nullptr,
                                    [&](std::size_t done, std::size_t total) { progress.report(done, total); });
  const auto traced = std::chrono::steady_clock::now();
  writeImage(o.output, image);

  using Ms = std::chrono::duration<double, std::milli>;
  std::cout << "rendered " << image.width << "x" << image.height << " at " << o.render.spp << " spp ("
            << renderModeName(o.render.mode) << ", " << accelName(o.accel) << ")  [build " << std::fixed
            << std::setprecision(1) << Ms(built - start).count() << " ms, render " << Ms(traced - built).count()
            << " ms]\nwrote " << o.output << std::endl;
  return kExitOk;
}

}  // namespace

void printRenderUsage(std::ostream& out) {
  out << "usage: hgrid render SCENE -o FILE [options]\n"
         "  SCENE is builtin:NAME, a .hgrid project or a mesh file. Writes FILE as PNG\n"
         "  (clamped, sRGB, 8-bit) or, when it ends in .pfm, as float PFM. The same\n"
         "  seed gives the same image whatever the thread count. Exit 0 when written,\n"
         "  1 when rendering or writing failed, 2 on bad arguments or input.\n"
         "options:\n";
  printOptions(out, kOptions);
}

int runRenderCommand(std::span<const std::string> args) {
  const ParsedArgs parsed = parseArgs(args, kOptions);
  if (parsed.has("--help")) {
    printRenderUsage(std::cout);
    return kExitOk;
  }
  return render(parseRenderOptions(parsed));
}

}  // namespace hgrid::cli
