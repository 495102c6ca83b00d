// Catch2's session, run from a test binary's main (test_main.cpp,
// studio/studio_test_main.cpp); catch_runner.cpp holds Catch2's
// implementation, compiled once.
#pragma once

namespace hgrid::test {

int runCatchSession(int argc, char** argv);

}  // namespace hgrid::test
