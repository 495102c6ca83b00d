// The studio's tests run Catch2 inside a QApplication (offscreen platform,
// set by CTest), so widgets, timers and queued signals work as in the studio.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <QApplication>
#include <QSettings>

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QApplication::setOrganizationName("HGridTests");  // keeps the tests' QSettings apart from a user's
  QApplication::setApplicationName("hgrid_studio_tests");
  QSettings().clear();  // every run starts from the defaults (overlays, layout, recent files)
  return Catch::Session().run(argc, argv);
}
