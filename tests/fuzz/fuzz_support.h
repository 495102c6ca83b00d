// What every fuzz target shares: the one way to fail (print why, then
// abort(), which libFuzzer reports as a crash and saves the input) and the
// set-up each target runs once (HGRID_DCHECK on, as in the test binaries, so
// the structures verify at every commit; one TBB thread, so an input runs
// the same way every time and two campaigns fit on two shared cores).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include <tbb/global_control.h>

#include "base/check.h"

namespace hgrid::fuzz {

[[noreturn]] inline void fail(const std::string& why) {
  std::fprintf(stderr, "fuzz target failure: %s\n", why.c_str());
  std::fflush(stderr);
  std::abort();
}

inline void setUpOnce() {
  static const bool done = [] {
    setDebugChecksEnabled(true);
    return true;
  }();
  static tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);
  (void)done;
}

}  // namespace hgrid::fuzz
