// Autosave and recovery, for real: a studio
// started as a child process on a project, edited through its test hook,
// autosaving every second, killed with SIGKILL once the autosave is on disk;
// then a studio finds the leftover, recovers it, and holds the project as
// loaded with the same edits applied by the engine's own applyEdit (the
// oracle), modified and with the project's path. Also: nothing is written
// while unmodified, the file goes when the document is clean again and on a
// clean exit, a running studio's file is never offered, Later keeps a
// leftover and Discard deletes it.
#include <catch2/catch.hpp>

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>

#include <csignal>
#include <iostream>
#include <optional>

#include <signal.h>

#include "autosaver.h"
#include "document_commands.h"
#include "io/project_file.h"
#include "recovery_file.h"
#include "recovery_offer.h"
#include "scene/scene_edit.h"
#include "studio_test_support.h"

namespace hgrid::studio {
namespace {

using test::Studio;
using test::waitFor;

// The studio's application names and an application-data folder of the
// test's own, so that recoveryFolder() is the one a child studio started
// with XDG_DATA_HOME=`dataHome` uses.
class StudioDataScope {
 public:
  explicit StudioDataScope(const QString& dataHome)
      : m_organization(QCoreApplication::organizationName()),
        m_application(QCoreApplication::applicationName()),
        m_dataHome(qgetenv("XDG_DATA_HOME")) {
    qputenv("XDG_DATA_HOME", dataHome.toLocal8Bit());
    QCoreApplication::setOrganizationName("HGrid");
    QCoreApplication::setApplicationName("HGrid Studio");
  }
  ~StudioDataScope() {
    qputenv("XDG_DATA_HOME", m_dataHome);
    QCoreApplication::setOrganizationName(m_organization);
    QCoreApplication::setApplicationName(m_application);
  }

 private:
  QString m_organization, m_application;
  QByteArray m_dataHome;
};

QStringList recoveryFiles() {
  return QDir(recoveryFolder()).entryList({"*.hgrid-recovery"}, QDir::Files);
}

// One move of the first object: the document is modified.
void moveFirstObject(SceneDocument& doc) {
  const SceneObject& o = doc.scene().objects.front();
  Transform moved = o.transform;
  moved.translation.y += 0.5f;
  pushTransforms(doc, {{o.id, moved}}, newInteraction());
}

// Recovery into `window`, as the studio offers it at start.
LeftoverRecovery recoverIn(MainWindow& window) {
  return [&window](Leftover& leftover) { return window.recover(leftover); };
}

}  // namespace

TEST_CASE("recovery: the autosave writes only when modified and goes when clean or on a clean exit",
          "[studio][recovery]") {
  const QTemporaryDir data;
  const StudioDataScope scope(data.path());
  QString file;
  {
    Studio s(makeBuiltinScene("sphereflake:1"));
    Autosaver& autosaver = s.window.autosaver();
    REQUIRE(autosaver.saveNow());
    CHECK(recoveryFiles().isEmpty());  // unmodified: nothing to recover

    moveFirstObject(s.doc());
    REQUIRE(autosaver.saveNow());
    file = autosaver.recoveryFile();
    REQUIRE(QFile::exists(file));
    const RecoveryInfo info = readRecoveryInfo(file);
    CHECK(info.objects == qint64(s.doc().scene().objects.size()));
    CHECK(info.originalPath.isEmpty());
    CHECK(loadRecoveredScene(info).scene == s.doc().scene());

    s.doc().undoStack()->undo();  // back to the state on disk (none): nothing to recover
    CHECK_FALSE(QFile::exists(file));
    s.doc().undoStack()->redo();
    REQUIRE(autosaver.saveNow());
    file = autosaver.recoveryFile();
    REQUIRE(QFile::exists(file));
    CHECK(findLeftovers().empty());  // ours, locked: not a crash's leftover
    test::BoxAnswerer discard(QMessageBox::Discard);
    REQUIRE(s.window.close());
    CHECK(discard.asked == 1);
    CHECK_FALSE(QFile::exists(file));  // the window closed as asked: a clean exit
  }
  CHECK(recoveryFiles().isEmpty());

  // A window that goes without a close (an exception unwinding the studio)
  // leaves its file, for the next start to offer.
  {
    Studio s(makeBuiltinScene("sphereflake:1"));
    moveFirstObject(s.doc());
    REQUIRE(s.window.autosaver().saveNow());
    file = s.window.autosaver().recoveryFile();
  }
  CHECK(QFile::exists(file));
  std::vector<Leftover> left = findLeftovers();
  REQUIRE(left.size() == 1);
  CHECK(left.front().info.file == file);
  discardLeftover(left.front());

  // Modified with no edit (kept over a file changed on disk): autosaved too.
  {
    Studio s(makeBuiltinScene("sphereflake:1"));
    s.doc().markModified();
    REQUIRE(s.window.autosaver().saveNow());
    CHECK(QFile::exists(s.window.autosaver().recoveryFile()));
    test::BoxAnswerer discard(QMessageBox::Discard);
    REQUIRE(s.window.close());
  }
  CHECK(recoveryFiles().isEmpty());

  // What one autosave of the whole sphereflake (7,383 objects) costs: the
  // copy on the GUI thread, the write on the autosave's own. Printed, not
  // asserted.
  const Scene flake = makeBuiltinScene("sphereflake");
  RecoveryInfo big;
  big.file = QDir(recoveryFolder()).filePath("flake-timing.hgrid-recovery");
  QElapsedTimer clock;
  clock.start();
  const auto copy = std::make_shared<const Scene>(flake);
  const double copyMs = double(clock.nsecsElapsed()) * 1e-6;
  clock.restart();
  writeRecoveryFile(big, *copy, QDateTime::currentDateTimeUtc());
  std::cout << "recovery: an autosave of the sphereflake (" << flake.objects.size() << " objects, "
            << QFileInfo(big.file).size() / 1024 << " KiB): copy " << copyMs << " ms on the GUI thread, write "
            << clock.elapsed() << " ms on the autosave's\n";
  CHECK(loadRecoveredScene(readRecoveryInfo(big.file)).scene == flake);
  QFile::remove(big.file);
}

TEST_CASE("recovery: a studio killed with SIGKILL after an autosave is recovered as it was", "[studio][recovery]") {
  const QTemporaryDir folder;
  const QString dataHome = QDir(folder.path()).filePath("data");
  const StudioDataScope scope(dataHome);
  const QString project = QDir(folder.path()).filePath("flake.hgrid");
  saveProject(makeBuiltinScene("sphereflake:2"), project.toStdString());

  // What the hook's edits make of the project, by the engine's applyEdit.
  constexpr int kMoves = 5;
  Scene expected = loadProject(project.toStdString());
  for (int i = 0; i < kMoves; ++i) {
    const SceneObject& o = expected.objects[std::size_t(i)];
    REQUIRE(applyEdit(expected, edit::Move{o.id, o.transform.translation + glm::vec3(1, 0, 0)}).applied());
  }

  QProcess studio;
  studio.setProcessEnvironment(test::childStudioEnvironment(folder.path()));  // its data in dataHome
  studio.setProcessChannelMode(QProcess::ForwardedErrorChannel);
  studio.start(HGRID_STUDIO_EXECUTABLE,
               {project, "--autosave-interval", "1", "--test-move-objects", QString::number(kMoves)});
  REQUIRE(studio.waitForStarted());
  QByteArray out;
  REQUIRE(waitFor([&] {
    studio.waitForReadyRead(50);
    out += studio.readAllStandardOutput();
    return out.contains("moved 5 objects");
  }));
  // Killed once the autosave holding every edit is on disk.
  const QString folderPath = recoveryFolder();
  REQUIRE(waitFor([&] {
    const QStringList files = QDir(folderPath).entryList({"*.hgrid-recovery"}, QDir::Files);
    if (files.size() != 1) return false;
    try {
      return loadRecoveredScene(readRecoveryInfo(QDir(folderPath).filePath(files.front()))).scene == expected;
    } catch (const std::exception&) {
      return false;  // read between the save's steps
    }
  }));
  const QDateTime killedAt = QDateTime::currentDateTimeUtc();
  REQUIRE(::kill(pid_t(studio.processId()), SIGKILL) == 0);
  REQUIRE(studio.waitForFinished());
  CHECK(studio.exitStatus() == QProcess::CrashExit);

  std::vector<Leftover> leftovers = findLeftovers();
  REQUIRE(leftovers.size() == 1);
  Leftover& leftover = leftovers.front();
  CHECK(leftover.error.isEmpty());
  CHECK(leftover.info.originalPath == QFileInfo(project).absoluteFilePath());
  CHECK(leftover.info.objects == qint64(expected.objects.size()));
  CHECK(leftover.info.savedAt <= killedAt);
  CHECK(leftover.info.savedAt.secsTo(killedAt) < 60);

  const QString file = leftover.info.file;
  {
    Studio s(makeBuiltinScene("sphereflake:1"));
    QString error;
    const bool recovered = s.window.recover(leftover, &error);
    INFO(error.toStdString());
    REQUIRE(recovered);
    CHECK(s.doc().scene() == expected);
    CHECK(s.doc().isModified());
    CHECK(s.doc().filePath() == QFileInfo(project).absoluteFilePath());
    CHECK(s.window.windowTitle().startsWith("flake.hgrid"));
    CHECK(findLeftovers().empty());  // the recovered file is this studio's now
    CHECK(s.window.autosaver().recoveryFile() == file);
    // The frame shows the recovered scene.
    const auto frame = test::waitForConvergedFrame(s.window);
    REQUIRE(frame);
    CHECK(test::compareImages(frame->image, test::renderFromScratch(expected, s.doc().sessionRenderOptions()), 1e-3f)
              .fractionOver < 1e-3);
    test::BoxAnswerer discard(QMessageBox::Discard);
    REQUIRE(s.window.close());
  }
  CHECK_FALSE(QFile::exists(file));  // closed as asked: nothing left
}

TEST_CASE("recovery: Later keeps a leftover, Discard deletes it, an unreadable one is named", "[studio][recovery]") {
  const QTemporaryDir data;
  const StudioDataScope scope(data.path());
  Studio s(makeBuiltinScene("sphereflake:1"));
  const Scene before = s.doc().scene();

  Scene lost = makeBuiltinScene("sphereflake:1");
  lost.objects.pop_back();
  RecoveryInfo info;
  info.file = QDir(recoveryFolder()).filePath(recoveryFileName("lost", "lost-identity"));
  info.displayName = "lost";
  writeRecoveryFile(info, lost, QDateTime::currentDateTimeUtc());
  const QString broken = QDir(recoveryFolder()).filePath("broken.hgrid-recovery");
  {
    QFile out(broken);
    REQUIRE(out.open(QIODevice::WriteOnly));
    out.write("{ \"format\": \"hgrid-recovery\", ");
  }

  std::vector<QString> offered;
  const auto answer = [&](RecoveryChoice choice) {
    return [&offered, choice](const Leftover& leftover) {
      offered.push_back(leftover.error.isEmpty() ? leftover.info.displayName : leftover.error);
      return choice;
    };
  };
  CHECK_FALSE(offerLeftovers(recoverIn(s.window), answer(RecoveryChoice::Later)));
  REQUIRE(offered.size() == 2);
  CHECK(offered[0] == "lost");  // readable first
  CHECK(offered[1].contains("broken.hgrid-recovery"));
  CHECK(offered[1].contains("not JSON"));
  CHECK(QFile::exists(info.file));
  CHECK(QFile::exists(broken));
  CHECK(s.doc().scene() == before);

  offered.clear();
  CHECK_FALSE(offerLeftovers(recoverIn(s.window), answer(RecoveryChoice::Discard)));
  CHECK(offered.size() == 2);
  CHECK(recoveryFiles().isEmpty());
  CHECK(s.doc().scene() == before);
  CHECK_FALSE(s.doc().isModified());
}

}  // namespace hgrid::studio
