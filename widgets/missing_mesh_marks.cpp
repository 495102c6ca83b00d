#include "missing_mesh_marks.h"

#include <QApplication>
#include <QStyle>

namespace hgrid::studio {

const MeshResource* missingMeshOf(const Scene& scene, const SceneObject& object) {
  if (object.kind != ShapeKind::Mesh || object.mesh >= scene.meshes.size()) return nullptr;
  const MeshResource& mesh = scene.meshes[object.mesh];
  return mesh.isMissing() ? &mesh : nullptr;
}

QString describeMissingMesh(const MeshResource& mesh) {
  return QObject::tr("Mesh file missing: %1\n%2\nDrawn as a unit box; saving keeps the reference.")
      .arg(QString::fromStdString(mesh.path), QString::fromStdString(mesh.missing));
}

QIcon missingMeshIcon() { return QApplication::style()->standardIcon(QStyle::SP_MessageBoxWarning); }

}  // namespace hgrid::studio
