// The registry of `hgrid bench` suites. Each suite lives in its
// own file, bench/suite_NAME.cpp, and registers itself with one
// SuiteRegistration at namespace scope; CMake compiles every such file into
// hgrid, so adding a suite touches no other file. A suite runs its
// measurements and returns the report bench_command writes out.
#pragma once

#include <string_view>
#include <vector>

#include "bench/bench_context.h"
#include "bench/bench_report.h"

namespace hgrid::bench {

struct SuiteInfo {
  int order = 0;  // position in `hgrid bench all` and in the usage text
  std::string_view name;
  std::string_view summary;
  BenchReport (*run)(const BenchContext&) = nullptr;
};

// Every registered suite, by order.
std::vector<SuiteInfo> registeredSuites();

// `const SuiteRegistration kSuite{{order, "name", "summary", runFunction}};`
struct SuiteRegistration {
  explicit SuiteRegistration(const SuiteInfo& suite);
};

}  // namespace hgrid::bench
