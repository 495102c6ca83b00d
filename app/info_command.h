// `hgrid info SCENE [--accel A] [--json]` (design.md, "Command-line
// contract"): what a scene holds and how a structure indexes it: object and
// triangle counts (unique meshes and as instanced), world bounds, the grid
// levels with their occupancy (AccelStats::levels), memory, and the
// validation report of every mesh (io/mesh_checks.h). `--json` prints the
// same facts as one JSON object for scripts.
#pragma once

#include <ostream>
#include <span>
#include <string>

namespace hgrid::cli {

int runInfoCommand(std::span<const std::string> args);
void printInfoUsage(std::ostream& out);

}  // namespace hgrid::cli
