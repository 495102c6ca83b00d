#include "document_files.h"

#include <QAbstractButton>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QScopedValueRollback>
#include <QTimer>
#include <QUrl>

#include <algorithm>
#include <filesystem>

#include <glm/geometric.hpp>

#include "autosaver.h"
#include "background_job.h"
#include "document_commands.h"
#include "io/image_io.h"
#include "io/project_file.h"
#include "io/import_worker.h"
#include "missing_mesh_notice.h"
#include "project_watcher.h"
#include "recovery_offer.h"
#include "render/frame.h"
#include "scene/builtin_scenes.h"
#include "scene/scene_edit.h"
#include "scene_document.h"
#include "scene_loader.h"

namespace hgrid::studio {

namespace {

// The document's name as a file name: "sphereflake:4" becomes "sphereflake-4.hgrid".
QString suggestedFileName(const SceneDocument& document, const QString& suffix) {
  QString name = QFileInfo(document.displayName()).completeBaseName();
  if (name.isEmpty()) name = document.displayName();
  return name.replace(':', '-').replace('/', '-') + suffix;
}

bool isProjectFile(const QString& file) { return file.endsWith(".hgrid", Qt::CaseInsensitive); }

// The local files a drag carries, when every one is a project or a mesh file.
QStringList droppableFiles(const QMimeData* mime) {
  QStringList files;
  if (!mime || !mime->hasUrls()) return files;
  for (const QUrl& url : mime->urls()) {
    if (!url.isLocalFile()) return {};
    const QString file = url.toLocalFile();
    if (!isProjectFile(file) && !hasMeshImporter(file.toStdString())) return {};
    files.push_back(file);
  }
  return files;
}

}  // namespace

DocumentFiles::DocumentFiles(SceneDocument& document, Autosaver& autosaver, MissingMeshNotice& missingMeshes,
                             const settings::Preferences& preferences, QWidget* window)
    : QObject(window),
      m_document(document),
      m_autosaver(autosaver),
      m_missingMeshes(missingMeshes),
      m_preferences(preferences),
      m_window(window) {
  m_watcher = new ProjectWatcher(this);
  m_watcher->watch(m_document.filePath());
  connect(m_watcher, &ProjectWatcher::changedOnDisk, this, &DocumentFiles::onChangedOnDisk);
  connect(m_watcher, &ProjectWatcher::removedFromDisk, this, [this](const QString& file) {
    Q_EMIT errorOccurred(tr("%1 was removed from disk; Save writes it again").arg(QFileInfo(file).fileName()));
    m_document.markModified();
  });
  connect(&m_document, &SceneDocument::filePathChanged, m_watcher, &ProjectWatcher::watch);
}

bool DocumentFiles::refuseWhileBusy(QString* error) {
  const QString why = tr("A file is being read; wait for it or cancel it first");
  if (error) *error = why;
  Q_EMIT errorOccurred(why);
  return false;
}

void DocumentFiles::newScene() {
  if (m_busy || !maybeSave()) return;
  Scene scene{.name = "untitled"};
  scene.settings.accel = m_preferences.defaultStructure;
  m_document.replace(std::move(scene), {});
}

bool DocumentFiles::maybeSave() {
  if (!m_document.isModified()) return true;
  const auto answer = QMessageBox::warning(
      m_window, tr("Unsaved changes"), tr("'%1' has unsaved changes. Save them?").arg(m_document.displayName()),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Save) return save();
  return answer == QMessageBox::Discard;
}

bool DocumentFiles::mayClose() { return !m_busy && maybeSave(); }  // busy: the progress dialog's Cancel comes first

bool DocumentFiles::open(const QString& spec, QString* error) { return load(spec, error, true); }

void DocumentFiles::chooseAndOpen() {
  const QString file = QFileDialog::getOpenFileName(
      m_window, tr("Open"), settings::lastFolder("open"),
      tr("Projects and meshes (*.hgrid *.obj *.ply *.stl *.off *.gltf *.glb *.fbx);;All files (*)"));
  if (file.isEmpty()) return;
  settings::setLastFolder("open", file);
  open(file);
}

bool DocumentFiles::load(const QString& spec, QString* error, bool askAboutChanges) {
  if (m_busy) return refuseWhileBusy(error);
  const QScopedValueRollback<bool> busy(m_busy, true);
  const std::string path = spec.toStdString();
  const std::optional<ImportWorker> worker = m_importWorker;  // the job's own copy
  cli::EditableScene loaded;
  const JobOutcome outcome =
      runInBackground(m_window, tr("Opening %1…").arg(QFileInfo(spec).fileName()), [&](const JobProgress&) {
        loaded = cli::loadSceneForEditing(path, worker);
        ObjectPositions check(loaded.scene);  // an id twice: refused before the document is touched
      });
  if (outcome.cancelled) {
    if (error) *error = tr("Opening %1 was cancelled").arg(spec);
    return false;
  }
  if (outcome.error) {
    const QString why = errorMessage(outcome.error);
    if (error)
      *error = why;
    else
      QMessageBox::critical(m_window, tr("Cannot open"), tr("Cannot open %1:\n%2").arg(spec, why));
    return false;
  }
  if (askAboutChanges && !maybeSave()) return false;
  if (cli::isMeshFileSpec(path)) loaded.scene.settings.accel = m_preferences.defaultStructure;
  m_document.replace(std::move(loaded.scene), isProjectFile(spec) ? QFileInfo(spec).absoluteFilePath() : QString());
  if (!spec.startsWith("builtin:")) settings::addRecentFile(spec);
  m_missingMeshes.showWarnings(spec, loaded.warnings);
  return true;
}

bool DocumentFiles::recover(Leftover& leftover, QString* error) {
  if (m_busy) return refuseWhileBusy(error);
  const QScopedValueRollback<bool> busy(m_busy, true);
  const std::optional<ImportWorker> worker = m_importWorker;  // the job's own copy
  LoadedProject loaded;
  const JobOutcome outcome =
      runInBackground(m_window, tr("Recovering %1…").arg(leftover.info.displayName), [&](const JobProgress&) {
        loaded = loadRecoveredScene(leftover.info, worker);
        ObjectPositions check(loaded.scene);
      });
  if (!outcome.succeeded()) {
    const QString why = outcome.error ? errorMessage(outcome.error) : tr("cancelled");
    if (error)
      *error = why;
    else if (outcome.error)
      QMessageBox::critical(m_window, tr("Cannot recover"), why);
    return false;
  }
  if (!maybeSave()) return false;
  m_document.replace(std::move(loaded.scene), leftover.info.originalPath);
  m_document.markModified();  // it differs from its file, if it has one
  m_autosaver.adopt(leftover.info, std::move(leftover.lock));
  m_missingMeshes.showWarnings(leftover.info.displayName, loaded.warnings);
  return true;
}

void DocumentFiles::onChangedOnDisk(const QString& file) {
  if (m_busy) {  // asked once the file being read is in
    QTimer::singleShot(250, this, [this, file] { onChangedOnDisk(file); });
    return;
  }
  QMessageBox box(QMessageBox::Question, tr("Changed on disk"), QString(), QMessageBox::Yes | QMessageBox::No,
                  m_window);
  box.setText(m_document.isModified()
                  ? tr("'%1' was changed on disk. Reload it and lose your unsaved changes?").arg(QFileInfo(file).fileName())
                  : tr("'%1' was changed on disk. Reload it?").arg(QFileInfo(file).fileName()));
  box.setInformativeText(file);
  box.button(QMessageBox::Yes)->setText(tr("&Reload"));
  box.button(QMessageBox::No)->setText(tr("&Keep Mine"));
  box.setDefaultButton(m_document.isModified() ? QMessageBox::No : QMessageBox::Yes);
  // Kept (or a reload that fails): the document differs from the file now.
  if (box.exec() != QMessageBox::Yes || !load(file, nullptr, false)) m_document.markModified();
}

bool DocumentFiles::importMesh(const QString& file, QString* error, std::optional<glm::vec3> centre) {
  if (m_busy) return refuseWhileBusy(error);
  const QScopedValueRollback<bool> busy(m_busy, true);
  const std::filesystem::path path = std::filesystem::absolute(file.toStdString());
  const std::optional<ImportWorker> worker = m_importWorker;  // the job's own copy
  MeshResource mesh;
  const JobOutcome outcome =
      runInBackground(m_window, tr("Importing %1…").arg(QFileInfo(file).fileName()), [&](const JobProgress& progress) {
        ImportOptions options;
        options.worker = worker;
        options.progress = progress;
        mesh = {path.filename().string(), path.string(),
                std::make_shared<const MeshBlas>(flattenImport(importScene(path, options)))};
      });
  if (!outcome.succeeded()) {
    const QString why = outcome.error ? errorMessage(outcome.error) : tr("Importing %1 was cancelled").arg(file);
    if (error)
      *error = why;
    else if (outcome.error)
      QMessageBox::critical(m_window, tr("Cannot import"), why);
    return false;
  }
  // Centred where asked (else on the camera's target), its diagonal half the
  // distance from the camera to the target.
  const Camera& camera = m_document.scene().camera;
  const Aabb bounds = mesh.blas->bounds();
  const float scale = 0.5f * glm::length(camera.at - camera.from) / std::max(bounds.diagonal(), 1e-6f);
  Transform transform;
  transform.scale = glm::vec3(scale);
  transform.translation = centre.value_or(camera.at) - scale * bounds.center();
  pushMeshInstance(m_document, std::move(mesh), transform);
  return true;
}

void DocumentFiles::chooseAndImport() {
  const QString file =
      QFileDialog::getOpenFileName(m_window, tr("Import Mesh"), settings::lastFolder("import"),
                                   tr("Meshes (*.obj *.ply *.stl *.off *.gltf *.glb *.fbx);;All files (*)"));
  if (file.isEmpty()) return;
  settings::setLastFolder("import", file);
  importMesh(file);
}

bool DocumentFiles::save() { return m_document.filePath().isEmpty() ? saveAs() : saveTo(m_document.filePath()); }

bool DocumentFiles::saveTo(const QString& file) {
  try {
    m_document.saveAs(file);
    m_watcher->acknowledge();  // our own bytes: not a change on disk
    settings::addRecentFile(file);
    return true;
  } catch (const std::exception& e) {
    QMessageBox::critical(m_window, tr("Cannot save"), QString::fromUtf8(e.what()));
    return false;
  }
}

bool DocumentFiles::saveAs() {
  QString file =
      QFileDialog::getSaveFileName(m_window, tr("Save As"),
                                   QDir(settings::lastFolder("save")).filePath(suggestedFileName(m_document, ".hgrid")),
                                   tr("HGrid projects (*.hgrid)"));
  if (file.isEmpty()) return false;
  if (!file.endsWith(".hgrid", Qt::CaseInsensitive)) file += ".hgrid";
  settings::setLastFolder("save", file);
  return saveTo(file);
}

void DocumentFiles::exportImage(const std::shared_ptr<const Frame>& frame) {
  if (!frame) return;
  const QString file =
      QFileDialog::getSaveFileName(m_window, tr("Export Image"),
                                   QDir(settings::lastFolder("export")).filePath(suggestedFileName(m_document, ".png")),
                                   tr("PNG image (*.png);;Float image (*.pfm)"));
  if (file.isEmpty()) return;
  try {
    writeImage(file.toStdString(), frame->image);
    settings::setLastFolder("export", file);
  } catch (const std::exception& e) {
    QMessageBox::critical(m_window, tr("Cannot export"), QString::fromUtf8(e.what()));
  }
}

bool DocumentFiles::canDrop(const QMimeData* mime) { return !droppableFiles(mime).isEmpty(); }

bool DocumentFiles::drop(const QMimeData* mime, std::optional<glm::vec3> centre) {
  const QStringList files = droppableFiles(mime);
  if (files.isEmpty() || m_busy) return false;
  // Meshes land where they were dropped in the view (at the target's depth);
  // a project opens instead of the document. The work runs after the drop
  // has been answered: the drag's source is not kept waiting on an import.
  QMetaObject::invokeMethod(
      this,
      [this, files, centre] {
        const auto project = std::find_if(files.begin(), files.end(), isProjectFile);
        if (project != files.end()) {
          open(*project);
          return;
        }
        for (const QString& file : files) importMesh(file, nullptr, centre);
      },
      Qt::QueuedConnection);
  return true;
}

void DocumentFiles::fillRecentMenu(QMenu* menu) {
  menu->clear();
  const QStringList files = settings::recentFiles();
  for (const QString& file : files) {
    QAction* a = menu->addAction(QFileInfo(file).fileName(), this, [this, file] { open(file); });
    a->setToolTip(file);
    a->setStatusTip(file);
    a->setEnabled(QFileInfo::exists(file));  // a missing one stays listed, greyed
  }
  if (files.isEmpty()) menu->addAction(tr("No recent files"))->setEnabled(false);
}

void DocumentFiles::fillBuiltinMenu(QMenu* menu) {
  for (const std::string& name : builtinSceneSpecs()) {
    const QString spec = QString("builtin:") + QString::fromStdString(name);
    menu->addAction(QString::fromStdString(name), this, [this, spec] { open(spec); });
  }
}

}  // namespace hgrid::studio
