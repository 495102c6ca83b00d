// The stand-in for a project's mesh whose file is missing or unreadable:
// the studio opens such a project anyway, and
// every instance of the mesh keeps its transform, material and mesh index.
// The instance is drawn as the unit box [-0.5, 0.5]^3 in object space (12
// triangles facing out), so it renders, picks and moves like any mesh; the
// MeshResource keeps the project's name and path and says why in `missing`,
// so saving writes the reference back as it was read. All placeholders share
// one BLAS, built once.
#pragma once

#include <string>

#include "scene/scene.h"

namespace hgrid {

// The unit box, [-0.5, 0.5]^3.
const MeshBlasPtr& placeholderMeshBlas();

// A mesh named `name` at `path` that could not be read for `reason` (which
// names the file), standing as the placeholder box.
MeshResource missingMeshResource(std::string name, std::string path, std::string reason);

}  // namespace hgrid
