#include "bench/bench_suites.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace hgrid::bench {

namespace {
// A function-local static, so registrations from other files' static
// initialisers find it constructed whatever the initialisation order.
std::vector<SuiteInfo>& registry() {
  static std::vector<SuiteInfo> suites;
  return suites;
}
}  // namespace

SuiteRegistration::SuiteRegistration(const SuiteInfo& suite) {
  for (const SuiteInfo& s : registry())
    if (s.name == suite.name) throw std::logic_error("bench suite '" + std::string(suite.name) + "' registered twice");
  registry().push_back(suite);
}

std::vector<SuiteInfo> registeredSuites() {
  std::vector<SuiteInfo> suites = registry();
  std::stable_sort(suites.begin(), suites.end(), [](const SuiteInfo& a, const SuiteInfo& b) { return a.order < b.order; });
  return suites;
}

}  // namespace hgrid::bench
