// The studio's tests run Catch2 inside a QApplication (offscreen platform,
// set by CTest), so widgets, timers and queued signals work as in the studio.
// Each run keeps its QSettings, its application data (the autosave's
// recovery files), caches and runtime files in a folder of its own, empty at
// the start (studio_folders.h): CTest runs test cases as parallel processes,
// and a user's settings or files (or another case's) must not change what a
// case sees. HGRID_DCHECK is on (core/base/check.h), as in every test
// binary. This binary answers --import-worker, so windows import in a child
// process of it, as the studio's do in the studio's own executable
// (io/import_worker.h, studio_test_support.h). Catch2's session is
// tests/catch_runner.h.

#include <QApplication>
#include <QTemporaryDir>

#include "base/check.h"
#include "catch_runner.h"
#include "io/import_worker.h"
#include "studio_folders.h"

int main(int argc, char** argv) {
  if (const auto code = hgrid::runImportWorkerIfAsked(argc, argv)) return *code;
  hgrid::setDebugChecksEnabled(true);
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  const QTemporaryDir home;
  hgrid::test::useStudioFolders(home.path());
  QApplication app(argc, argv);
  QApplication::setOrganizationName("HGridTests");
  QApplication::setApplicationName("hgrid_studio_tests");
  return hgrid::test::runCatchSession(argc, argv);
}
