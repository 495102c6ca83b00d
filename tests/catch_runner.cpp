// Catch2's implementation, everything but main (CATCH_CONFIG_RUNNER),
// compiled once for every test binary: it is the costliest file of the suite
// to build.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "catch_runner.h"

int hgrid::test::runCatchSession(int argc, char** argv) { return Catch::Session().run(argc, argv); }
