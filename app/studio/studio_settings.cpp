#include "studio_settings.h"

#include <QFileInfo>
#include <QSettings>

namespace hgrid::studio::settings {

Preferences preferences() {
  const QSettings settings;
  const Preferences defaults;
  Preferences p;
  bool ok = false;
  p.threads = settings.value("preferences/threads", defaults.threads).toInt(&ok);
  if (!ok || p.threads < 0 || p.threads > kMaxThreads) p.threads = defaults.threads;
  p.autosaveSeconds = settings.value("preferences/autosaveSeconds", defaults.autosaveSeconds).toInt(&ok);
  if (!ok || p.autosaveSeconds < 0 || p.autosaveSeconds > kMaxAutosaveSeconds) p.autosaveSeconds = defaults.autosaveSeconds;
  p.previews = settings.value("preferences/previews", defaults.previews).toBool();
  const auto kind = parseAccelKind(settings.value("preferences/defaultStructure").toString().toStdString());
  p.defaultStructure = kind && *kind != AccelKind::Brute ? *kind : defaults.defaultStructure;
  return p;
}

void setPreferences(const Preferences& p) {
  QSettings settings;
  settings.setValue("preferences/threads", p.threads);
  settings.setValue("preferences/autosaveSeconds", p.autosaveSeconds);
  settings.setValue("preferences/previews", p.previews);
  settings.setValue("preferences/defaultStructure", QString::fromUtf8(accelName(p.defaultStructure).data()));
}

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
