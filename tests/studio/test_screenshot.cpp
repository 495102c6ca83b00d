// `hgrid-studio --screenshot` as the README's first command runs it where
// there is no display: the process exits 0 and the picture's viewport (the
// window's centre, between the docks) is a real rendering, not a blank. And
// what one run of the studio remembers (the recent files) the next finds.
#include <catch2/catch.hpp>

#include <QDir>
#include <QImage>
#include <QProcess>
#include <QSettings>
#include <QTemporaryDir>

#include <unordered_set>

#include "io/project_file.h"
#include "scene/builtin_scenes.h"
#include "studio_test_support.h"

TEST_CASE("studio: --screenshot writes the window with a rendered viewport", "[studio][screenshot]") {
  const QTemporaryDir folder;
  const QString shot = QDir(folder.path()).filePath("shot.png");
  QProcess studio;
  studio.setProcessEnvironment(hgrid::test::childStudioEnvironment(folder.path()));
  // 2 samples per pixel: a rendered viewport, and within the studio's minute
  // in the address build too (8, the default, took longer there).
  studio.start(HGRID_STUDIO_EXECUTABLE, {"builtin:sphereflake", "--screenshot", shot, "--spp", "2"});
  REQUIRE(studio.waitForFinished(120'000));
  INFO(studio.readAllStandardError().toStdString());
  REQUIRE(studio.exitStatus() == QProcess::NormalExit);
  REQUIRE(studio.exitCode() == 0);
  const QImage image(shot);
  REQUIRE_FALSE(image.isNull());
  const QRect centre(image.width() * 3 / 10, image.height() * 2 / 10, image.width() * 4 / 10, image.height() * 6 / 10);
  std::unordered_set<QRgb> colours;
  for (int y = centre.top(); y <= centre.bottom(); ++y)
    for (int x = centre.left(); x <= centre.right(); ++x) colours.insert(image.pixel(x, y));
  CHECK(colours.size() > 2000);
}

TEST_CASE("studio: --screenshot of a scene that cannot load exits non-zero with a message", "[studio][screenshot]") {
  const QTemporaryDir folder;
  QProcess studio;
  studio.setProcessEnvironment(hgrid::test::childStudioEnvironment(folder.path()));
  studio.start(HGRID_STUDIO_EXECUTABLE,
               {"/nonexistent/scene.hgrid", "--screenshot", QDir(folder.path()).filePath("never.png")});
  REQUIRE(studio.waitForFinished(60'000));
  CHECK(studio.exitCode() != 0);
  CHECK(studio.readAllStandardError().contains("/nonexistent/scene.hgrid"));
}

TEST_CASE("studio: the recent files of one run are there in the next", "[studio][files]") {
  const QTemporaryDir folder;
  QStringList projects;
  for (const char* name : {"first.hgrid", "second.hgrid"}) {
    projects.push_back(QDir(folder.path()).filePath(name));
    hgrid::saveProject(hgrid::makeBuiltinScene("sphereflake:1"), projects.back().toStdString());
  }
  // Two runs, each opening one project; the second starts where the first left its settings.
  for (const QString& project : projects) {
    QProcess studio;
    studio.setProcessEnvironment(hgrid::test::childStudioEnvironment(folder.path()));
    studio.start(HGRID_STUDIO_EXECUTABLE, {project, "--screenshot", QDir(folder.path()).filePath("shot.png"), "--spp", "1"});
    REQUIRE(studio.waitForFinished(120'000));
    INFO(studio.readAllStandardError().toStdString());
    REQUIRE(studio.exitCode() == 0);
  }
  const QSettings kept(QDir(folder.path()).filePath("config/HGrid/HGrid Studio.conf"), QSettings::IniFormat);
  CHECK(kept.value("files/recent").toStringList() == QStringList({projects[1], projects[0]}));
}
