// What the studio remembers between runs, in QSettings, with its keys in one
// place: the preferences, the recent files (ten, newest first), the last
// folder of each file dialog, the window's geometry and dock layout. The
// overlay toggles keep theirs beside the actions (overlay_actions.cpp,
// "overlays/").
#pragma once

#include <QByteArray>
#include <QString>
#include <QStringList>

#include "accel/accel_settings.h"

namespace hgrid::studio::settings {

inline constexpr int kRecentFileCount = 10;

// The Preferences dialog's settings (preferences_dialog.h).
struct Preferences {
  int threads = 0;              // tracing threads; 0 = every core
  int autosaveSeconds = 60;     // 0 = no autosave
  bool previews = true;         // coarse passes first after each change
  AccelKind defaultStructure = AccelKind::HierarchicalGrid;  // of new scenes and opened mesh files

  bool operator==(const Preferences&) const = default;
};
inline constexpr int kMaxThreads = 256;
inline constexpr int kMaxAutosaveSeconds = 24 * 3600;

Preferences preferences();  // out-of-range stored values fall back to the defaults
void setPreferences(const Preferences& preferences);

QStringList recentFiles();
// Puts `file` (made absolute) first, once, keeping at most kRecentFileCount.
void addRecentFile(const QString& file);

// The folder the dialog named `dialog` ("open", "save", "import", "export")
// last picked a file in; empty the first time.
QString lastFolder(const QString& dialog);
void setLastFolder(const QString& dialog, const QString& file);

QByteArray windowGeometry();
QByteArray windowState();
void setWindowLayout(const QByteArray& geometry, const QByteArray& state);

}  // namespace hgrid::studio::settings
