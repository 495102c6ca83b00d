#include "project_watcher.h"

#include <QCryptographicHash>
#include <QFile>
#include <QFileInfo>

namespace hgrid::studio {

namespace {

constexpr int kQuietMs = 250;

}  // namespace

ProjectWatcher::ProjectWatcher(QObject* parent) : QObject(parent) {
  m_quiet.setSingleShot(true);
  m_quiet.setInterval(kQuietMs);
  connect(&m_quiet, &QTimer::timeout, this, &ProjectWatcher::check);
  connect(&m_watcher, &QFileSystemWatcher::fileChanged, this, &ProjectWatcher::onPathChanged);
  connect(&m_watcher, &QFileSystemWatcher::directoryChanged, this, &ProjectWatcher::onPathChanged);
}

QByteArray ProjectWatcher::digestOf(const QString& file, bool* exists) {
  QFile in(file);
  *exists = in.open(QIODevice::ReadOnly);
  if (!*exists) return {};
  QCryptographicHash hash(QCryptographicHash::Sha1);
  hash.addData(&in);
  return hash.result();
}

void ProjectWatcher::watch(const QString& file) {
  if (!m_watcher.files().isEmpty()) m_watcher.removePaths(m_watcher.files());
  if (!m_watcher.directories().isEmpty()) m_watcher.removePaths(m_watcher.directories());
  m_quiet.stop();
  m_file = file.isEmpty() ? QString() : QFileInfo(file).absoluteFilePath();
  if (m_file.isEmpty()) return;
  m_watcher.addPath(QFileInfo(m_file).absolutePath());
  acknowledge();
}

void ProjectWatcher::acknowledge() {
  if (m_file.isEmpty()) return;
  bool exists = false;
  m_known = digestOf(m_file, &exists);
  m_reportedMissing = false;
  if (exists && !m_watcher.files().contains(m_file)) m_watcher.addPath(m_file);
}

void ProjectWatcher::onPathChanged() {
  if (!m_file.isEmpty()) m_quiet.start();  // restarted by every further write
}

void ProjectWatcher::check() {
  bool exists = false;
  const QByteArray digest = digestOf(m_file, &exists);
  if (exists && !m_watcher.files().contains(m_file)) m_watcher.addPath(m_file);  // replaced by a rename
  if (!exists) {
    if (!m_reportedMissing) {
      m_reportedMissing = true;
      Q_EMIT removedFromDisk(m_file);
    }
    return;
  }
  m_reportedMissing = false;
  if (digest == m_known) return;  // our own save, or written back unchanged
  m_known = digest;               // reported once; the next write is a new change
  Q_EMIT changedOnDisk(m_file);
}

}  // namespace hgrid::studio
