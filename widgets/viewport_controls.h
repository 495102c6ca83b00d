// The studio's controls, written once: the mouse and keys of the viewport
// and the keys the menus bind. Help > Controls shows them (controlsHtml()),
// the viewport shows its own over its image when ? is pressed,
// and the README's table between `<!-- controls:begin -->` and
// `<!-- controls:end -->` is controlsMarkdown(), which a test
// (tests/studio/test_viewport_controls.cpp) holds it to.
#pragma once

#include <QString>
#include <QStringList>

#include <vector>

class QWidget;

namespace hgrid::studio {

struct ControlRow {
  QString section;      // "Mouse", "Keys (in the viewport)", ...
  QStringList inputs;   // alternatives, any of which does it ("Middle drag", "Alt + left drag")
  QString action;       // what it does
  QString actionName;   // the QAction whose shortcut this row names (objectName), if a menu's
};

// The rows, grouped by section in the order they are shown.
const std::vector<ControlRow>& controlRows();

// Each section a heading and a table, the inputs bold; then a note on undo.
// Without the window's keys: the mouse and the viewport's keys alone, and a
// note that Help > Controls has the rest (the viewport's own list).
QString controlsHtml(bool withWindowKeys = true);
// Help > Controls: controlsHtml() in a message box, until closed.
void showControlsDialog(QWidget* parent);
// One table of two columns (input, action), each section a bold row of its
// own: every line ends with a newline, none is blank.
QString controlsMarkdown();

}  // namespace hgrid::studio
