// The autosave: every interval, and only when the
// document is modified and has changed since the last autosave, the document
// is written to its recovery file (recovery_file.h). The file goes when the
// document becomes unmodified again (saved, or undone to its saved state),
// when another document replaces it, and on a clean exit (closedCleanly(),
// once the window's close is accepted); never in the destructor, which also
// runs when an exception unwinds the studio: a file that outlives its studio
// was left by a crash.
//
// The scene is copied on the GUI thread (a millisecond for the sphereflake)
// and written on a thread of its own (the sphereflake's 3.4 MB take 0.2 s):
// the window never waits for an autosave, and a tick while one is being
// written waits for the next.
//
// A running studio holds a QLockFile beside each recovery file it writes
// (stale lock time 0: only a dead owner makes a lock stale, never its age),
// so a second studio never offers, or writes over, the file of a document
// open in the first; the lock also tells a crash's leftover from a live file
// (recovery_offer.h).
#pragma once

#include <QLockFile>
#include <QObject>
#include <QTimer>

#include <future>
#include <memory>

#include "recovery_file.h"

namespace hgrid::studio {

class SceneDocument;

class Autosaver : public QObject {
  Q_OBJECT

 public:
  static constexpr int kDefaultIntervalSeconds = 60;

  explicit Autosaver(SceneDocument& document, QObject* parent = nullptr);
  ~Autosaver() override;  // waits for a write under way; the file stays

  // The window closed as the user asked (saved or discarded): nothing to recover.
  void closedCleanly();

  void setIntervalSeconds(int seconds);  // 0 (or less): no autosave; at most 24 h
  int intervalSeconds() const { return m_timer.isActive() ? m_timer.interval() / 1000 : 0; }

  // Writes the recovery file now, waiting for it, if the document is
  // modified and changed since the last autosave; false (and failed()
  // emitted) when writing fails.
  bool saveNow();
  // The file the next autosave writes (empty until the first one).
  QString recoveryFile() const { return m_info.file; }

  // Takes over a crashed studio's recovery file and its lock, for the
  // document now holding what it recovered (which is modified): the next
  // autosave writes there and a clean exit removes it.
  void adopt(const RecoveryInfo& info, std::shared_ptr<QLockFile> lock);

 Q_SIGNALS:
  void autosaved(const QString& file);
  void failed(const QString& why);

 private:
  void onChanged();
  void onCleanChanged(bool clean);
  void onFilePathChanged();
  bool claimFile();  // picks this document's file name and locks it
  bool startWrite();  // false when there is nothing to write or no file to write to
  void finishWrite();  // on the GUI thread, once the write has ended
  void removeFile();

  SceneDocument& m_document;
  QTimer m_timer;
  bool m_changedSinceSave = false;
  QString m_unsavedIdentity;  // for a document without a path: unique per document
  RecoveryInfo m_info;
  std::shared_ptr<QLockFile> m_lock;
  std::future<QString> m_write;  // the write under way: its error, empty when it succeeded
};

}  // namespace hgrid::studio
