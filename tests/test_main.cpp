// The engine's test binaries: Catch2's own main, with HGRID_DCHECK on
// (core/base/check.h), so the structures' invariants are checked in every
// test whatever the build type. A test binary is also an import worker
// (io/import_worker.h), so the worker's tests run the real child side.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "base/check.h"
#include "io/import_worker.h"

int main(int argc, char** argv) {
  if (const auto code = hgrid::runImportWorkerIfAsked(argc, argv)) return *code;
  hgrid::setDebugChecksEnabled(true);
  return Catch::Session().run(argc, argv);
}
