// The engine's test binaries: Catch2's own main, with HGRID_DCHECK on
// (core/base/check.h), so the structures' invariants are checked in every
// test whatever the build type.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "base/check.h"

int main(int argc, char** argv) {
  hgrid::setDebugChecksEnabled(true);
  return Catch::Session().run(argc, argv);
}
