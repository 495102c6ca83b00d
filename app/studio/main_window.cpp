#include "main_window.h"

#include <QAction>
#include <QAbstractButton>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QScopedValueRollback>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QUndoView>
#include <QDir>

#include <algorithm>
#include <filesystem>

#include <glm/geometric.hpp>

#include "autosaver.h"
#include "background_job.h"
#include "animation_controls.h"
#include "document_commands.h"
#include "io/image_io.h"
#include "io/import_worker.h"
#include "io/project_file.h"
#include "missing_mesh_notice.h"
#include "render/pinhole_camera.h"
#include "outliner_dock.h"
#include "preferences_dialog.h"
#include "project_watcher.h"
#include "property_panel.h"
#include "recovery_offer.h"
#include "scene/builtin_scenes.h"
#include "scene_loader.h"
#include "session_host.h"
#include "structure_comparison_dock.h"
#include "stats_dock.h"
#include "studio_settings.h"
#include "viewport_widget.h"

namespace hgrid::studio {

namespace {

constexpr std::size_t kOverlayCellCap = 1u << 16;  // cells per level the session sends for the voxel overlay

// The platform's keys for a standard action, or `fallback` where the
// platform has none (a bare X11 session has no Save As or Quit keys).
QList<QKeySequence> standardKeys(QKeySequence::StandardKey key, const QKeySequence& fallback) {
  QList<QKeySequence> keys = QKeySequence::keyBindings(key);
  if (keys.isEmpty()) keys.push_back(fallback);
  return keys;
}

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

RenderOptions studioRenderOptions() {
  RenderOptions options;
  options.spp = 16;
  return options;
}

const char* const kControls = R"(<h3>Mouse</h3>
<table>
<tr><td><b>Left click</b></td><td>select the object under the mouse</td></tr>
<tr><td><b>Ctrl / Shift + left click</b></td><td>add to or remove from the selection</td></tr>
<tr><td><b>Left drag on an object</b></td><td>move the selection in the plane through the picked point, parallel to the image</td></tr>
<tr><td><b>Left drag on a gizmo handle</b></td><td>move the selection along that axis (red x, green y, blue z)</td></tr>
<tr><td><b>Shift + left drag on the gizmo centre</b></td><td>scale the selection</td></tr>
<tr><td><b>Middle drag</b> or <b>Alt + left drag</b></td><td>orbit about the target</td></tr>
<tr><td><b>Shift + middle drag</b> or <b>Alt + middle drag</b></td><td>pan</td></tr>
<tr><td><b>Wheel</b>, <b>Ctrl + middle drag</b> or <b>Alt + right drag</b></td><td>dolly</td></tr>
</table>
<h3>Keys (in the viewport)</h3>
<table>
<tr><td><b>F</b></td><td>frame the selection</td></tr>
<tr><td><b>Home</b></td><td>frame the whole scene</td></tr>
<tr><td><b>S</b></td><td>scale the selection with the mouse; click to keep, Esc or right click to cancel</td></tr>
<tr><td><b>Delete</b></td><td>delete the selection</td></tr>
<tr><td><b>Esc</b></td><td>cancel a drag</td></tr>
<tr><td><b>Space</b></td><td>play or pause the motion paths (the document keeps the authored positions)</td></tr>
</table>
<p>Moving the camera is not an undo step; every change of the scene is.</p>)";

}  // namespace

MainWindow::MainWindow(Scene scene, QString filePath, QWidget* parent) : QMainWindow(parent) {
  setObjectName("mainWindow");
  setAcceptDrops(true);
  m_preferences = settings::preferences();
  m_document = std::make_unique<SceneDocument>(std::move(scene), std::move(filePath));
  m_document->setRenderOptions(studioRenderOptions());
  m_document->setPreviews(m_preferences.previews);
  startSession();
  m_document->setPoster([this](Edit edit) { m_host->post(std::move(edit)); });
  m_autosaver = std::make_unique<Autosaver>(*m_document);
  m_autosaver->setIntervalSeconds(m_preferences.autosaveSeconds);
  m_watcher = new ProjectWatcher(this);
  m_watcher->watch(m_document->filePath());

  m_viewport = new ViewportWidget(this);
  setCentralWidget(m_viewport);
  m_viewport->setScene(&m_document->scene());
  m_viewport->setPickFunction([this](edit::Pick pick) { m_host->pick(std::move(pick)); });
  m_outliner = new OutlinerDock(this);
  addDockWidget(Qt::LeftDockWidgetArea, m_outliner);
  m_outliner->model()->setScene(&m_document->scene());
  m_panel = new PropertyPanel(this);
  addDockWidget(Qt::RightDockWidgetArea, m_panel);
  m_panel->setScene(&m_document->scene(), &m_document->renderOptions());

  m_history = new QDockWidget(tr("History"), this);
  m_history->setObjectName("historyDock");
  auto* history = new QUndoView(m_document->undoStack(), m_history);
  history->setEmptyLabel(tr("<opened>"));
  m_history->setWidget(history);
  addDockWidget(Qt::RightDockWidgetArea, m_history);
  m_comparison = new StructureComparisonDock(
      [this] { return comparisonRequestOf(*m_document, m_host->latestFrame().get()); }, this);
  addDockWidget(Qt::BottomDockWidgetArea, m_comparison);
  m_comparison->hide();  // Tools > Compare Structures… shows it
  m_stats = new StatsDock(this);
  m_stats->setScene(&m_document->scene());
  m_stats->setSampleSource([this](std::uint64_t after) { return m_host->session().samplesSince(after); });
  addDockWidget(Qt::BottomDockWidgetArea, m_stats);
  m_stats->hide();  // the View menu and the toolbar show it; the saved layout may too
  m_animation = new AnimationControls(*m_document, [this](Edit edit) { m_host->post(std::move(edit)); }, this);
  m_viewport->addAction(m_animation->playAction());  // Space plays in the viewport

  m_status = new QLabel(this);
  m_status->setObjectName("statusText");
  m_error = new QLabel(this);
  m_error->setObjectName("statusError");
  m_error->setStyleSheet("color: #d04040;");
  statusBar()->addWidget(m_status, 1);
  statusBar()->addPermanentWidget(m_error);
  m_missingMeshes = new MissingMeshNotice(this);
  statusBar()->addPermanentWidget(m_missingMeshes);
  m_missingMeshes->refresh(m_document->scene());

  createActions();
  createMenus();
  connectDocument();
  resize(1280, 800);
  resizeDocks({m_outliner, m_panel}, {300, 380}, Qt::Horizontal);
  resizeDocks({m_panel, m_history}, {560, 160}, Qt::Vertical);
  restoreGeometry(settings::windowGeometry());  // the last session's size and dock layout, if any
  restoreState(settings::windowState());
  updateTitle();
  updateOverlays();
}

MainWindow::~MainWindow() {
  // The worker stops first; then the widgets go while the document they read
  // is still whole (a field losing focus may still commit an edit), and the
  // document's last signals (the undo stack's, as it is cleared) find nobody.
  // The autosaver goes first of all, so that the undo stack's last signals
  // do not remove a recovery file (only an accepted close does).
  m_autosaver.reset();
  m_document->setPoster({});
  delete m_comparison;  // cancels and joins a comparison running
  m_host.reset();
  delete m_stats;  // its timer asks the session for figures
  delete m_history;
  delete m_panel;
  delete m_outliner;
  delete m_viewport;
  m_document->disconnect(this);
}

QAction* MainWindow::action(const QString& name) const {
  const auto it = m_actions.find(name);
  return it == m_actions.end() ? nullptr : it->second;
}

void MainWindow::startSession() {
  // Made before the old one goes: if it cannot start, the old one renders on.
  auto host = std::make_unique<SessionHost>(m_document->scene(), m_document->sessionRenderOptions(),
                                            m_preferences.threads);
  m_host = std::move(host);
  m_host->post(edit::SetOverlay{true, kOverlayCellCap});
  const ObjectIds& selection = m_document->selection();
  if (!selection.empty()) m_host->post(edit::Select{selection.front()});
  connect(m_host.get(), &SessionHost::frameReady, this, &MainWindow::onFrame);
  if (m_stats) m_stats->sessionRestarted();
  if (m_animation && m_animation->playAction()->isChecked()) m_host->post(edit::SetPlaying{true});  // plays on
}

void MainWindow::setPreferences(const settings::Preferences& preferences) {
  const bool restart = preferences.threads != m_preferences.threads;
  m_preferences = preferences;
  settings::setPreferences(preferences);
  m_autosaver->setIntervalSeconds(preferences.autosaveSeconds);
  m_document->setPreviews(preferences.previews);
  if (!restart) return;
  try {
    startSession();
  } catch (const std::exception& e) {
    m_error->setText(tr("The render could not restart on %1 threads: %2").arg(preferences.threads).arg(e.what()));
  }
}

bool MainWindow::refuseWhileBusy(QString* error) {
  const QString why = tr("A file is being read; wait for it or cancel it first");
  if (error) *error = why;
  m_error->setText(why);
  return false;
}

void MainWindow::showPreferences() {
  PreferencesDialog dialog(m_preferences, this);
  if (dialog.exec() == QDialog::Accepted) setPreferences(dialog.preferences());
}

void MainWindow::createActions() {
  const auto make = [this](const QString& name, const QString& text, auto slot, QList<QKeySequence> shortcuts = {}) {
    auto* a = new QAction(text, this);
    a->setObjectName(name);
    a->setShortcuts(shortcuts);
    connect(a, &QAction::triggered, this, slot);
    m_actions[name] = a;
    return a;
  };
  make(
      "new", tr("&New"),
      [this] {
        if (m_busy || !maybeSave()) return;
        Scene scene{.name = "untitled"};
        scene.settings.accel = m_preferences.defaultStructure;
        m_document->replace(std::move(scene), {});
      },
      standardKeys(QKeySequence::New, QKeySequence(Qt::CTRL | Qt::Key_N)));
  make(
      "open", tr("&Open…"),
      [this] {
        const QString file = QFileDialog::getOpenFileName(
            this, tr("Open"), settings::lastFolder("open"),
            tr("Projects and meshes (*.hgrid *.obj *.ply *.stl *.off *.gltf *.glb *.fbx);;All files (*)"));
        if (file.isEmpty()) return;
        settings::setLastFolder("open", file);
        openScene(file);
      },
      standardKeys(QKeySequence::Open, QKeySequence(Qt::CTRL | Qt::Key_O)));
  make(
      "save", tr("&Save"), [this] { save(); }, standardKeys(QKeySequence::Save, QKeySequence(Qt::CTRL | Qt::Key_S)));
  make(
      "saveAs", tr("Save &As…"), [this] { saveAs(); },
      standardKeys(QKeySequence::SaveAs, QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S)));
  const auto chooseMesh = [this] {
    const QString file =
        QFileDialog::getOpenFileName(this, tr("Import Mesh"), settings::lastFolder("import"),
                                     tr("Meshes (*.obj *.ply *.stl *.off *.gltf *.glb *.fbx);;All files (*)"));
    if (file.isEmpty()) return;
    settings::setLastFolder("import", file);
    importMesh(file);
  };
  make("importMesh", tr("&Import Mesh…"), chooseMesh);
  make("addMesh", tr("&Mesh File as One Instance…"), chooseMesh);
  make("exportImage", tr("&Export Image…"), [this] { exportImage(); });
  make(
      "preferences", tr("&Preferences…"), [this] { showPreferences(); },
      standardKeys(QKeySequence::Preferences, QKeySequence(Qt::CTRL | Qt::Key_Comma)));
  make(
      "quit", tr("&Quit"), [this] { close(); }, standardKeys(QKeySequence::Quit, QKeySequence(Qt::CTRL | Qt::Key_Q)));

  QAction* undo = m_document->undoStack()->createUndoAction(this, tr("&Undo"));
  undo->setObjectName("undo");
  undo->setShortcuts(standardKeys(QKeySequence::Undo, QKeySequence(Qt::CTRL | Qt::Key_Z)));
  m_actions["undo"] = undo;
  QAction* redo = m_document->undoStack()->createRedoAction(this, tr("&Redo"));
  redo->setObjectName("redo");
  redo->setShortcuts(standardKeys(QKeySequence::Redo, QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)));
  m_actions["redo"] = redo;
  make(
      "delete", tr("&Delete"), [this] { pushDelete(*m_document, m_document->selection()); },
      standardKeys(QKeySequence::Delete, QKeySequence(Qt::Key_Delete)))
      ->setShortcutContext(Qt::WidgetWithChildrenShortcut);  // the viewport and outliner take Delete themselves
  make(
      "selectAll", tr("Select &All"),
      [this] {
        ObjectIds all;
        for (const SceneObject& o : m_document->scene().objects) all.push_back(o.id);
        m_document->setSelection(all);
      },
      standardKeys(QKeySequence::SelectAll, QKeySequence(Qt::CTRL | Qt::Key_A)));
  make("duplicate", tr("D&uplicate"), [this] { pushDuplicate(*m_document, m_document->selection()); },
       {QKeySequence(Qt::SHIFT | Qt::Key_D)});

  make("addSphere", tr("&Sphere"), [this] { addPrimitive(ShapeKind::Sphere); });
  make("addTriangle", tr("&Triangle"), [this] { addPrimitive(ShapeKind::Triangle); });

  const auto toggle = [this](const QString& name, const QString& text, bool on) {
    auto* a = new QAction(text, this);
    a->setObjectName(name);
    a->setCheckable(true);
    a->setChecked(QSettings().value("overlays/" + name, on).toBool());
    connect(a, &QAction::toggled, this, [this, name](bool checked) {
      QSettings().setValue("overlays/" + name, checked);
      updateOverlays();
    });
    m_actions[name] = a;
  };
  toggle("overlayPhysical", tr("&Physical Box"), true);
  toggle("overlayLogical", tr("&Logical Box"), true);
  toggle("overlayVoxels", tr("&Voxels"), false);
  toggle("overlaySelectedCells", tr("&Cells of the Selection"), true);
  toggle("overlayCost", tr("Traversal &Cost Heat Map"), false);

  for (QAction* a : {m_animation->playAction(), m_animation->rewindAction()}) m_actions[a->objectName()] = a;
  make(
      "controls", tr("&Controls"), [this] { showControls(); },
      standardKeys(QKeySequence::HelpContents, QKeySequence(Qt::Key_F1)));
  make("compareStructures", tr("Compare &Structures…"), [this] {
    m_comparison->show();
    m_comparison->raise();
    m_comparison->run();
  });
  make("about", tr("&About HGrid Studio"), [this] {
    QMessageBox::about(this, tr("About HGrid Studio"),
                       tr("<b>HGrid Studio</b><p>A scene editor whose viewport is a progressive CPU ray tracer on "
                          "the dynamic acceleration structures of Reinhard, Smits and Hansen, <i>Dynamic "
                          "Acceleration Structures for Interactive Ray Tracing</i> (EGWR 2000).</p>"));
  });
}

void MainWindow::createMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  for (const char* name : {"new", "open"}) file->addAction(action(name));
  m_recentMenu = file->addMenu(tr("Open &Recent"));
  m_recentMenu->setObjectName("recentMenu");
  connect(m_recentMenu, &QMenu::aboutToShow, this, &MainWindow::rebuildRecentMenu);
  rebuildRecentMenu();
  for (const char* name : {"save", "saveAs"}) file->addAction(action(name));
  file->addSeparator();
  file->addAction(action("importMesh"));
  file->addAction(action("exportImage"));
  file->addSeparator();
  file->addAction(action("quit"));

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  for (const char* name : {"undo", "redo"}) edit->addAction(action(name));
  edit->addSeparator();
  for (const char* name : {"delete", "selectAll", "duplicate"}) edit->addAction(action(name));
  edit->addSeparator();
  edit->addAction(action("preferences"));

  QMenu* add = menuBar()->addMenu(tr("&Add"));
  add->addAction(action("addSphere"));
  add->addAction(action("addTriangle"));
  add->addAction(action("addMesh"));
  QMenu* builtins = add->addMenu(tr("&Built-in Scene"));
  for (const std::string& name : builtinSceneSpecs()) {
    const QString spec = QString("builtin:") + QString::fromStdString(name);
    builtins->addAction(QString::fromStdString(name), this, [this, spec] { openScene(spec); });
  }

  QMenu* view = menuBar()->addMenu(tr("&View"));
  QToolBar* overlays = addToolBar(tr("Overlays"));
  overlays->setObjectName("overlayToolbar");
  for (const char* name :
       {"overlayPhysical", "overlayLogical", "overlayVoxels", "overlaySelectedCells", "overlayCost"}) {
    view->addAction(action(name));
    overlays->addAction(action(name));
  }
  overlays->addSeparator();
  overlays->addAction(m_stats->toggleViewAction());
  m_levelMenu = view->addMenu(tr("Voxel &Level"));
  m_levelGroup = new QActionGroup(this);
  rebuildLevelMenu(0);
  view->addSeparator();
  view->addAction(m_outliner->toggleViewAction());
  view->addAction(m_panel->toggleViewAction());
  view->addAction(m_history->toggleViewAction());
  view->addAction(overlays->toggleViewAction());
  view->addAction(m_stats->toggleViewAction());
  view->addSeparator();
  QToolBar* animation = addToolBar(tr("Animation"));
  animation->setObjectName("animationToolbar");
  for (const char* name : {"playAnimation", "rewindAnimation"}) {
    view->addAction(action(name));
    animation->addAction(action(name));
  }
  animation->addWidget(m_animation->timeLabel());
  view->addAction(animation->toggleViewAction());

  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  tools->addAction(action("compareStructures"));

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(action("controls"));
  help->addAction(action("about"));
}

void MainWindow::rebuildLevelMenu(int levels) {
  if (levels == m_levelCount) return;
  m_levelCount = levels;
  const int chosen = QSettings().value("overlays/voxelLevel", -1).toInt();
  m_levelMenu->clear();
  for (QAction* a : m_levelGroup->actions()) m_levelGroup->removeAction(a);
  const auto addLevel = [&](int level, const QString& text) {
    QAction* a = m_levelMenu->addAction(text);
    a->setCheckable(true);
    a->setData(level);
    a->setChecked(level == chosen || (level == -1 && chosen >= levels));
    m_levelGroup->addAction(a);
    connect(a, &QAction::triggered, this, [this, level] {
      QSettings().setValue("overlays/voxelLevel", level);
      updateOverlays();
    });
  };
  addLevel(-1, tr("All Levels"));
  for (int level = 0; level < levels; ++level)
    addLevel(level, level == 0 ? tr("Level 0 (leaves)") : tr("Level %1").arg(level));
}

void MainWindow::updateOverlays() {
  OverlayOptions o;
  o.physicalBox = action("overlayPhysical")->isChecked();
  o.logicalBox = action("overlayLogical")->isChecked();
  o.voxels = action("overlayVoxels")->isChecked();
  o.selectedCells = action("overlaySelectedCells")->isChecked();
  o.costHeatMap = action("overlayCost")->isChecked();
  const int level = QSettings().value("overlays/voxelLevel", -1).toInt();
  o.voxelLevel = level < m_levelCount ? level : -1;
  m_viewport->setOverlayOptions(o);
  m_document->setCostView(o.costHeatMap);
}

void MainWindow::connectDocument() {
  SceneDocument* doc = m_document.get();
  connect(doc, &SceneDocument::changed, this, &MainWindow::onDocumentChanged);
  connect(doc, &SceneDocument::selectionChanged, this, &MainWindow::onSelectionChanged);
  connect(doc, &SceneDocument::modifiedChanged, this, &MainWindow::updateTitle);
  connect(doc, &SceneDocument::filePathChanged, this, &MainWindow::updateTitle);
  connect(doc, &SceneDocument::editRefused, this, [this](const QString& why) { m_error->setText(why); });
  connect(m_autosaver.get(), &Autosaver::failed, this, [this](const QString& why) { m_error->setText(why); });
  connect(m_watcher, &ProjectWatcher::changedOnDisk, this, &MainWindow::onProjectChangedOnDisk);
  connect(m_watcher, &ProjectWatcher::removedFromDisk, this, [this](const QString& file) {
    m_error->setText(tr("%1 was removed from disk; Save writes it again").arg(QFileInfo(file).fileName()));
    m_document->markModified();
  });
  connect(doc, &SceneDocument::filePathChanged, m_watcher, &ProjectWatcher::watch);

  connect(m_viewport, &ViewportWidget::renderSizeWanted, this,
          [doc](QSize size) { doc->setRenderSize(size.width(), size.height()); });
  connect(m_viewport, &ViewportWidget::cameraChanged, doc, &SceneDocument::setCamera);
  connect(m_viewport, &ViewportWidget::selectionRequested, doc, &SceneDocument::setSelection);
  connect(m_viewport, &ViewportWidget::transformsRequested, this,
          [doc](const ObjectTransforms& t, quint64 interaction) { pushTransforms(*doc, t, interaction); });
  connect(m_viewport, &ViewportWidget::deleteRequested, this, [doc] { pushDelete(*doc, doc->selection()); });

  connect(m_outliner, &OutlinerDock::selectionRequested, doc, &SceneDocument::setSelection);
  connect(m_outliner, &OutlinerDock::deleteRequested, this, [doc] { pushDelete(*doc, doc->selection()); });
  connect(m_outliner->model(), &OutlinerModel::renameRequested, this,
          [doc](SceneObjectId id, const QString& name) { pushRename(*doc, id, name); });

  connect(m_panel, &PropertyPanel::transformsRequested, this,
          [doc](const ObjectTransforms& t, quint64 interaction) { pushTransforms(*doc, t, interaction); });
  connect(m_panel, &PropertyPanel::renameRequested, this,
          [doc](SceneObjectId id, const QString& name) { pushRename(*doc, id, name); });
  connect(m_panel, &PropertyPanel::materialRequested, this,
          [doc](std::uint32_t index, const Material& m, quint64 interaction) {
            pushMaterial(*doc, index, m, interaction);
          });
  connect(m_panel, &PropertyPanel::settingsRequested, this, [doc](const SceneSettings& s) { pushSettings(*doc, s); });
  connect(m_panel, &PropertyPanel::renderOptionsRequested, this,
          [doc](const RenderOptions& o, quint64 interaction) { pushRenderOptions(*doc, o, interaction); });
  connect(m_panel, &PropertyPanel::fieldOfViewRequested, this,
          [doc](float fov, quint64 interaction) { pushFieldOfView(*doc, fov, interaction); });
  connect(m_panel, &PropertyPanel::refused, this, [this](const QString& why) { m_error->setText(why); });
}

void MainWindow::onDocumentChanged(const DocumentChange& change) {
  using Kind = DocumentChange::Kind;
  switch (change.kind) {
    case Kind::Reset:
      m_viewport->setScene(&m_document->scene());  // a drag or a pick of the old scene is dropped
      m_stats->setScene(&m_document->scene());
      [[fallthrough]];
    case Kind::Objects:
      m_outliner->model()->setScene(&m_document->scene());
      m_outliner->setSelection(m_document->selection());
      m_missingMeshes->refresh(m_document->scene());
      break;
    case Kind::ObjectData:
      m_outliner->model()->objectsChanged(change.ids);
      break;
    case Kind::Settings:
      m_stats->setScene(&m_document->scene());  // the structure and its threshold
      break;
    default:
      break;
  }
  m_panel->refresh();
  m_viewport->update();
  m_error->clear();
}

void MainWindow::onSelectionChanged(const ObjectIds& ids) {
  m_viewport->setSelection(ids);
  m_outliner->setSelection(ids);
  m_panel->setSelection(ids);
}

void MainWindow::onFrame(const std::shared_ptr<const Frame>& frame) {
  m_viewport->showFrame(frame);
  m_stats->showFrame(frame);
  m_animation->showFrame(*frame);
  const SessionStats& s = frame->stats;
  // A frame without a pass or without a new edit keeps the last figures.
  if (s.rays > 0) m_lastMrays = s.mraysPerSecond;
  if (s.editLatencyMs > 0.0) m_lastLatencyMs = s.editLatencyMs;
  const QString structure = QString::fromUtf8(accelName(m_document->scene().settings.accel).data());
  QString text = tr("%1 spp%2 · %3 Mrays/s · edit latency %4 ms · %5 · %6 objects · rebuilds %7")
                     .arg(frame->samplesPerPixel)
                     .arg(frame->blockSize > 1 ? tr(" (preview 1/%1)").arg(frame->blockSize) : QString())
                     .arg(m_lastMrays, 0, 'f', 1)
                     .arg(m_lastLatencyMs, 0, 'f', 1)
                     .arg(structure)
                     .arg(s.objects)
                     .arg(s.rebuilds);
  if (s.rebuildRunning) text += tr(" (rebuilding)");
  m_status->setText(text);
  if (!frame->error.empty()) m_error->setText(QString::fromStdString(frame->error));
  if (frame->overlay) rebuildLevelMenu(int(frame->overlay->levels.size()));
}

void MainWindow::updateTitle() {
  setWindowTitle(tr("%1[*] — HGrid Studio").arg(m_document->displayName()));
  setWindowModified(m_document->isModified());
}

bool MainWindow::maybeSave() {
  if (!m_document->isModified()) return true;
  const auto answer = QMessageBox::warning(
      this, tr("Unsaved changes"), tr("'%1' has unsaved changes. Save them?").arg(m_document->displayName()),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Save) return save();
  return answer == QMessageBox::Discard;
}

bool MainWindow::openScene(const QString& spec, QString* error) { return loadScene(spec, error, true); }

bool MainWindow::loadScene(const QString& spec, QString* error, bool askAboutChanges) {
  if (m_busy) return refuseWhileBusy(error);
  const QScopedValueRollback<bool> busy(m_busy, true);
  const std::string path = spec.toStdString();
  cli::EditableScene loaded;
  const JobOutcome outcome =
      runInBackground(this, tr("Opening %1…").arg(QFileInfo(spec).fileName()), [&](const JobProgress&) {
        loaded = cli::loadSceneForEditing(path, m_importWorker);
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
      QMessageBox::critical(this, tr("Cannot open"), tr("Cannot open %1:\n%2").arg(spec, why));
    return false;
  }
  if (askAboutChanges && !maybeSave()) return false;
  if (cli::isMeshFileSpec(path)) loaded.scene.settings.accel = m_preferences.defaultStructure;
  m_document->replace(std::move(loaded.scene), isProjectFile(spec) ? QFileInfo(spec).absoluteFilePath() : QString());
  if (!spec.startsWith("builtin:")) settings::addRecentFile(spec);
  m_missingMeshes->showWarnings(spec, loaded.warnings);
  return true;
}

bool MainWindow::recover(Leftover& leftover, QString* error) {
  if (m_busy) return refuseWhileBusy(error);
  const QScopedValueRollback<bool> busy(m_busy, true);
  LoadedProject loaded;
  const JobOutcome outcome =
      runInBackground(this, tr("Recovering %1…").arg(leftover.info.displayName), [&](const JobProgress&) {
        loaded = loadRecoveredScene(leftover.info, m_importWorker);
        ObjectPositions check(loaded.scene);
      });
  if (!outcome.succeeded()) {
    const QString why = outcome.error ? errorMessage(outcome.error) : tr("cancelled");
    if (error)
      *error = why;
    else if (outcome.error)
      QMessageBox::critical(this, tr("Cannot recover"), why);
    return false;
  }
  if (!maybeSave()) return false;
  m_document->replace(std::move(loaded.scene), leftover.info.originalPath);
  m_document->markModified();  // it differs from its file, if it has one
  m_autosaver->adopt(leftover.info, std::move(leftover.lock));
  m_missingMeshes->showWarnings(leftover.info.displayName, loaded.warnings);
  return true;
}

void MainWindow::onProjectChangedOnDisk(const QString& file) {
  if (m_busy) {  // asked once the file being read is in
    QTimer::singleShot(250, this, [this, file] { onProjectChangedOnDisk(file); });
    return;
  }
  QMessageBox box(QMessageBox::Question, tr("Changed on disk"), QString(), QMessageBox::Yes | QMessageBox::No, this);
  box.setText(m_document->isModified()
                  ? tr("'%1' was changed on disk. Reload it and lose your unsaved changes?").arg(QFileInfo(file).fileName())
                  : tr("'%1' was changed on disk. Reload it?").arg(QFileInfo(file).fileName()));
  box.setInformativeText(file);
  box.button(QMessageBox::Yes)->setText(tr("&Reload"));
  box.button(QMessageBox::No)->setText(tr("&Keep Mine"));
  box.setDefaultButton(m_document->isModified() ? QMessageBox::No : QMessageBox::Yes);
  // Kept (or a reload that fails): the document differs from the file now.
  if (box.exec() != QMessageBox::Yes || !loadScene(file, nullptr, false)) m_document->markModified();
}

bool MainWindow::importMesh(const QString& file, QString* error, std::optional<glm::vec3> centre) {
  if (m_busy) return refuseWhileBusy(error);
  const QScopedValueRollback<bool> busy(m_busy, true);
  const std::filesystem::path path = std::filesystem::absolute(file.toStdString());
  MeshResource mesh;
  const JobOutcome outcome =
      runInBackground(this, tr("Importing %1…").arg(QFileInfo(file).fileName()), [&](const JobProgress& progress) {
        ImportOptions options;
        options.progress = progress;
        options.worker = m_importWorker;
        mesh = {path.filename().string(), path.string(),
                std::make_shared<const MeshBlas>(flattenImport(importScene(path, options)))};
      });
  if (!outcome.succeeded()) {
    const QString why = outcome.error ? errorMessage(outcome.error) : tr("Importing %1 was cancelled").arg(file);
    if (error)
      *error = why;
    else if (outcome.error)
      QMessageBox::critical(this, tr("Cannot import"), why);
    return false;
  }
  // Centred where asked (else on the camera's target), its diagonal half the
  // distance from the camera to the target.
  const Camera& camera = m_document->scene().camera;
  const Aabb bounds = mesh.blas->bounds();
  const float scale = 0.5f * glm::length(camera.at - camera.from) / std::max(bounds.diagonal(), 1e-6f);
  Transform transform;
  transform.scale = glm::vec3(scale);
  transform.translation = centre.value_or(camera.at) - scale * bounds.center();
  pushMeshInstance(*m_document, std::move(mesh), transform);
  return true;
}

bool MainWindow::save() { return m_document->filePath().isEmpty() ? saveAs() : saveTo(m_document->filePath()); }

bool MainWindow::saveTo(const QString& file) {
  try {
    m_document->saveAs(file);
    m_watcher->acknowledge();  // our own bytes: not a change on disk
    settings::addRecentFile(file);
    return true;
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Cannot save"), QString::fromUtf8(e.what()));
    return false;
  }
}

bool MainWindow::saveAs() {
  QString file =
      QFileDialog::getSaveFileName(this, tr("Save As"),
                                   QDir(settings::lastFolder("save")).filePath(suggestedFileName(*m_document, ".hgrid")),
                                   tr("HGrid projects (*.hgrid)"));
  if (file.isEmpty()) return false;
  if (!file.endsWith(".hgrid", Qt::CaseInsensitive)) file += ".hgrid";
  settings::setLastFolder("save", file);
  return saveTo(file);
}

void MainWindow::exportImage() {
  const auto frame = m_host->latestFrame();
  if (!frame) return;
  const QString file =
      QFileDialog::getSaveFileName(this, tr("Export Image"),
                                   QDir(settings::lastFolder("export")).filePath(suggestedFileName(*m_document, ".png")),
                                   tr("PNG image (*.png);;Float image (*.pfm)"));
  if (file.isEmpty()) return;
  try {
    writeImage(file.toStdString(), frame->image);
    settings::setLastFolder("export", file);
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Cannot export"), QString::fromUtf8(e.what()));
  }
}

void MainWindow::addPrimitive(ShapeKind kind) {
  // At the camera's target, sized to a tenth of the view's distance.
  const Camera& camera = m_document->scene().camera;
  const float size = 0.1f * glm::length(camera.at - camera.from);
  SceneObject o;
  o.kind = kind;
  o.transform.translation = camera.at;
  if (kind == ShapeKind::Sphere) {
    o.name = "sphere";
    o.transform.scale = glm::vec3(size);
  } else {
    o.name = "triangle";  // facing the camera
    const PinholeCamera view(camera, 1, 1);
    o.vertices[0] = size * (-view.right() - 0.5f * view.up());
    o.vertices[1] = size * (view.right() - 0.5f * view.up());
    o.vertices[2] = size * view.up();
  }
  pushAdd(*m_document, {o}, kind == ShapeKind::Sphere ? tr("Add sphere") : tr("Add triangle"));
}

void MainWindow::showControls() {
  QMessageBox box(this);
  box.setWindowTitle(tr("Controls"));
  box.setTextFormat(Qt::RichText);
  box.setText(kControls);
  box.exec();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (m_busy || !maybeSave()) {  // busy: the progress dialog's Cancel comes first
    event->ignore();
    return;
  }
  settings::setWindowLayout(saveGeometry(), saveState());
  m_autosaver->closedCleanly();
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (!droppableFiles(event->mimeData()).isEmpty()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const QStringList files = droppableFiles(event->mimeData());
  if (files.isEmpty() || m_busy) return;
  event->acceptProposedAction();
  // Meshes land where they were dropped in the view (at the target's depth);
  // a project opens instead of the document. The work runs after the drop
  // has been answered: the drag's source is not kept waiting on an import.
  const QPointF at = m_viewport->mapFrom(this, event->position());
  const std::optional<glm::vec3> centre =
      m_viewport->rect().contains(at.toPoint()) ? m_viewport->pointAtTargetDepth(at) : std::nullopt;
  QMetaObject::invokeMethod(
      this,
      [this, files, centre] {
        const auto project = std::find_if(files.begin(), files.end(), isProjectFile);
        if (project != files.end()) {
          openScene(*project);
          return;
        }
        for (const QString& file : files) importMesh(file, nullptr, centre);
      },
      Qt::QueuedConnection);
}

void MainWindow::rebuildRecentMenu() {
  m_recentMenu->clear();
  const QStringList files = settings::recentFiles();
  for (const QString& file : files) {
    QAction* a = m_recentMenu->addAction(QFileInfo(file).fileName(), this, [this, file] { openScene(file); });
    a->setToolTip(file);
    a->setStatusTip(file);
    a->setEnabled(QFileInfo::exists(file));  // a missing one stays listed, greyed
  }
  if (files.isEmpty()) m_recentMenu->addAction(tr("No recent files"))->setEnabled(false);
}

}  // namespace hgrid::studio
