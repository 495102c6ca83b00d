// The studio's main window: the viewport in the middle, the outliner and the
// property panel docked, the status bar, the menus and the overlay toolbar.
// It owns the document and the session host and routes the widgets' intent
// signals to the document's undo commands; it holds no scene state of its own.
#pragma once

#include <QMainWindow>

#include <memory>
#include <optional>
#include <utility>

#include <glm/vec3.hpp>

#include "io/scene_import.h"
#include "overlay_painter.h"
#include "scene_document.h"
#include "studio_settings.h"

class QAction;
class QDockWidget;
class QActionGroup;
class QLabel;
class QMenu;

namespace hgrid::studio {

class Autosaver;
class MissingMeshNotice;
class AnimationControls;
class OutlinerDock;
class ProjectWatcher;
struct Leftover;
class PropertyPanel;
class SessionHost;
class StructureComparisonDock;
class StatsDock;
class ViewportWidget;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // The scene must be renderable (throws what RenderSession throws).
  MainWindow(Scene scene, QString filePath, QWidget* parent = nullptr);
  ~MainWindow() override;

  SceneDocument& document() { return *m_document; }
  SessionHost& session() { return *m_host; }
  ViewportWidget* viewport() const { return m_viewport; }
  OutlinerDock* outliner() const { return m_outliner; }
  PropertyPanel* propertyPanel() const { return m_panel; }
  MissingMeshNotice* missingMeshNotice() const { return m_missingMeshes; }
  StatsDock* statsDock() const { return m_stats; }
  QAction* action(const QString& name) const;  // by objectName, for tests

  // Opens SCENE (a project, a mesh file, builtin:NAME) in place of the
  // document, asking about unsaved changes first. On failure the document is
  // untouched and `error` (when given) gets why; otherwise a dialog says it.
  // A project's missing or unreadable meshes open as placeholders, named in
  // a non-modal warning (missingMeshNotice()).
  bool openScene(const QString& spec, QString* error = nullptr);
  // Imports a mesh file as one instance centred at `centre` (the camera's
  // target when none), an undo step. The import runs off the GUI thread
  // behind a progress dialog with Cancel; when it fails or is cancelled
  // nothing changes and `error` (or a dialog, not for a cancel) says why.
  bool importMesh(const QString& file, QString* error = nullptr, std::optional<glm::vec3> centre = std::nullopt);
  // Opens what a crash left (recovery_offer.h): the scene as it was at the
  // last autosave, modified, with its original path. False when it cannot
  // be read (`error` or a dialog says why) or the user keeps the document.
  bool recover(Leftover& leftover, QString* error = nullptr);
  // Save, discard or cancel when modified; true when it is fine to go on.
  bool maybeSave();

  Autosaver& autosaver() { return *m_autosaver; }
  const settings::Preferences& preferences() const { return m_preferences; }
  // Where opening, recovering and importing read mesh files (io/import_worker.h);
  // nullopt, the default: in this process.
  void setImportWorker(std::optional<ImportWorker> worker) { m_importWorker = std::move(worker); }
  const std::optional<ImportWorker>& importWorker() const { return m_importWorker; }
  // Stores and applies them (a new thread count restarts the render session).
  void setPreferences(const settings::Preferences& preferences);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void createActions();
  void createMenus();
  void connectDocument();
  void startSession();  // a session on the document as it is now
  bool loadScene(const QString& spec, QString* error, bool askAboutChanges);
  // While a file is read in the background (its dialog's nested event loop
  // lets timers, drops and shortcuts in), nothing else may replace or add to
  // the document: opening, importing, recovering and closing wait.
  bool refuseWhileBusy(QString* error);
  void onProjectChangedOnDisk(const QString& file);
  void onDocumentChanged(const DocumentChange& change);
  void onSelectionChanged(const ObjectIds& ids);
  void onFrame(const std::shared_ptr<const Frame>& frame);
  void updateTitle();
  void updateOverlays();
  void rebuildLevelMenu(int levels);
  bool save();
  bool saveAs();
  bool saveTo(const QString& file);  // a dialog says why it failed
  void exportImage();
  void addPrimitive(ShapeKind kind);
  void showControls();
  void rebuildRecentMenu();
  void showPreferences();

  std::unique_ptr<SceneDocument> m_document;
  std::unique_ptr<SessionHost> m_host;
  std::unique_ptr<Autosaver> m_autosaver;
  ProjectWatcher* m_watcher = nullptr;
  settings::Preferences m_preferences;
  bool m_busy = false;  // a file is being read (refuseWhileBusy)
  std::optional<ImportWorker> m_importWorker;
  ViewportWidget* m_viewport = nullptr;
  OutlinerDock* m_outliner = nullptr;
  PropertyPanel* m_panel = nullptr;
  QLabel* m_status = nullptr;
  QLabel* m_error = nullptr;
  MissingMeshNotice* m_missingMeshes = nullptr;
  QDockWidget* m_history = nullptr;
  StructureComparisonDock* m_comparison = nullptr;
  StatsDock* m_stats = nullptr;
  AnimationControls* m_animation = nullptr;
  QMenu* m_recentMenu = nullptr;
  QMenu* m_levelMenu = nullptr;
  QActionGroup* m_levelGroup = nullptr;
  int m_levelCount = -1;
  double m_lastMrays = 0.0, m_lastLatencyMs = 0.0;
  std::map<QString, QAction*> m_actions;
};

}  // namespace hgrid::studio
