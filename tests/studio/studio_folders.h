// Where a studio run by a test keeps what it writes: folders inside one of
// the test's own, named by the XDG variables Qt follows. QSettings reads
// XDG_CONFIG_HOME; the recovery files go under XDG_DATA_HOME (through
// QStandardPaths::AppDataLocation); caches (fontconfig's, Qt's) go under
// XDG_CACHE_HOME, runtime files under XDG_RUNTIME_DIR (else Qt shares
// /tmp/runtime-USER among all its processes). So a studio started by a test,
// and the test binary itself, read and write none of the user's files, and
// two runs at once (two checkouts, or CI beside a developer) share none.
#pragma once

#include <QDir>
#include <QFile>
#include <QProcessEnvironment>
#include <QString>

#include <stdexcept>
#include <utility>
#include <vector>

namespace hgrid::test {

// The XDG variables and the folders under `home` they name, created; the
// runtime folder with mode 0700, which Qt requires of it.
inline std::vector<std::pair<QString, QString>> studioFolders(const QString& home) {
  const QDir root(home);
  const std::vector<std::pair<QString, QString>> folders{{"XDG_CONFIG_HOME", root.filePath("config")},
                                                         {"XDG_DATA_HOME", root.filePath("data")},
                                                         {"XDG_CACHE_HOME", root.filePath("cache")},
                                                         {"XDG_RUNTIME_DIR", root.filePath("runtime")}};
  for (const auto& [variable, folder] : folders)
    if (!QDir().mkpath(folder)) throw std::runtime_error("cannot create " + folder.toStdString());
  const QString runtime = folders.back().second;
  if (!QFile::setPermissions(runtime, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner))
    throw std::runtime_error("cannot make " + runtime.toStdString() + " private");
  return folders;
}

// This process's folders, set before the QApplication (QSettings reads its
// folder once).
inline void useStudioFolders(const QString& home) {
  for (const auto& [variable, folder] : studioFolders(home)) qputenv(variable.toLatin1(), folder.toLocal8Bit());
}

// The environment of a studio started as a child process: offscreen, with
// the folders of studioFolders(home).
inline QProcessEnvironment childStudioEnvironment(const QString& home) {
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("QT_QPA_PLATFORM", "offscreen");
  for (const auto& [variable, folder] : studioFolders(home)) env.insert(variable, folder);
  return env;
}

}  // namespace hgrid::test
