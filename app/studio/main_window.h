// The studio's main window: the viewport in the middle, the outliner and the
// property panel docked, the status bar, the menus and the overlay toolbar.
// It builds them and wires the widgets' intent signals to the document's
// undo commands; it holds no scene state of its own. The document's files
// are DocumentFiles' (document_files.h), the overlay toggles OverlayActions'
// (overlay_actions.h), the status bar's text StatusLine's (status_line.h).
#pragma once

#include <QMainWindow>

#include <map>
#include <memory>
#include <optional>
#include <utility>

#include <glm/vec3.hpp>

#include "io/scene_import.h"
#include "scene_document.h"
#include "studio_settings.h"

class QAction;
class QDockWidget;

namespace hgrid {
struct Frame;
}

namespace hgrid::studio {

class Autosaver;
class AnimationControls;
class DocumentFiles;
class MissingMeshNotice;
class OutlinerDock;
class OverlayActions;
class PropertyPanel;
class SessionHost;
class StatsDock;
class StatusLine;
class StructureComparisonDock;
class ViewportWidget;
struct Leftover;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // The scene must be renderable (throws what RenderSession throws).
  MainWindow(Scene scene, QString filePath, QWidget* parent = nullptr);
  ~MainWindow() override;

  SceneDocument& document() { return *m_document; }
  SessionHost& session() { return *m_host; }
  DocumentFiles& files() { return *m_files; }
  ViewportWidget* viewport() const { return m_viewport; }
  OutlinerDock* outliner() const { return m_outliner; }
  PropertyPanel* propertyPanel() const { return m_panel; }
  MissingMeshNotice* missingMeshNotice() const { return m_missingMeshes; }
  StatsDock* statsDock() const { return m_stats; }
  StatusLine* statusLine() const { return m_status; }
  QAction* action(const QString& name) const;  // by objectName, for tests

  // DocumentFiles' (document_files.h): open a scene, import a mesh file,
  // recover what a crash left, ask about unsaved changes.
  bool openScene(const QString& spec, QString* error = nullptr);
  bool importMesh(const QString& file, QString* error = nullptr, std::optional<glm::vec3> centre = std::nullopt);
  bool recover(Leftover& leftover, QString* error = nullptr);
  bool maybeSave();

  Autosaver& autosaver() { return *m_autosaver; }
  const settings::Preferences& preferences() const { return m_preferences; }
  // Where opening, recovering and importing read mesh files (io/import_worker.h);
  // nullopt, the default: in this process.
  void setImportWorker(std::optional<ImportWorker> worker);
  const std::optional<ImportWorker>& importWorker() const;
  // Stores and applies them (a new thread count restarts the render session).
  void setPreferences(const settings::Preferences& preferences);

 protected:
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  void createDocks();
  void createActions();
  void createMenus();
  void connectDocument();  // the document's, the widgets' and the helpers' signals
  void startSession();  // a session on the document as it is now
  void onDocumentChanged(const DocumentChange& change);
  void onSelectionChanged(const ObjectIds& ids);
  void onFrame(const std::shared_ptr<const Frame>& frame);
  void updateTitle();
  void showPreferences();

  std::unique_ptr<SceneDocument> m_document;
  std::unique_ptr<SessionHost> m_host;
  std::unique_ptr<Autosaver> m_autosaver;
  settings::Preferences m_preferences;
  DocumentFiles* m_files = nullptr;
  OverlayActions* m_overlays = nullptr;
  StatusLine* m_status = nullptr;
  ViewportWidget* m_viewport = nullptr;
  OutlinerDock* m_outliner = nullptr;
  PropertyPanel* m_panel = nullptr;
  MissingMeshNotice* m_missingMeshes = nullptr;
  QDockWidget* m_history = nullptr;
  StructureComparisonDock* m_comparison = nullptr;
  StatsDock* m_stats = nullptr;
  AnimationControls* m_animation = nullptr;
  std::map<QString, QAction*> m_actions;
};

}  // namespace hgrid::studio
