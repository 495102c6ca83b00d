// hgrid: the command line of HGrid Studio (design.md, "Command-line
// contract"). It dispatches to one subcommand per file (check, info, render,
// bench) and is the one place where errors
// become messages and exit codes: InputError (bad arguments or input) is
// exit 2, any other failure exit 1, with one line on stderr naming it.
#include <exception>
#include <iostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bench/bench_command.h"
#include "check_command.h"
#include "cli_args.h"
#include "info_command.h"
#include "accel/kernels/simd_path.h"
#include "render_command.h"
#include "base/memory_policy.h"

namespace {

using namespace hgrid::cli;

struct Command {
  std::string_view name;
  std::string_view summary;
  int (*run)(std::span<const std::string> args);
  void (*usage)(std::ostream& out);
};

constexpr Command kCommands[] = {
    {"bench", "benchmark suites: the paper's figures, Embree side by side, speed against error", runBenchCommand,
     printBenchUsage},
    {"check", "compare acceleration structures with an oracle, ray by ray", runCheckCommand, printCheckUsage},
    {"info", "counts, bounds, grid levels and occupancy, and mesh validation reports", runInfoCommand, printInfoUsage},
    {"render", "ray trace a scene into a PNG or PFM image", runRenderCommand, printRenderUsage},
};

void printUsage(std::ostream& out) {
  out << "usage: hgrid COMMAND [arguments]   ('hgrid COMMAND --help' for its options)\ncommands:\n";
  for (const Command& c : kCommands) out << "  " << c.name << "  " << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  hgrid::returnLargeBlocksToTheSystem();
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    printUsage(std::cerr);
    return kExitBadInput;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    printUsage(std::cout);
    return kExitOk;
  }
  try {
    hgrid::activeSimdPath();  // a bad HGRID_SIMD is refused before any work
  } catch (const std::invalid_argument& e) {
    std::cerr << "hgrid: " << e.what() << "\n";
    return kExitBadInput;
  }
  for (const Command& command : kCommands) {
    if (args[0] != command.name) continue;
    try {
      return command.run(std::span(args).subspan(1));
    } catch (const InputError& e) {
      std::cerr << "hgrid " << command.name << ": " << e.what() << "\n(see 'hgrid " << command.name
                << " --help')\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "hgrid " << command.name << ": error: " << e.what() << "\n";
      return kExitFailed;
    }
  }
  std::cerr << "hgrid: unknown command '" << args[0] << "'\n";
  printUsage(std::cerr);
  return kExitBadInput;
}
