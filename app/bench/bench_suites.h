// The benchmark suites of `hgrid bench` (issue 4), one file each, named
// suite_NAME.cpp. Each runs its measurements and returns the report that
// bench_command writes out; the table of names is in bench_command.cpp.
#pragma once

#include "bench/bench_context.h"
#include "bench/bench_report.h"

namespace hgrid::bench {

BenchReport runEmbreeSuite(const BenchContext& context);  // Mrays/s, primary and shadow, 1 and 2 threads

}  // namespace hgrid::bench
