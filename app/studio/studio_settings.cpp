#include "studio_settings.h"

#include <QFileInfo>
#include <QSettings>

namespace hgrid::studio::settings {

QStringList recentFiles() { return QSettings().value("files/recent").toStringList(); }

void addRecentFile(const QString& file) {
  const QString path = QFileInfo(file).absoluteFilePath();
  QStringList files = recentFiles();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kRecentFileCount) files.removeLast();
  QSettings().setValue("files/recent", files);
}

QString lastFolder(const QString& dialog) { return QSettings().value("files/lastFolder/" + dialog).toString(); }

void setLastFolder(const QString& dialog, const QString& file) {
  QSettings().setValue("files/lastFolder/" + dialog, QFileInfo(file).absolutePath());
}

QByteArray windowGeometry() { return QSettings().value("window/geometry").toByteArray(); }
QByteArray windowState() { return QSettings().value("window/state").toByteArray(); }

void setWindowLayout(const QByteArray& geometry, const QByteArray& state) {
  QSettings settings;
  settings.setValue("window/geometry", geometry);
  settings.setValue("window/state", state);
}

}  // namespace hgrid::studio::settings
