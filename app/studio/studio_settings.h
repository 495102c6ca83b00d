// What the studio remembers between runs, in QSettings, with its keys in one
// place: the recent files (ten, newest first), the last folder of each file
// dialog, the window's geometry and dock layout. The overlay toggles keep
// theirs beside the actions (main_window.cpp, "overlays/").
#pragma once

#include <QByteArray>
#include <QString>
#include <QStringList>

namespace hgrid::studio::settings {

inline constexpr int kRecentFileCount = 10;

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
