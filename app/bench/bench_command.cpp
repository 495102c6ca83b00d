#include "bench/bench_command.h"

#include <chrono>
#include <iomanip>
#include <iostream>

#include "accel/embree/trace_isa.h"
#include "bench/bench_suites.h"
#include "cli_args.h"

namespace hgrid::cli {

namespace {

using bench::BenchContext;
using bench::BenchReport;
using Suite = bench::SuiteInfo;

constexpr OptionSpec kOptions[] = {
    {"--out", "DIR", "where the JSON, CSV and PNG files go (default bench-results)"},
    {"--quick", "", "smaller sizes and fewer repeats: each suite in under a minute"},
    {"--edits", "N", "soak only: edits posted (default 1000000, quick 100000)"},
    {"--help", "", "this text"},
};

bool isSuite(std::string_view name) {
  for (const Suite& s : bench::registeredSuites())
    if (s.name == name) return true;
  return false;
}

// The soak is the one suite that takes --edits.
constexpr std::string_view kEditsSuite = "soak";

// Runs the suite and writes its results; returns whether it found nothing wrong.
bool runSuite(const Suite& suite, const BenchContext& context, const std::filesystem::path& out) {
  context.log << "bench " << suite.name << (context.quick ? " (quick)" : "") << ": running\n";
  const auto start = std::chrono::steady_clock::now();
  BenchReport report = suite.run(context);
  const double seconds = bench::secondsSince(start);
  // Which instruction sets traced: ours as compiled, Embree's as it chose.
  const EmbreeDeviceInfo& embree = embreeDeviceInfo();
  report.setMachineInfo("isa", compiledIsa());
  report.setMachineInfo("kernel_isa", kernelIsa());
  report.setMachineInfo("embree",
                        {{"version", embree.version}, {"isa", embree.isa}, {"intersector", embree.intersector}});
  for (const auto& path : report.write(out, context.log)) std::cout << "wrote " << path.string() << "\n";
  std::cout << "bench " << suite.name << " (" << std::fixed << std::setprecision(1) << seconds << " s):";
  for (const auto& [name, value] : report.headline().items())
    std::cout << " " << name << "=" << std::setprecision(4) << std::defaultfloat << value.get<double>();
  std::cout << "\n";
  for (const std::string& failure : report.failures()) std::cerr << "bench " << suite.name << ": FAILED: " << failure << "\n";
  return report.failures().empty();
}

}  // namespace

void printBenchUsage(std::ostream& out) {
  out << "usage: hgrid bench SUITE|all [options]\n"
         "Runs a benchmark suite; writes DIR/SUITE.json, DIR/SUITE.csv and its plots.\n"
         "Every ratio is measured in one run: warm-up, then the median of repeated runs.\n"
         "suites:\n";
  for (const Suite& s : bench::registeredSuites()) out << "  " << std::left << std::setw(18) << s.name << s.summary << "\n";
  out << "  " << std::left << std::setw(18) << "all" << "every suite above, in order\noptions:\n";
  printOptions(out, kOptions);
}

int runBenchCommand(std::span<const std::string> args) {
  const ParsedArgs parsed = parseArgs(args, kOptions);
  if (parsed.has("--help")) {
    printBenchUsage(std::cout);
    return kExitOk;
  }
  if (parsed.positional.size() != 1)
    throw InputError("expected one SUITE (or all), got " + std::to_string(parsed.positional.size()) + " arguments");
  const std::string& name = parsed.positional[0];
  if (name != "all" && !isSuite(name)) {
    std::string known;
    for (const Suite& s : bench::registeredSuites()) known += std::string(known.empty() ? "" : ", ") + std::string(s.name);
    throw InputError("unknown suite '" + name + "' (known: " + known + ", all)");
  }
  if (parsed.has("--edits") && name != "all" && name != kEditsSuite)
    throw InputError("--edits: only the " + std::string(kEditsSuite) + " suite takes it, not '" + name + "'");
  const BenchContext context{.quick = parsed.has("--quick"),
                             .log = std::cerr,
                             .dataDir = bench::findDataDir(),
                             .edits = parsed.has("--edits")
                                          ? std::optional<std::uint64_t>(parsed.unsignedOr("--edits", 0, 1000, 100'000'000))
                                          : std::nullopt};
  const std::filesystem::path out = parsed.valueOr("--out", "bench-results");
  bool passed = true;
  for (const Suite& s : bench::registeredSuites())
    if (name == "all" || name == s.name) passed = runSuite(s, context, out) && passed;
  return passed ? kExitOk : kExitFailed;
}

}  // namespace hgrid::cli
