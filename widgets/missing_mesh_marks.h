// How the studio marks a mesh whose file could not be read (the
// placeholder is scene/mesh_placeholder.h): the
// style's warning icon and one description naming the file and why, shared
// by the outliner, the property panel and the main window's notice.
#pragma once

#include <QIcon>
#include <QString>

#include "scene/scene.h"

namespace hgrid::studio {

// The missing mesh `object` is an instance of, or null.
const MeshResource* missingMeshOf(const Scene& scene, const SceneObject& object);

// "Mesh file missing: PATH", why, and what the studio does about it.
QString describeMissingMesh(const MeshResource& mesh);

// The style's warning icon (QStyle::SP_MessageBoxWarning).
QIcon missingMeshIcon();

}  // namespace hgrid::studio
