#include "recovery_file.h"

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <QStandardPaths>


namespace hgrid::studio {

namespace {

constexpr const char* kFormat = "hgrid-recovery";

// Where the project's mesh paths are relative to: the original project's
// folder, or the recovery file's for a document never saved.
std::filesystem::path projectBase(const RecoveryInfo& info) {
  return (info.originalPath.isEmpty() ? info.file : info.originalPath).toStdString();
}

[[noreturn]] void fail(const QString& file, const QString& why) {
  throw RecoveryError((file + ": " + why).toStdString());
}

}  // namespace

QString recoveryFolder() {
  const QString folder = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
  if (!QDir().mkpath(folder)) fail(folder, "cannot create the recovery folder");
  return folder;
}

QString recoveryFileName(const QString& displayName, const QString& identity) {
  QString base = QFileInfo(displayName).completeBaseName();
  if (base.isEmpty()) base = displayName;
  for (QChar& c : base)
    if (!c.isLetterOrNumber() && c != '-' && c != '_') c = '_';
  const QByteArray hash = QCryptographicHash::hash(identity.toUtf8(), QCryptographicHash::Sha1).toHex().left(10);
  return base.left(60) + "-" + QString::fromLatin1(hash) + ".hgrid-recovery";
}

void writeRecoveryFile(const RecoveryInfo& info, const Scene& scene, const QDateTime& savedAt) {
  std::string project;
  try {
    project = serializeProject(scene, projectBase(info));
  } catch (const std::exception& e) {
    fail(info.file, QString::fromUtf8(e.what()));
  }
  QJsonObject root;
  root["format"] = kFormat;
  root["version"] = kRecoveryVersion;
  root["originalPath"] = info.originalPath;
  root["displayName"] = info.displayName;
  root["savedAt"] = savedAt.toUTC().toString(Qt::ISODateWithMs);
  root["objects"] = qint64(scene.objects.size());
  root["project"] = QString::fromStdString(project);

  QSaveFile out(info.file);
  if (!out.open(QIODevice::WriteOnly)) fail(info.file, out.errorString());
  const QByteArray bytes = QJsonDocument(root).toJson(QJsonDocument::Indented);
  if (out.write(bytes) != bytes.size() || !out.commit()) fail(info.file, out.errorString());
}

namespace {

QJsonObject readRoot(const QString& file) {
  QFile in(file);
  if (!in.open(QIODevice::ReadOnly)) fail(file, in.errorString());
  QJsonParseError error;
  const QJsonDocument document = QJsonDocument::fromJson(in.readAll(), &error);
  if (error.error != QJsonParseError::NoError)
    fail(file, QString("not JSON (%1 at byte %2)").arg(error.errorString()).arg(error.offset));
  const QJsonObject root = document.object();
  if (root.value("format").toString() != kFormat) fail(file, QString("not a recovery file (\"format\" is not \"%1\")").arg(kFormat));
  if (root.value("version").toInt() != kRecoveryVersion)
    fail(file, QString("recovery version %1 is not %2").arg(root.value("version").toInt()).arg(kRecoveryVersion));
  if (!root.value("project").isString()) fail(file, "\"project\" is missing");
  return root;
}

}  // namespace

RecoveryInfo readRecoveryInfo(const QString& file) {
  const QJsonObject root = readRoot(file);
  RecoveryInfo info;
  info.file = file;
  info.originalPath = root.value("originalPath").toString();
  info.displayName = root.value("displayName").toString();
  info.savedAt = QDateTime::fromString(root.value("savedAt").toString(), Qt::ISODateWithMs);
  info.objects = root.value("objects").toInteger();
  return info;
}

LoadedProject loadRecoveredScene(const RecoveryInfo& info, const std::optional<ImportWorker>& importWorker) {
  const std::string project = readRoot(info.file).value("project").toString().toStdString();
  try {
    return parseProject(project, projectBase(info),
                        {.missingMeshes = MissingMeshes::Placeholder, .importWorker = importWorker});
  } catch (const std::exception& e) {
    fail(info.file, QString::fromUtf8(e.what()));
  }
}

}  // namespace hgrid::studio
