// `hgrid-studio --screenshot` as the README's first command runs it where
// there is no display: the process exits 0 and the picture's viewport (the
// window's centre, between the docks) is a real rendering, not a blank.
#include <catch2/catch.hpp>

#include <QImage>
#include <QProcess>

#include <unordered_set>

#include "temp_file.h"

TEST_CASE("studio: --screenshot writes the window with a rendered viewport", "[studio][screenshot]") {
  hgrid::test::TempFile shot("hgrid_studio_screenshot.png");
  QProcess studio;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("QT_QPA_PLATFORM", "offscreen");
  studio.setProcessEnvironment(env);
  studio.start(HGRID_STUDIO_EXECUTABLE,
               {"builtin:sphereflake", "--screenshot", QString::fromStdString(shot.path.string())});
  REQUIRE(studio.waitForFinished(120'000));
  INFO(studio.readAllStandardError().toStdString());
  REQUIRE(studio.exitStatus() == QProcess::NormalExit);
  REQUIRE(studio.exitCode() == 0);
  const QImage image(QString::fromStdString(shot.path.string()));
  REQUIRE_FALSE(image.isNull());
  const QRect centre(image.width() * 3 / 10, image.height() * 2 / 10, image.width() * 4 / 10, image.height() * 6 / 10);
  std::unordered_set<QRgb> colours;
  for (int y = centre.top(); y <= centre.bottom(); ++y)
    for (int x = centre.left(); x <= centre.right(); ++x) colours.insert(image.pixel(x, y));
  CHECK(colours.size() > 2000);
}

TEST_CASE("studio: --screenshot of a scene that cannot load exits non-zero with a message", "[studio][screenshot]") {
  QProcess studio;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("QT_QPA_PLATFORM", "offscreen");
  studio.setProcessEnvironment(env);
  studio.start(HGRID_STUDIO_EXECUTABLE, {"/nonexistent/scene.hgrid", "--screenshot", "/tmp/never.png"});
  REQUIRE(studio.waitForFinished(60'000));
  CHECK(studio.exitCode() != 0);
  CHECK(studio.readAllStandardError().contains("/nonexistent/scene.hgrid"));
}
