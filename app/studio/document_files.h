// The document's files, after Tiled's DocumentManager: New, Open (and Open
// Recent, and a project dropped on the window), Save, Save As, Export Image,
// importing a mesh file (the menu's, or dropped: it lands where it was
// dropped), opening what a crash left, and the question about unsaved
// changes. It watches the open project on disk (project_watcher.h): a
// change by another program asks to reload, a removal marks the document
// modified. A file is read in the background (background_job.h); while one
// is, the dialog's nested event loop lets timers, drops and shortcuts in,
// and nothing else may replace or add to the document: opening, importing,
// recovering and closing wait (busy()). Failures go to a dialog, or to the
// caller's `error` when one is given; a refusal goes to errorOccurred too.
#pragma once

#include <QObject>
#include <QString>
#include <QStringList>

#include <memory>
#include <optional>
#include <utility>

#include <glm/vec3.hpp>

#include "io/scene_import.h"
#include "studio_settings.h"

class QMenu;
class QMimeData;
class QWidget;

namespace hgrid {
struct Frame;
}

namespace hgrid::studio {

class Autosaver;
class MissingMeshNotice;
class ProjectWatcher;
class SceneDocument;
struct Leftover;

class DocumentFiles : public QObject {
  Q_OBJECT

 public:
  // Dialogs are children of `window`; `preferences` (the default structure
  // of a new scene or a mesh file) is read when used.
  DocumentFiles(SceneDocument& document, Autosaver& autosaver, MissingMeshNotice& missingMeshes,
                const settings::Preferences& preferences, QWidget* window);

  bool busy() const { return m_busy; }

  // File > New: an empty scene, after asking about unsaved changes.
  void newScene();
  // Opens SCENE (a project, a mesh file, builtin:NAME) in place of the
  // document, asking about unsaved changes first. On failure the document is
  // untouched and `error` (when given) gets why; otherwise a dialog says it.
  // A project's missing or unreadable meshes open as placeholders, named in
  // a non-modal warning (MissingMeshNotice).
  bool open(const QString& spec, QString* error = nullptr);
  void chooseAndOpen();  // File > Open's dialog
  // Imports a mesh file as one instance centred at `centre` (the camera's
  // target when none), an undo step. The import runs off the GUI thread
  // behind a progress dialog with Cancel; when it fails or is cancelled
  // nothing changes and `error` (or a dialog, not for a cancel) says why.
  bool importMesh(const QString& file, QString* error = nullptr, std::optional<glm::vec3> centre = std::nullopt);
  void chooseAndImport();  // File > Import Mesh's dialog
  // Opens what a crash left (recovery_offer.h): the scene as it was at the
  // last autosave, modified, with its original path. False when it cannot
  // be read (`error` or a dialog says why) or the user keeps the document.
  bool recover(Leftover& leftover, QString* error = nullptr);

  bool save();
  bool saveAs();
  void exportImage(const std::shared_ptr<const Frame>& frame);  // nothing before the first frame
  // Save, discard or cancel when modified; true when it is fine to go on.
  bool maybeSave();
  // The window may close: nothing is being read, and the changes are saved
  // or let go.
  bool mayClose();

  // Drag and drop: a drag is accepted when every file it carries is a
  // project or a mesh file. A drop opens the first project among them, else
  // imports each mesh at `centre` (the point under the drop, when on the
  // view), after the drop has been answered; false (nothing happens) when
  // refused or busy.
  static bool canDrop(const QMimeData* mime);
  bool drop(const QMimeData* mime, std::optional<glm::vec3> centre);

  // Open Recent: the recent files, newest first, a missing one greyed.
  void fillRecentMenu(QMenu* menu);
  // Add > Built-in Scene: the built-in scenes, each opened by open().
  void fillBuiltinMenu(QMenu* menu);

  // Where opening, recovering and importing read mesh files
  // (io/import_worker.h); nullopt, the default: in this process.
  void setImportWorker(std::optional<ImportWorker> worker) { m_importWorker = std::move(worker); }
  const std::optional<ImportWorker>& importWorker() const { return m_importWorker; }

 Q_SIGNALS:
  void errorOccurred(const QString& why);

 private:
  bool load(const QString& spec, QString* error, bool askAboutChanges);
  bool refuseWhileBusy(QString* error);
  bool saveTo(const QString& file);  // a dialog says why it failed
  void onChangedOnDisk(const QString& file);

  SceneDocument& m_document;
  Autosaver& m_autosaver;
  MissingMeshNotice& m_missingMeshes;
  const settings::Preferences& m_preferences;
  QWidget* m_window;
  ProjectWatcher* m_watcher = nullptr;
  bool m_busy = false;  // a file is being read
  std::optional<ImportWorker> m_importWorker;
};

}  // namespace hgrid::studio
