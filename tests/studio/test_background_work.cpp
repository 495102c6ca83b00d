// Work that takes time never freezes the window: an import runs
// off the GUI thread behind a progress dialog, a cancelled one changes
// nothing, and the event loop keeps turning while the bunny imports (the
// longest gap between the ticks of a 10 ms timer is printed, not asserted:
// the machine is shared). Files dropped on the window: a mesh is imported
// where it was dropped (its centre projects back onto the drop point), a
// project opens after asking about unsaved changes.
#include <catch2/catch.hpp>

#include <QAbstractButton>
#include <QElapsedTimer>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressDialog>
#include <QTemporaryDir>
#include <QTimer>
#include <QUrl>

#include <fstream>
#include <iostream>
#include <optional>

#include "document_commands.h"
#include "io/import_worker.h"
#include "io/project_file.h"
#include "io/scene_import.h"
#include "render/pinhole_camera.h"
#include "studio_test_support.h"
#include "test_data.h"

namespace hgrid::studio {
namespace {

using test::Studio;
using test::waitFor;

// A height-field of side x side quads (2 side² triangles), big enough that
// reading it takes a while.
std::string writeTerrain(const QTemporaryDir& folder, int side) {
  const std::string file = QDir(folder.path()).filePath("terrain.obj").toStdString();
  std::ofstream out(file);
  for (int y = 0; y <= side; ++y)
    for (int x = 0; x <= side; ++x) out << "v " << x << " " << 0.1 * ((x * 7 + y * 13) % 5) << " " << y << "\n";
  const auto v = [side](int x, int y) { return y * (side + 1) + x + 1; };
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      out << "f " << v(x, y) << " " << v(x + 1, y) << " " << v(x + 1, y + 1) << "\nf " << v(x, y) << " "
          << v(x + 1, y + 1) << " " << v(x, y + 1) << "\n";
  return file;
}

void dropFiles(MainWindow& window, const QStringList& files, QPoint viewportPos) {
  QMimeData mime;
  QList<QUrl> urls;
  for (const QString& f : files) urls.push_back(QUrl::fromLocalFile(f));
  mime.setUrls(urls);
  // As a drag does: the enter picks the target, the drop goes to it.
  const QPoint at = window.viewport()->mapTo(&window, viewportPos);
  QDragEnterEvent enter(at, Qt::CopyAction, &mime, Qt::NoButton, Qt::NoModifier);
  enter.setAccepted(false);
  QApplication::sendEvent(&window, &enter);
  REQUIRE(enter.isAccepted());
  QDropEvent drop(at, Qt::CopyAction, &mime, Qt::NoButton, Qt::NoModifier);
  drop.setAccepted(false);
  QApplication::sendEvent(&window, &drop);
  CHECK(drop.isAccepted());
}

}  // namespace

TEST_CASE("background import: Cancel leaves the document unchanged", "[studio][import]") {
  const QTemporaryDir folder;
  const std::string terrain = writeTerrain(folder, 300);
  Studio s(makeBuiltinScene("sphereflake:1"));
  const Scene before = s.doc().scene();
  const int steps = s.doc().undoStack()->count();

  bool cancelled = false;
  QTimer canceller;
  QObject::connect(&canceller, &QTimer::timeout, [&] {
    if (auto* dialog = s.window.findChild<QProgressDialog*>("backgroundJobDialog"); dialog && !cancelled) {
      dialog->cancel();
      cancelled = true;
    }
  });
  canceller.start(1);
  QString error;
  CHECK_FALSE(s.window.importMesh(QString::fromStdString(terrain), &error));
  canceller.stop();
  CHECK(cancelled);
  CHECK(error.contains("cancelled"));
  CHECK(s.doc().scene() == before);
  CHECK(s.doc().undoStack()->count() == steps);
  CHECK_FALSE(s.doc().isModified());
  CHECK(s.window.findChild<QProgressDialog*>("backgroundJobDialog") == nullptr);  // gone with its job
}

TEST_CASE("background import: a crash inside the importer is an error message, not the editor's end",
          "[studio][import]") {
  const QTemporaryDir folder;
  const std::string terrain = writeTerrain(folder, 20);
  Studio s(makeBuiltinScene("sphereflake:1"));
  const Scene before = s.doc().scene();
  const int steps = s.doc().undoStack()->count();
  const std::optional<ImportWorker> studiosWorker = s.window.importWorker();
  REQUIRE(studiosWorker);  // the studio imports in a child process

  // What a file that crashes Assimp does to the child.
  s.window.setImportWorker(ImportWorker{"/bin/sh", {"-c", "kill -SEGV $$", "sh"}});
  QString error;
  const bool imported = s.window.importMesh(QString::fromStdString(terrain), &error);
  s.window.setImportWorker(studiosWorker);
  CHECK_FALSE(imported);
  CHECK(error.contains("terrain.obj"));
  CHECK(error.contains("the importer crashed reading this file (signal 11"));
  CHECK(s.doc().scene() == before);
  CHECK(s.doc().undoStack()->count() == steps);

  // The editor goes on: the same file imports through the real worker.
  REQUIRE(s.window.importMesh(QString::fromStdString(terrain), &error));
  CHECK(s.doc().scene().objects.size() == before.objects.size() + 1);
}

TEST_CASE("background import: nothing else replaces or adds to the document while it runs", "[studio][import]") {
  const QTemporaryDir folder;
  const std::string terrain = writeTerrain(folder, 300);
  Studio s(makeBuiltinScene("sphereflake:1"));
  const std::size_t before = s.doc().scene().objects.size();
  // What a menu, a drop or a reload would do while the dialog's loop turns.
  std::optional<bool> opened, imported;
  QString openError;
  QTimer meanwhile;
  meanwhile.setSingleShot(true);
  QObject::connect(&meanwhile, &QTimer::timeout, [&] {
    opened = s.window.openScene("builtin:sphereflake:2", &openError);
    imported = s.window.importMesh(QString::fromStdString(terrain));
  });
  meanwhile.start(0);
  QString error;
  REQUIRE(s.window.importMesh(QString::fromStdString(terrain), &error));
  REQUIRE(opened.has_value());
  CHECK_FALSE(*opened);
  CHECK(openError.contains("being read"));
  CHECK_FALSE(*imported);
  CHECK(s.doc().scene().name == makeBuiltinScene("sphereflake:1").name);  // still this document,
  CHECK(s.doc().scene().objects.size() == before + 1);                    // with the one import
}

TEST_CASE("background import: the event loop keeps turning while the bunny imports", "[studio][import]") {
  HGRID_REQUIRE_DATA_DIR(data);
  const std::filesystem::path bunny = data / "stanford-bunny.obj";
  Studio s(makeBuiltinScene("sphereflake:1"));
  QElapsedTimer clock;
  qint64 last = -1, longest = 0, ticks = 0;
  QTimer ticker;
  QObject::connect(&ticker, &QTimer::timeout, [&] {
    const qint64 now = clock.elapsed();
    if (last >= 0) longest = std::max(longest, now - last);
    last = now;
    ++ticks;
  });
  clock.start();
  ticker.start(10);
  QString error;
  REQUIRE(s.window.importMesh(QString::fromStdString(bunny.string()), &error));
  const qint64 total = clock.elapsed();
  ticker.stop();
  std::cout << "background import: the bunny took " << total << " ms; the longest gap between 10 ms ticks was "
            << longest << " ms over " << ticks << " ticks\n";
  CHECK(ticks > 1);  // the loop turned while it ran

  // The instance holds the bunny: its mesh's bounds are the file's.
  const SceneObject& instance = s.doc().scene().objects.back();
  REQUIRE(instance.kind == ShapeKind::Mesh);
  const Aabb expected = MeshBlas(flattenImport(importScene(bunny))).bounds();
  const Aabb got = s.doc().scene().meshes.at(instance.mesh).blas->bounds();
  CHECK(got.lo == expected.lo);
  CHECK(got.hi == expected.hi);
}

TEST_CASE("drag and drop: a mesh file lands where it is dropped, a project opens", "[studio][import]") {
  const QTemporaryDir folder;
  const std::string terrain = writeTerrain(folder, 8);
  Studio s(makeBuiltinScene("sphereflake:1"));
  const std::size_t before = s.doc().scene().objects.size();

  const QPoint dropAt(s.viewport()->width() * 3 / 10, s.viewport()->height() * 4 / 10);
  dropFiles(s.window, {QString::fromStdString(terrain)}, dropAt);
  REQUIRE(waitFor([&] { return s.doc().scene().objects.size() == before + 1; }));
  const SceneObject& instance = s.doc().scene().objects.back();
  CHECK(instance.kind == ShapeKind::Mesh);
  CHECK(s.doc().undoStack()->count() == 1);

  // Its world centre projects back onto the dropped-on pixel.
  const Frame& frame = *s.viewport()->frame();
  const Aabb local = s.doc().scene().meshes.at(instance.mesh).blas->bounds();
  const glm::vec3 centre = instance.transform.translation + instance.transform.scale * local.center();
  const auto projected = PinholeCamera(frame.camera, frame.image.width, frame.image.height).project(centre);
  REQUIRE(projected);
  const QRectF image = s.viewport()->imageRect();
  const double scale = frame.image.width / image.width();
  CHECK(std::abs(projected->x - (dropAt.x() - image.left()) * scale) < 1.0);
  CHECK(std::abs(projected->y - (dropAt.y() - image.top()) * scale) < 1.0);

  // A project dropped on a modified document asks first; Discard opens it.
  const QString project = QDir(folder.path()).filePath("dropped.hgrid");
  saveProject(makeBuiltinScene("sphereflake:2"), project.toStdString());
  {
    test::BoxAnswerer discard(QMessageBox::Discard);
    dropFiles(s.window, {project}, dropAt);
    REQUIRE(waitFor([&] { return s.doc().filePath() == QFileInfo(project).absoluteFilePath(); }));
    CHECK(discard.asked == 1);
  }
  CHECK(s.doc().scene() == loadProject(project.toStdString()));

  // Anything else is refused.
  QMimeData text;
  text.setUrls({QUrl::fromLocalFile(QDir(folder.path()).filePath("notes.txt"))});
  QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &text, Qt::NoButton, Qt::NoModifier);
  enter.setAccepted(false);
  QApplication::sendEvent(&s.window, &enter);
  CHECK_FALSE(enter.isAccepted());
}

}  // namespace hgrid::studio
