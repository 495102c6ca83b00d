// The structure comparison as a user reaches it: Tools > Compare Structures…
// on the real window, the run on its background thread while the window
// keeps rendering, then the table read back. On the sphereflake and on the
// bunny (opened as the studio opens a mesh file) every structure's
// mismatches against brute force are 0; the rows are the engine's list of
// structures; Copy as CSV gives the table's cells; a run started during
// another and a window closed during a run end cleanly.
#include <catch2/catch.hpp>

#include <QClipboard>
#include <QGuiApplication>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>

#include "accel/accelerator.h"
#include "main_window.h"
#include "scene/builtin_scenes.h"
#include "structure_comparison_dock.h"
#include "studio_test_support.h"
#include "test_data.h"

namespace hgrid::studio {
namespace {

using test::waitFor;
constexpr auto kRunTimeout = std::chrono::minutes(3);

// The window on `scene`, shown, rendering few samples.
struct ComparisonStudio {
  explicit ComparisonStudio(Scene scene) : window(std::move(scene), {}) {
    window.setImportWorker(test::thisBinaryAsImportWorker());
    RenderOptions options = window.document().renderOptions();
    options.spp = 2;
    window.document().setRenderOptions(options);
    window.document().undoStack()->clear();
    window.resize(1100, 700);
    window.show();
    REQUIRE(QTest::qWaitForWindowExposed(&window));
  }
  StructureComparisonDock* dock() { return window.findChild<StructureComparisonDock*>("structureComparisonDock"); }
  QTableWidget* table() { return dock()->table(); }
  QString cell(int row, int column) { return table()->item(row, column) ? table()->item(row, column)->text() : QString(); }
  // Every row measured: each has its count of checked rays.
  bool complete() {
    if (table()->rowCount() == 0) return false;
    for (int r = 0; r < table()->rowCount(); ++r)
      if (cell(r, StructureComparisonDock::CheckedColumn).isEmpty()) return false;
    return true;
  }
  void runAndWait() {
    window.action("compareStructures")->trigger();
    REQUIRE(dock()->isVisible());
    REQUIRE(waitFor([&] { return !dock()->running() && complete(); }, kRunTimeout));
  }

  MainWindow window;
};

// RFC 4180 fields, written here apart from the dock's writer.
std::vector<QStringList> parseCsv(const QString& text) {
  std::vector<QStringList> rows;
  QStringList row;
  QString field;
  bool quoted = false;
  for (int i = 0; i < text.size(); ++i) {
    const QChar c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row << field;
      field.clear();
    } else if (c == '\n') {
      row << field;
      field.clear();
      rows.push_back(row);
      row.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  return rows;
}

// The structures and mismatches of a finished table.
void requireNoMismatches(ComparisonStudio& s) {
  const auto& kinds = comparedAccelKinds();
  REQUIRE(s.table()->rowCount() == int(kinds.size()));
  for (int r = 0; r < int(kinds.size()); ++r) {
    INFO(s.cell(r, StructureComparisonDock::StructureColumn).toStdString() << ": build "
         << s.cell(r, StructureComparisonDock::BuildColumn).toStdString());
    CHECK(s.cell(r, StructureComparisonDock::StructureColumn) == QString::fromUtf8(accelName(kinds[r]).data()));
    CHECK(s.cell(r, StructureComparisonDock::MismatchColumn) == "0");
    bool number = false;
    CHECK(s.cell(r, StructureComparisonDock::CheckedColumn).toULongLong(&number) > 0);
    CHECK(s.cell(r, StructureComparisonDock::PrimaryColumn).toDouble(&number) > 0.0);
    CHECK(number);
    s.cell(r, StructureComparisonDock::BuildColumn).toDouble(&number);
    CHECK(number);
  }
}

}  // namespace

TEST_CASE("comparison dock: no mismatches on the sphereflake, the engine's structures, CSV of the cells",
          "[studio][comparison]") {
  ComparisonStudio s(makeBuiltinScene("sphereflake"));
  test::waitForConvergedFrame(s.window);
  const Scene& scene = s.window.document().scene();
  s.window.document().setSelection({scene.objects[0].id, scene.objects[7].id});
  s.runAndWait();
  requireNoMismatches(s);
  for (int r = 0; r < s.table()->rowCount(); ++r) {
    bool number = false;
    s.cell(r, StructureComparisonDock::UpdateColumn).toDouble(&number);
    CHECK(number);  // the selection was updated
    s.cell(r, StructureComparisonDock::ShadowColumn).toDouble(&number);
    CHECK(number);  // the sphereflake has point lights
  }
  const QString setup = s.window.findChild<QLabel*>("comparisonSetup")->text();
  CHECK(setup.contains("threads"));
  CHECK(setup.contains("2 selected objects"));

  auto* copy = s.window.findChild<QPushButton*>("comparisonCopyCsv");
  REQUIRE(copy->isEnabled());
  QGuiApplication::clipboard()->clear();
  QTest::mouseClick(copy, Qt::LeftButton);
  const std::vector<QStringList> rows = parseCsv(QGuiApplication::clipboard()->text());
  REQUIRE(rows.size() == std::size_t(s.table()->rowCount()) + 1);
  for (int c = 0; c < s.table()->columnCount(); ++c) {
    REQUIRE(rows[0].size() == s.table()->columnCount());
    CHECK(rows[0][c] == s.table()->horizontalHeaderItem(c)->text());
  }
  for (int r = 0; r < s.table()->rowCount(); ++r) {
    REQUIRE(rows[r + 1].size() == s.table()->columnCount());
    for (int c = 0; c < s.table()->columnCount(); ++c) CHECK(rows[r + 1][c] == s.cell(r, c));
  }
}

TEST_CASE("comparison dock: no mismatches on the bunny opened as a mesh file", "[studio][comparison][data]") {
  HGRID_REQUIRE_DATA_DIR(data);
  ComparisonStudio s(makeBuiltinScene("sphereflake:1"));
  QString error;
  REQUIRE(s.window.openScene(QString::fromStdString((data / "stanford-bunny.obj").string()), &error));
  test::waitForConvergedFrame(s.window);
  s.runAndWait();
  requireNoMismatches(s);
  for (int r = 0; r < s.table()->rowCount(); ++r)
    CHECK(s.cell(r, StructureComparisonDock::UpdateColumn) == "no selection");
}

TEST_CASE("comparison dock: a run started during another replaces it, a scene without point lights says so",
          "[studio][comparison]") {
  Scene scene = makeBuiltinScene("sphereflake:3");
  scene.pointLights.clear();
  ComparisonStudio s(std::move(scene));
  s.window.action("compareStructures")->trigger();
  REQUIRE(s.dock()->running());
  s.window.findChild<QPushButton*>("comparisonRun")->click();  // again, at once
  REQUIRE(waitFor([&] { return !s.dock()->running() && s.complete(); }, kRunTimeout));
  requireNoMismatches(s);
  for (int r = 0; r < s.table()->rowCount(); ++r)
    CHECK(s.cell(r, StructureComparisonDock::ShadowColumn) == "no point lights");
}

TEST_CASE("comparison dock: closing the window during a run cancels it", "[studio][comparison]") {
  {
    ComparisonStudio s(makeBuiltinScene("sphereflake"));
    s.window.action("compareStructures")->trigger();
    REQUIRE(s.dock()->running());
    // Past the rays and brute force: building and tracing.
    const auto* progress = s.window.findChild<QProgressBar*>("comparisonProgress");
    REQUIRE(waitFor([&] { return progress->value() >= 2; }, kRunTimeout));
    REQUIRE(s.dock()->running());
    s.window.close();
  }  // the window goes with the run still going: its destructor cancels and joins
  SUCCEED("the window closed during a run");
}

}  // namespace hgrid::studio
