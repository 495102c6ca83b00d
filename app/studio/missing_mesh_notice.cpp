#include "missing_mesh_notice.h"

#include <QFileInfo>
#include <QMessageBox>
#include <QStringList>

#include "missing_mesh_marks.h"

namespace hgrid::studio {

MissingMeshNotice::MissingMeshNotice(QWidget* window) : QLabel(window), m_window(window) {
  setObjectName("missingMeshesNote");
  setStyleSheet("color: #c07000;");
  hide();
}

void MissingMeshNotice::showWarnings(const QString& opened, const std::vector<std::string>& lines) {
  if (m_box) m_box->close();  // deletes itself
  if (lines.empty()) return;
  QStringList warnings;
  for (const std::string& line : lines) warnings.push_back(QString::fromStdString(line));
  const QString name = QFileInfo(opened).fileName();
  const QString what = warnings.size() == 1 ? tr("A mesh of %1 could not be read:").arg(name)
                                            : tr("%1 meshes of %2 could not be read:").arg(warnings.size()).arg(name);
  m_box = new QMessageBox(QMessageBox::Warning, tr("Missing meshes"), what + "\n\n" + warnings.join("\n\n"),
                          QMessageBox::Ok, m_window);
  m_box->setObjectName("missingMeshesWarning");
  m_box->setInformativeText(
      tr("Their instances keep their transform, material and mesh reference and are drawn as unit boxes. "
         "Saving writes the references back unchanged."));
  m_box->setWindowModality(Qt::NonModal);
  m_box->setAttribute(Qt::WA_DeleteOnClose);
  m_box->show();
}

void MissingMeshNotice::refresh(const Scene& scene) {
  QStringList missing;
  for (const MeshResource& mesh : scene.meshes)
    if (mesh.isMissing()) missing.push_back(describeMissingMesh(mesh));
  setVisible(!missing.isEmpty());
  if (missing.isEmpty()) return;
  setText(missing.size() == 1 ? tr("⚠ 1 mesh missing") : tr("⚠ %1 meshes missing").arg(missing.size()));
  setToolTip(missing.join("\n\n"));
}

}  // namespace hgrid::studio
