// The controls are written once (widgets/viewport_controls.h): the README's
// table is the Markdown they render, every key a menu binds is among them,
// Help > Controls shows their HTML, and ? shows them over the viewport.
#include <catch2/catch.hpp>

#include <QAction>
#include <QApplication>
#include <QFile>
#include <QKeySequence>
#include <QMessageBox>
#include <QTest>
#include <QTimer>

#include <cstdio>
#include <set>

#include "main_window.h"
#include "scene/builtin_scenes.h"
#include "studio_test_support.h"
#include "viewport_controls.h"
#include "viewport_widget.h"

#ifndef HGRID_SOURCE_DIR
#error "HGRID_SOURCE_DIR: the project's source folder, where README.md is"
#endif

namespace hgrid::studio {
namespace {

const QString kBegin = "<!-- controls:begin -->";
const QString kEnd = "<!-- controls:end -->";

// The lines strictly between the markers, each ending with a newline;
// empty when a marker is missing.
QString readmeControls(bool* found) {
  QFile file(QStringLiteral(HGRID_SOURCE_DIR "/README.md"));
  REQUIRE(file.open(QIODevice::ReadOnly | QIODevice::Text));
  const QStringList lines = QString::fromUtf8(file.readAll()).split('\n');
  const qsizetype begin = lines.indexOf(kBegin);
  const qsizetype end = lines.indexOf(kEnd);
  *found = begin >= 0 && end > begin;
  QString block;
  if (*found)
    for (qsizetype i = begin + 1; i < end; ++i) block += lines[i] + '\n';
  return block;
}

}  // namespace

TEST_CASE("controls: README.md holds the table the code renders", "[studio][controls]") {
  bool found = false;
  const QString readme = readmeControls(&found);
  const QString expected = controlsMarkdown();
  if (!found || readme != expected)  // unwrapped, to paste into README.md
    std::printf("README.md wants, between the lines %s and %s, exactly this:\n%s\n%s%s\n", qPrintable(kBegin),
                qPrintable(kEnd), qPrintable(kBegin), qPrintable(expected), qPrintable(kEnd));
  REQUIRE(found);
  CHECK(readme.toStdString() == expected.toStdString());
}

TEST_CASE("controls: the Markdown and the HTML have every row, grouped by section", "[studio][controls]") {
  const std::vector<ControlRow>& rows = controlRows();
  const QString markdown = controlsMarkdown();
  const QString html = controlsHtml();
  std::set<QString> sections;
  QString last;
  for (const ControlRow& row : rows) {
    REQUIRE_FALSE(row.inputs.isEmpty());
    if (row.section != last) {
      CHECK(sections.insert(row.section).second);  // a section's rows are together
      last = row.section;
    }
    CHECK(markdown.contains("| " + row.inputs.front()));
    CHECK(html.contains(row.action.toHtmlEscaped()));
    for (const QString& input : row.inputs) CHECK(html.contains("<b>" + input.toHtmlEscaped() + "</b>"));
  }
  CHECK(sections.size() == 3);
  // The viewport's own list: the mouse and its keys, not the menus'.
  const QString own = controlsHtml(false);
  for (const ControlRow& row : rows) {
    const bool menus = row.section == "Keys (anywhere in the window)";
    CHECK(own.contains("<td>" + row.action.toHtmlEscaped() + "</td>") == !menus);
  }
  // The header, the separator, one line per section and one per row.
  CHECK(markdown.count('\n') == qsizetype(2 + sections.size() + rows.size()));
  CHECK(markdown.endsWith("|\n"));
  CHECK_FALSE(markdown.contains("\n\n"));
}

TEST_CASE("controls: every key a menu binds is in the table, under that key", "[studio][controls]") {
  MainWindow window(makeBuiltinScene("sphereflake:1"), {});
  std::set<QString> named;
  for (const ControlRow& row : controlRows()) {
    if (row.actionName.isEmpty()) continue;
    CHECK(named.insert(row.actionName).second);
    QAction* action = window.action(row.actionName);
    INFO("row for " << row.actionName.toStdString());
    REQUIRE(action);
    // One of the row's inputs is one of the action's keys.
    bool listed = false;
    for (const QString& input : row.inputs)
      listed = listed || action->shortcuts().contains(QKeySequence::fromString(input, QKeySequence::PortableText));
    CHECK(listed);
  }
  for (QAction* action : window.findChildren<QAction*>()) {
    if (action->shortcuts().isEmpty() || action->objectName().isEmpty()) continue;
    INFO("the action " << action->objectName().toStdString() << " ("
                       << action->shortcut().toString(QKeySequence::PortableText).toStdString() << ")");
    CHECK(named.contains(action->objectName()));
  }
}

TEST_CASE("controls: Help > Controls shows the table", "[studio][controls]") {
  MainWindow window(makeBuiltinScene("sphereflake:1"), {});
  QString shown;
  QTimer::singleShot(0, [&] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      shown = box->text();
      box->accept();
    }
  });
  window.action("controls")->trigger();
  CHECK(shown == controlsHtml());
  CHECK(window.action("controls")->shortcuts().contains(QKeySequence(Qt::Key_F1)));
}

TEST_CASE("controls: ? shows the table over the viewport, ? or Esc hides it", "[studio][controls]") {
  test::Studio s(makeBuiltinScene("sphereflake:1"));
  REQUIRE(test::waitForConvergedFrame(s.window));  // no frame comes to change the image meanwhile
  ViewportWidget* view = s.viewport();
  const QImage plain = view->grab().toImage();
  CHECK_FALSE(view->controlsShown());
  QTest::keyClick(view, Qt::Key_Question, Qt::ShiftModifier, 10);
  CHECK(view->controlsShown());
  CHECK(view->grab().toImage() != plain);
  QTest::keyClick(view, Qt::Key_Question, Qt::ShiftModifier, 10);
  CHECK_FALSE(view->controlsShown());
  CHECK(view->grab().toImage() == plain);
  QTest::keyClick(view, Qt::Key_Question, Qt::ShiftModifier, 10);
  REQUIRE(view->controlsShown());
  QTest::keyClick(view, Qt::Key_Escape, {}, 10);
  CHECK_FALSE(view->controlsShown());
}

}  // namespace hgrid::studio
