// `hgrid render SCENE -o FILE`: renders a scene with the progressive
// ray tracer (core/render) through a chosen acceleration structure and writes
// a PNG, or a PFM when the name ends in .pfm. Exit 0 when written, 1 when
// rendering or writing failed, 2 for bad arguments or a bad scene.
#pragma once

#include <ostream>
#include <span>
#include <string>

namespace hgrid::cli {

int runRenderCommand(std::span<const std::string> args);
void printRenderUsage(std::ostream& out);

}  // namespace hgrid::cli
