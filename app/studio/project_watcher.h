// Notices when the open project changes on disk, through QFileSystemWatcher.
// Editors and version control replace a
// file by renaming a new one over it, which drops the path from the watcher,
// so the path is watched again after each change, and the folder is watched
// too so that a file removed and written again is seen. A change is reported
// once the file has been quiet for a moment (several writes are one change),
// and only when its bytes differ from the ones the studio last read or wrote
// itself: our own saves are never reported.
#pragma once

#include <QByteArray>
#include <QFileSystemWatcher>
#include <QObject>
#include <QString>
#include <QTimer>

namespace hgrid::studio {

class ProjectWatcher : public QObject {
  Q_OBJECT

 public:
  explicit ProjectWatcher(QObject* parent = nullptr);

  // Watches `file` (none when empty), whose bytes on disk now are ours.
  void watch(const QString& file);
  // The file's bytes on disk now are ours again (after a save or a reload).
  void acknowledge();
  const QString& file() const { return m_file; }

 Q_SIGNALS:
  void changedOnDisk(const QString& file);  // the bytes differ from ours
  void removedFromDisk(const QString& file);

 private:
  void onPathChanged();
  void check();
  static QByteArray digestOf(const QString& file, bool* exists);

  QFileSystemWatcher m_watcher;
  QTimer m_quiet;
  QString m_file;
  QByteArray m_known;  // digest of our bytes; empty when the file did not exist
  bool m_reportedMissing = false;
};

}  // namespace hgrid::studio
