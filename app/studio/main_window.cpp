#include "main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoStack>
#include <QUndoView>

#include <initializer_list>

#include "animation_controls.h"
#include "autosaver.h"
#include "document_commands.h"
#include "document_files.h"
#include "missing_mesh_notice.h"
#include "outliner_dock.h"
#include "overlay_actions.h"
#include "preferences_dialog.h"
#include "property_panel.h"
#include "session_host.h"
#include "stats_dock.h"
#include "status_line.h"
#include "structure_comparison_dock.h"
#include "viewport_controls.h"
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

RenderOptions studioRenderOptions() { return RenderOptions{.spp = 16}; }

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

  createDocks();
  m_status = new StatusLine(statusBar());
  m_missingMeshes = new MissingMeshNotice(this);
  statusBar()->addPermanentWidget(m_missingMeshes);
  m_missingMeshes->refresh(m_document->scene());
  m_files = new DocumentFiles(*m_document, *m_autosaver, *m_missingMeshes, m_preferences, this);
  m_overlays = new OverlayActions(this);

  createActions();
  createMenus();
  connectDocument();
  resize(1280, 800);
  resizeDocks({m_outliner, m_panel}, {300, 380}, Qt::Horizontal);
  resizeDocks({m_panel, m_history}, {560, 160}, Qt::Vertical);
  restoreGeometry(settings::windowGeometry());  // the last session's size and dock layout, if any
  restoreState(settings::windowState());
  updateTitle();
  m_viewport->setOverlayOptions(m_overlays->options());
  m_document->setCostView(m_overlays->options().costHeatMap);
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

void MainWindow::createDocks() {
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
    m_status->showError(tr("The render could not restart on %1 threads: %2").arg(preferences.threads).arg(e.what()));
  }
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
  DocumentFiles* files = m_files;
  make("new", tr("&New"), [files] { files->newScene(); }, standardKeys(QKeySequence::New, Qt::CTRL | Qt::Key_N));
  make("open", tr("&Open…"), [files] { files->chooseAndOpen(); },
       standardKeys(QKeySequence::Open, Qt::CTRL | Qt::Key_O));
  make("save", tr("&Save"), [files] { files->save(); }, standardKeys(QKeySequence::Save, Qt::CTRL | Qt::Key_S));
  make("saveAs", tr("Save &As…"), [files] { files->saveAs(); },
       standardKeys(QKeySequence::SaveAs, Qt::CTRL | Qt::SHIFT | Qt::Key_S));
  make("importMesh", tr("&Import Mesh…"), [files] { files->chooseAndImport(); });
  make("addMesh", tr("&Mesh File as One Instance…"), [files] { files->chooseAndImport(); });
  make("exportImage", tr("&Export Image…"), [this] { m_files->exportImage(m_host->latestFrame()); });
  make("preferences", tr("&Preferences…"), [this] { showPreferences(); },
       standardKeys(QKeySequence::Preferences, Qt::CTRL | Qt::Key_Comma));
  make("quit", tr("&Quit"), [this] { close(); }, standardKeys(QKeySequence::Quit, Qt::CTRL | Qt::Key_Q));

  const auto adopt = [this](QAction* a, const QString& name, const QList<QKeySequence>& shortcuts) {
    a->setObjectName(name);
    a->setShortcuts(shortcuts);
    m_actions[name] = a;
  };
  QUndoStack* stack = m_document->undoStack();
  adopt(stack->createUndoAction(this, tr("&Undo")), "undo", standardKeys(QKeySequence::Undo, Qt::CTRL | Qt::Key_Z));
  adopt(stack->createRedoAction(this, tr("&Redo")), "redo",
        standardKeys(QKeySequence::Redo, Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
  SceneDocument* doc = m_document.get();
  make("delete", tr("&Delete"), [doc] { pushDelete(*doc, doc->selection()); },
       standardKeys(QKeySequence::Delete, Qt::Key_Delete))
      ->setShortcutContext(Qt::WidgetWithChildrenShortcut);  // the viewport and outliner take Delete themselves
  make("selectAll", tr("Select &All"), [doc] { doc->selectAll(); },
       standardKeys(QKeySequence::SelectAll, Qt::CTRL | Qt::Key_A));
  make("duplicate", tr("D&uplicate"), [doc] { pushDuplicate(*doc, doc->selection()); },
       {QKeySequence(Qt::SHIFT | Qt::Key_D)});

  make("addSphere", tr("&Sphere"), [doc] { pushPrimitive(*doc, ShapeKind::Sphere); });
  make("addTriangle", tr("&Triangle"), [doc] { pushPrimitive(*doc, ShapeKind::Triangle); });

  for (QAction* a : m_overlays->toggles()) m_actions[a->objectName()] = a;
  for (QAction* a : {m_animation->playAction(), m_animation->rewindAction()}) m_actions[a->objectName()] = a;
  make("controls", tr("&Controls"), [this] { showControlsDialog(this); },
       standardKeys(QKeySequence::HelpContents, Qt::Key_F1));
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
  // The actions named, in order; an empty name is a separator.
  const auto fill = [this](QMenu* menu, std::initializer_list<const char*> names) {
    for (const char* name : names)
      if (*name)
        menu->addAction(action(name));
      else
        menu->addSeparator();
  };
  QMenu* file = menuBar()->addMenu(tr("&File"));
  fill(file, {"new", "open"});
  QMenu* recent = file->addMenu(tr("Open &Recent"));
  recent->setObjectName("recentMenu");
  connect(recent, &QMenu::aboutToShow, m_files, [this, recent] { m_files->fillRecentMenu(recent); });
  m_files->fillRecentMenu(recent);
  fill(file, {"save", "saveAs", "", "importMesh", "exportImage", "", "quit"});
  fill(menuBar()->addMenu(tr("&Edit")), {"undo", "redo", "", "delete", "selectAll", "duplicate", "", "preferences"});
  QMenu* add = menuBar()->addMenu(tr("&Add"));
  fill(add, {"addSphere", "addTriangle", "addMesh"});
  m_files->fillBuiltinMenu(add->addMenu(tr("&Built-in Scene")));

  QMenu* view = menuBar()->addMenu(tr("&View"));
  QToolBar* overlays = addToolBar(tr("Overlays"));
  overlays->setObjectName("overlayToolbar");
  view->addActions(m_overlays->toggles());
  overlays->addActions(m_overlays->toggles());
  overlays->addSeparator();
  overlays->addAction(m_stats->toggleViewAction());
  m_overlays->setLevelMenu(view->addMenu(tr("Voxel &Level")));
  view->addSeparator();
  view->addActions({m_outliner->toggleViewAction(), m_panel->toggleViewAction(), m_history->toggleViewAction(),
                    overlays->toggleViewAction(), m_stats->toggleViewAction()});
  view->addSeparator();
  QToolBar* animation = addToolBar(tr("Animation"));
  animation->setObjectName("animationToolbar");
  const QList<QAction*> playing{action("playAnimation"), action("rewindAnimation")};
  view->addActions(playing);
  animation->addActions(playing);
  animation->addWidget(m_animation->timeLabel());
  view->addAction(animation->toggleViewAction());

  fill(menuBar()->addMenu(tr("&Tools")), {"compareStructures"});
  fill(menuBar()->addMenu(tr("&Help")), {"controls", "about"});
}

void MainWindow::connectDocument() {
  SceneDocument* doc = m_document.get();
  connect(doc, &SceneDocument::changed, this, &MainWindow::onDocumentChanged);
  connect(doc, &SceneDocument::selectionChanged, this, &MainWindow::onSelectionChanged);
  connect(doc, &SceneDocument::modifiedChanged, this, &MainWindow::updateTitle);
  connect(doc, &SceneDocument::filePathChanged, this, &MainWindow::updateTitle);
  connect(doc, &SceneDocument::editRefused, m_status, &StatusLine::showError);
  connect(m_autosaver.get(), &Autosaver::failed, m_status, &StatusLine::showError);
  connect(m_files, &DocumentFiles::errorOccurred, m_status, &StatusLine::showError);
  connect(m_overlays, &OverlayActions::changed, this, [this](const OverlayOptions& o) {
    m_viewport->setOverlayOptions(o);
    m_document->setCostView(o.costHeatMap);
  });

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
  connect(m_panel, &PropertyPanel::refused, m_status, &StatusLine::showError);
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
  m_status->clearError();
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
  m_status->showFrame(*frame, m_document->scene().settings.accel);
  if (frame->overlay) m_overlays->setLevelCount(int(frame->overlay->levels.size()));
}

void MainWindow::updateTitle() {
  setWindowTitle(tr("%1[*] — HGrid Studio").arg(m_document->displayName()));
  setWindowModified(m_document->isModified());
}

bool MainWindow::openScene(const QString& spec, QString* error) { return m_files->open(spec, error); }

void MainWindow::setImportWorker(std::optional<ImportWorker> worker) { m_files->setImportWorker(std::move(worker)); }
const std::optional<ImportWorker>& MainWindow::importWorker() const { return m_files->importWorker(); }

bool MainWindow::importMesh(const QString& file, QString* error, std::optional<glm::vec3> centre) {
  return m_files->importMesh(file, error, centre);
}

bool MainWindow::recover(Leftover& leftover, QString* error) { return m_files->recover(leftover, error); }

bool MainWindow::maybeSave() { return m_files->maybeSave(); }

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!m_files->mayClose()) {
    event->ignore();
    return;
  }
  settings::setWindowLayout(saveGeometry(), saveState());
  m_autosaver->closedCleanly();
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (DocumentFiles::canDrop(event->mimeData())) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  // A mesh lands where it is dropped in the view, at the target's depth.
  const QPointF at = m_viewport->mapFrom(this, event->position());
  const std::optional<glm::vec3> centre =
      m_viewport->rect().contains(at.toPoint()) ? m_viewport->pointAtTargetDepth(at) : std::nullopt;
  if (m_files->drop(event->mimeData(), centre)) event->acceptProposedAction();
}

}  // namespace hgrid::studio
