// Tells the user that meshes of the open project could not be read (issue
// 11, "Missing meshes"): after an open, one warning box naming every file
// and why (objectName "missingMeshesWarning"; the next open replaces it),
// and a status-bar note ("2 meshes missing") for as long as the document
// holds any, its tooltip naming them. The box is not modal: the window stays
// usable behind it, and a test reads it without anything blocking.
#pragma once

#include <QLabel>
#include <QMessageBox>
#include <QPointer>

#include <string>
#include <vector>

#include "scene/scene.h"

namespace hgrid::studio {

class MissingMeshNotice : public QLabel {
  Q_OBJECT

 public:
  // The box is a child of `window`; the note is this label (put it in the status bar).
  explicit MissingMeshNotice(QWidget* window);

  // The loader's warnings for `opened` (cli::EditableScene); nothing when there are none.
  void showWarnings(const QString& opened, const std::vector<std::string>& warnings);
  // The note, from the meshes of the scene now in the document.
  void refresh(const Scene& scene);

  QMessageBox* warningBox() const { return m_box; }  // null when none is open

 private:
  QWidget* m_window;
  QPointer<QMessageBox> m_box;
};

}  // namespace hgrid::studio
