// The engine's test binaries: Catch2's session (catch_runner.h), with
// HGRID_DCHECK on (core/base/check.h), so the structures' invariants are
// checked in every test whatever the build type. A test binary is also an
// import worker (io/import_worker.h), so the worker's tests run the real
// child side.
#include "catch_runner.h"

#include "base/check.h"
#include "io/import_worker.h"

int main(int argc, char** argv) {
  if (const auto code = hgrid::runImportWorkerIfAsked(argc, argv)) return *code;
  hgrid::setDebugChecksEnabled(true);
  return hgrid::test::runCatchSession(argc, argv);
}
