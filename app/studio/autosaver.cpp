#include "autosaver.h"

#include <QDir>
#include <QFile>
#include <QUuid>

#include <algorithm>

#include "scene_document.h"

namespace hgrid::studio {

namespace {

constexpr int kMaxIntervalSeconds = 24 * 3600;
constexpr int kMaxNameAttempts = 100;  // documents of one name open at once, or left by crashes

std::unique_ptr<QLockFile> lockFor(const QString& recoveryFile) {
  auto lock = std::make_unique<QLockFile>(recoveryFile + ".lock");
  lock->setStaleLockTime(0);  // stale only when its process is gone
  return lock;
}

}  // namespace

Autosaver::Autosaver(SceneDocument& document, QObject* parent)
    : QObject(parent), m_document(document), m_unsavedIdentity(QUuid::createUuid().toString()) {
  m_timer.setInterval(kDefaultIntervalSeconds * 1000);
  connect(&m_timer, &QTimer::timeout, this, [this] { startWrite(); });
  m_timer.start();
  connect(&document, &SceneDocument::changed, this, &Autosaver::onChanged);
  connect(document.undoStack(), &QUndoStack::indexChanged, this, &Autosaver::onChanged);
  connect(document.undoStack(), &QUndoStack::cleanChanged, this, &Autosaver::onCleanChanged);
  connect(&document, &SceneDocument::filePathChanged, this, &Autosaver::onFilePathChanged);
  m_changedSinceSave = document.isModified();
}

Autosaver::~Autosaver() {
  if (m_write.valid()) m_write.wait();  // its thread refers to this object
}

void Autosaver::closedCleanly() { removeFile(); }

void Autosaver::setIntervalSeconds(int seconds) {
  if (seconds <= 0) {
    m_timer.stop();
    return;
  }
  m_timer.start(std::min(seconds, kMaxIntervalSeconds) * 1000);
}

void Autosaver::onChanged() { m_changedSinceSave = true; }

void Autosaver::onCleanChanged(bool clean) {
  if (clean)
    removeFile();  // saved, or undone to the saved state: nothing to recover
  else
    m_changedSinceSave = true;  // modified with no edit (kept over a changed file, a recovery)
}

void Autosaver::onFilePathChanged() {
  removeFile();  // another document, or this one under a new name: a new file when next needed
  m_unsavedIdentity = QUuid::createUuid().toString();
}

bool Autosaver::claimFile() {
  const QString identity = m_document.filePath().isEmpty() ? m_unsavedIdentity : m_document.filePath();
  QString folder;
  try {
    folder = recoveryFolder();
  } catch (const std::exception& e) {
    Q_EMIT failed(tr("Autosave failed: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  for (int attempt = 0; attempt < kMaxNameAttempts; ++attempt) {
    const QString suffix = attempt == 0 ? QString() : QString("#%1").arg(attempt);
    const QString file = QDir(folder).filePath(recoveryFileName(m_document.displayName(), identity + suffix));
    auto lock = lockFor(file);
    // A file there whose lock is free was left by a crash and not yet
    // recovered or discarded: it is not ours to write over.
    if (!lock->tryLock(0)) continue;
    if (QFile::exists(file)) continue;
    m_lock = std::move(lock);
    m_info = {file, m_document.filePath(), m_document.displayName(), {}, 0};
    return true;
  }
  Q_EMIT failed(tr("Autosave failed: no free recovery file name for %1 in %2").arg(m_document.displayName(), folder));
  return false;
}

bool Autosaver::startWrite() {
  if (m_write.valid() || !m_document.isModified() || !m_changedSinceSave) return false;
  if (!m_lock && !claimFile()) return false;
  m_info.originalPath = m_document.filePath();
  m_info.displayName = m_document.displayName();
  const auto write = [this, info = m_info, scene = std::make_shared<const Scene>(m_document.scene()),
                      at = QDateTime::currentDateTimeUtc()] {
    QString error;
    try {
      writeRecoveryFile(info, *scene, at);
    } catch (const std::exception& e) {
      error = QString::fromUtf8(e.what());
    }
    // Dropped if the autosaver is gone by then (its destructor waits for this thread first).
    QMetaObject::invokeMethod(this, &Autosaver::finishWrite, Qt::QueuedConnection);
    return error;
  };
  try {
    m_write = std::async(std::launch::async, write);
  } catch (const std::system_error& e) {  // no thread to be had: tried again at the next tick
    Q_EMIT failed(tr("Autosave failed: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  m_changedSinceSave = false;
  return true;
}

void Autosaver::finishWrite() {
  if (!m_write.valid()) return;  // already finished by saveNow() or removeFile()
  const QString error = m_write.get();
  if (!error.isEmpty()) {
    m_changedSinceSave = true;  // tried again at the next tick
    Q_EMIT failed(tr("Autosave failed: %1").arg(error));
  } else {
    Q_EMIT autosaved(m_info.file);
  }
}

bool Autosaver::saveNow() {
  if (m_write.valid()) finishWrite();  // the one under way may hold older changes
  if (!m_document.isModified() || !m_changedSinceSave) return true;
  if (!startWrite()) return false;  // no file to write to: failed() said why
  finishWrite();
  return !m_changedSinceSave;  // set again when the write failed
}

void Autosaver::adopt(const RecoveryInfo& info, std::shared_ptr<QLockFile> lock) {
  removeFile();
  m_info = info;
  m_lock = std::move(lock);
  m_changedSinceSave = true;  // the file is rewritten, from this document, at the next tick
}

void Autosaver::removeFile() {
  if (m_write.valid()) finishWrite();  // a write under way would bring the file back
  if (!m_lock) return;
  QFile::remove(m_info.file);
  m_lock->unlock();  // removes the lock file
  m_lock.reset();
  m_info = {};
}

}  // namespace hgrid::studio
