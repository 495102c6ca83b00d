// `hgrid check SCENE ...`: the correctness check of design.md's command-line
// contract. It builds the scene's geometry, an oracle (brute force or Embree)
// and each structure asked for, optionally applies the same K random
// add/move/scale/delete edits to all of them (check/random_edits.h), fires
// random, camera and hard-case rays (check/ray_families.h) or the rays of a
// file, and compares every answer with the oracle's (check/hit_check.h). Its
// last line is `checked R rays on A: M mismatches`; exit 0 when M is 0, 1 when
// not, 2 on bad arguments or input.
#pragma once

#include <ostream>
#include <span>
#include <string>

namespace hgrid::cli {

// args are those after "check". Throws InputError for bad arguments or input.
int runCheckCommand(std::span<const std::string> args);

void printCheckUsage(std::ostream& out);

}  // namespace hgrid::cli
