// A project whose mesh file is missing, opened through the real window's
// openScene: it opens with one warning naming
// the file, the instance is marked in the outliner, the property panel and
// the status bar, renders and picks as the unit box (brute force over the
// scene is the oracle of where it is), and saving writes the mesh entries
// and objects back as they were read (the file's bytes are the oracle).
// Started on such a project, the studio opens it too; hgrid itself refuses
// it (tests/app, the *_missing_mesh_project CLI tests).
#include <catch2/catch.hpp>

#include <QIcon>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMessageBox>
#include <QProcess>
#include <QTest>

#include <filesystem>

#include "io/project_file.h"
#include "main_window.h"
#include "missing_mesh_notice.h"
#include "outliner_dock.h"
#include "property_panel.h"
#include "render/pinhole_camera.h"
#include "scene/builtin_scenes.h"
#include "studio_test_support.h"
#include "temp_file.h"
#include "viewport_widget.h"

namespace hgrid::studio {
namespace {

namespace fs = std::filesystem;
using test::waitFor;

constexpr const char* kTetrahedronObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
constexpr SceneObjectId kHereId = 1, kGoneId = 2;

// here.obj is there; gone.obj was there when the project was written in the
// engine's own form (so a save that keeps everything gives the same bytes),
// then deleted.
struct MissingMeshFolder {
  test::TempDir dir{"studio-missing-mesh"};
  fs::path project = dir.path / "p.hgrid";
  fs::path gone = dir.path / "gone.obj";

  MissingMeshFolder() {
    test::writeText(dir.path / "here.obj", kTetrahedronObj);
    test::writeText(gone, kTetrahedronObj);
    test::writeText(project, R"({"format": "hgrid-project", "version": 1, "name": "missing",
      "camera": {"from": [0, -6, 2], "at": [0, 0, 0.5], "up": [0, 0, 1], "fov": 40},
      "background": [0.1, 0.2, 0.3],
      "materials": [{"name": "grey"}, {"name": "red", "baseColor": [0.9, 0.1, 0.1]}],
      "meshes": [{"name": "here", "path": "here.obj"}, {"name": "gone", "path": "gone.obj"}],
      "objects": [{"id": 1, "name": "tetra", "kind": "mesh", "mesh": 0,
                   "transform": {"translation": [-2.5, 0, 0]}},
                  {"id": 2, "name": "statue", "kind": "mesh", "mesh": 1, "material": 1,
                   "transform": {"translation": [0.5, 0, 0.5], "rotation": [0.9659258, 0, 0, 0.2588190],
                                 "scale": [1.2, 1.2, 1.2]}}],
      "pointLights": [{"position": [2, -5, 6], "intensity": [60, 60, 60]}]})");
    saveProject(loadProject(project), project);
    fs::remove(gone);
  }
};

QJsonValue entry(const fs::path& file, const char* key) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(test::readText(file))).object().value(key);
}

}  // namespace

TEST_CASE("studio: a project whose mesh file is missing opens with a placeholder, and saving keeps its entry",
          "[studio][files][missing]") {
  MissingMeshFolder folder;
  const QString goneName = QString::fromStdString(folder.gone.lexically_normal().string());

  MainWindow window(makeBuiltinScene("sphereflake:1"), {});
  window.setImportWorker(test::thisBinaryAsImportWorker());
  RenderOptions options = window.document().renderOptions();
  options.spp = 2;
  window.document().setRenderOptions(options);
  window.resize(900, 600);
  window.show();
  REQUIRE(QTest::qWaitForWindowExposed(&window));

  QString error;
  REQUIRE(window.openScene(QString::fromStdString(folder.project.string()), &error));
  INFO(error.toStdString());
  const Scene& scene = window.document().scene();
  REQUIRE(scene.meshes.size() == 2);
  CHECK_FALSE(scene.meshes[0].isMissing());
  CHECK(scene.meshes[1].isMissing());
  CHECK(window.document().filePath() == QString::fromStdString(fs::absolute(folder.project).string()));
  CHECK_FALSE(window.document().isModified());

  // One warning, not modal, naming the missing file and not the one there.
  QMessageBox* box = window.missingMeshNotice()->warningBox();
  REQUIRE(box);
  CHECK(box->isVisible());
  CHECK(box->windowModality() == Qt::NonModal);
  CHECK(box->text().contains(goneName));
  CHECK(box->text().contains("no such mesh file"));
  CHECK_FALSE(box->text().contains("here.obj"));
  auto* note = window.findChild<QLabel*>("missingMeshesNote");
  REQUIRE(note);
  CHECK(note->isVisible());
  CHECK(note->text().contains("1 mesh missing"));
  CHECK(note->toolTip().contains(goneName));

  // The outliner marks the placeholder's instance, and only it.
  OutlinerModel* model = window.outliner()->model();
  const QModelIndex gone = model->indexOf(kGoneId), here = model->indexOf(kHereId);
  REQUIRE(gone.isValid());
  REQUIRE(here.isValid());
  CHECK_FALSE(gone.data(Qt::DecorationRole).value<QIcon>().isNull());
  CHECK(gone.data(Qt::ToolTipRole).toString().contains(goneName));
  CHECK(model->indexOf(kGoneId, OutlinerModel::KindColumn).data().toString() == "mesh: gone (missing)");
  CHECK(here.data(Qt::DecorationRole).isNull());
  CHECK(here.data(Qt::ToolTipRole).isNull());
  CHECK(model->indexOf(kHereId, OutlinerModel::KindColumn).data().toString() == "mesh: here");

  // It renders: at the projected centre of the instance the brute-force ray
  // hits it, and the frame there is not the background.
  REQUIRE(waitFor([&] {
    const auto& f = window.viewport()->frame();
    const QSize want = window.viewport()->wantedRenderSize();
    return f && f->image.width == want.width() && f->image.height == want.height() && f->samplesPerPixel >= 1;
  }));
  const auto frame = test::waitForConvergedFrame(window);
  REQUIRE(frame);
  const int width = frame->image.width, height = frame->image.height;
  const auto centre = PinholeCamera(scene.camera, width, height).project(scene.find(kGoneId)->transform.translation);
  REQUIRE(centre);
  const int px = int(centre->x), py = int(centre->y);
  const auto hit = test::hitAtPixel(scene, px, py, width, height);
  REQUIRE(hit);
  CHECK(hit->id == kGoneId);
  const glm::vec3 colour = frame->image.pixels[std::size_t(py) * std::size_t(width) + std::size_t(px)];
  CHECK(glm::length(colour - scene.background) > 0.05f);

  // It picks: a click there selects it, and the panel names the missing file.
  QTest::mouseClick(window.viewport(), Qt::LeftButton, {}, test::widgetPosOfPixel(window, px, py));
  REQUIRE(waitFor([&] { return window.document().selection() == ObjectIds{kGoneId}; }));
  auto* panelNote = qobject_cast<QLabel*>(window.propertyPanel()->field("missingMesh"));
  REQUIRE(panelNote);
  CHECK(panelNote->isVisibleTo(window.propertyPanel()));
  CHECK(panelNote->text().contains(goneName));
  window.document().setSelection({kHereId});
  CHECK_FALSE(panelNote->isVisibleTo(window.propertyPanel()));

  // Saved to a new file, the mesh entries, the objects and in fact every
  // byte are those read.
  const fs::path copy = folder.dir.path / "copy.hgrid";
  window.document().saveAs(QString::fromStdString(copy.string()));
  CHECK(entry(copy, "meshes") == entry(folder.project, "meshes"));
  CHECK(entry(copy, "objects") == entry(folder.project, "objects"));
  CHECK(entry(copy, "meshes").toArray().at(1).toObject().value("path").toString() == "gone.obj");
  CHECK(test::readText(copy) == test::readText(folder.project));

  // With the file back, the saved project loads whole: the reference is the file's.
  test::writeText(folder.gone, kTetrahedronObj);
  const Scene whole = loadProject(copy);
  CHECK_FALSE(whole.meshes[1].isMissing());
  CHECK(whole.meshes[1].blas->mesh().triangleCount() == 4);
  CHECK(whole.objects == scene.objects);
}

TEST_CASE("studio: a project whose meshes are all there opens without a warning", "[studio][files][missing]") {
  MissingMeshFolder folder;
  test::writeText(folder.gone, kTetrahedronObj);
  MainWindow window(makeBuiltinScene("sphereflake:1"), {});
  window.setImportWorker(test::thisBinaryAsImportWorker());
  window.show();
  REQUIRE(window.openScene(QString::fromStdString(folder.project.string())));
  CHECK_FALSE(window.missingMeshNotice()->warningBox());
  CHECK_FALSE(window.findChild<QLabel*>("missingMeshesNote")->isVisible());
  CHECK(window.outliner()->model()->indexOf(kGoneId).data(Qt::DecorationRole).isNull());
}

TEST_CASE("studio: started on a project whose mesh file is missing, it opens it and warns on stderr",
          "[studio][screenshot][missing]") {
  MissingMeshFolder folder;
  const fs::path shot = folder.dir.path / "shot.png";
  QProcess studio;
  studio.setProcessEnvironment(test::childStudioEnvironment(QString::fromStdString(folder.dir.path.string())));
  studio.start(HGRID_STUDIO_EXECUTABLE, {QString::fromStdString(folder.project.string()), "--screenshot",
                                         QString::fromStdString(shot.string()), "--spp", "1"});
  REQUIRE(studio.waitForFinished(120'000));
  const QString err = QString::fromUtf8(studio.readAllStandardError());
  INFO(err.toStdString());
  CHECK(studio.exitCode() == 0);
  const std::string warning = "hgrid-studio: warning: " + folder.project.string() +
                              ": /meshes/1/path: no such mesh file: " + folder.gone.lexically_normal().string();
  CHECK(err.contains(QString::fromStdString(warning)));
  CHECK(fs::is_regular_file(shot));
}

}  // namespace hgrid::studio
