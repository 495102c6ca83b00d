// `hgrid bench SUITE|all [--out DIR] [--quick]`: runs benchmark suites and
// writes DIR/SUITE.json, DIR/SUITE.csv and the suite's PNG plots.
#pragma once

#include <ostream>
#include <span>
#include <string>

namespace hgrid::cli {

int runBenchCommand(std::span<const std::string> args);
void printBenchUsage(std::ostream& out);

}  // namespace hgrid::cli
