// Recovery files: what the autosave writes and a crashed studio leaves
// behind. One JSON file per open document in
// <AppDataLocation>/recovery, named after the document:
//
//   { "format": "hgrid-recovery", "version": 1,
//     "originalPath": "/home/me/scenes/room.hgrid" (or "" when never saved),
//     "displayName": "room.hgrid", "savedAt": "2026-12-14T23:50:01.123Z",
//     "objects": 12, "project": "<the project text>" }
//
// The project is kept as the exact text saveProject would write, as a
// string, so nothing is lost to a second JSON round trip. Its mesh paths are
// made relative to the original project's folder (or to the recovery folder
// for a document never saved), so a recovered project finds its meshes from
// where it will be saved again. Files are written atomically (QSaveFile).
// Which files are left by a crash is the lock's business (autosaver.h), not
// this file's.
#pragma once

#include <QDateTime>
#include <QString>

#include <stdexcept>

#include "io/project_file.h"
#include "scene/scene.h"

namespace hgrid::studio {

inline constexpr int kRecoveryVersion = 1;

// A recovery file that cannot be written or read; the message names the file.
class RecoveryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RecoveryInfo {
  QString file;          // the recovery file itself
  QString originalPath;  // the document's project file; empty when never saved
  QString displayName;
  QDateTime savedAt;
  qint64 objects = 0;
};

// <AppDataLocation>/recovery (created when missing; throws RecoveryError when it cannot be).
QString recoveryFolder();

// The recovery file of a document: its display name made a file name, and a
// hash of `identity` (the project's path, or a per-document id when unsaved)
// so that two documents of the same name do not share one.
QString recoveryFileName(const QString& displayName, const QString& identity);

// Writes `scene` atomically to info.file (info.savedAt and info.objects are
// taken from the arguments, not from `info`); throws RecoveryError.
void writeRecoveryFile(const RecoveryInfo& info, const Scene& scene, const QDateTime& savedAt);

// The header of a recovery file (no meshes are read); throws RecoveryError
// for a file that is not one.
RecoveryInfo readRecoveryInfo(const QString& file);

// The scene a recovery file holds, meshes imported, a missing or unreadable
// one as a placeholder with a warning (as the studio opens projects);
// throws RecoveryError naming the recovery file. The meshes are imported in
// `importWorker` (ProjectLoadOptions::importWorker).
LoadedProject loadRecoveredScene(const RecoveryInfo& info,
                                 const std::optional<ImportWorker>& importWorker = std::nullopt);

}  // namespace hgrid::studio
