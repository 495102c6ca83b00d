#include "viewport_controls.h"

#include <QMessageBox>

namespace hgrid::studio {

namespace {

const QString kMouse = "Mouse";
const QString kViewportKeys = "Keys (in the viewport)";
const QString kWindowKeys = "Keys (anywhere in the window)";

// "A", "A or B", "A, B or C", each input wrapped in `open` and `close`.
QString joined(const QStringList& inputs, const QString& open, const QString& close) {
  QString text;
  for (qsizetype i = 0; i < inputs.size(); ++i) {
    if (i > 0) text += i + 1 == inputs.size() ? " or " : ", ";
    text += open + inputs[i] + close;
  }
  return text;
}

QString markdownCell(QString text) { return text.replace('|', "\\|"); }

}  // namespace

const std::vector<ControlRow>& controlRows() {
  static const std::vector<ControlRow> rows{
      {kMouse, {"Left click"}, "select the object under the mouse", {}},
      {kMouse, {"Ctrl / Shift + left click"}, "add to or remove from the selection", {}},
      {kMouse,
       {"Left drag on an object"},
       "move the selection in the plane through the picked point, parallel to the image (the paper's Fig. 6); "
       "the whole drag is one undo step",
       {}},
      {kMouse, {"Left drag on a gizmo handle"}, "move the selection along that axis (red x, green y, blue z)", {}},
      {kMouse, {"Left drag on the gizmo centre"}, "move the selection in the plane through it, parallel to the image", {}},
      {kMouse, {"Shift + left drag on the gizmo centre"}, "scale the selection", {}},
      {kMouse, {"Another button during a drag"}, "cancel the drag", {}},
      {kMouse, {"Middle drag", "Alt + left drag"}, "orbit about the target", {}},
      {kMouse, {"Shift + middle drag", "Alt + middle drag"}, "pan", {}},
      {kMouse, {"Wheel", "Ctrl + middle drag", "Alt + right drag"}, "dolly", {}},
      {kViewportKeys, {"F"}, "frame the selection", {}},
      {kViewportKeys, {"Home"}, "frame the whole scene", {}},
      {kViewportKeys, {"S"}, "scale the selection with the mouse; click to keep, Esc or right click to cancel", {}},
      {kViewportKeys,
       {"Delete", "Backspace"},
       "delete the selection (undo brings it back, with its id, name, material and place)",
       "delete"},
      {kViewportKeys, {"Esc"}, "cancel a drag; hide the controls ? shows", {}},
      {kViewportKeys,
       {"Space"},
       "play or pause the motion paths (the document keeps the authored positions)",
       "playAnimation"},
      {kViewportKeys, {"?"}, "show or hide these controls over the image", {}},
      {kWindowKeys, {"Ctrl+N"}, "a new, empty scene", "new"},
      {kWindowKeys, {"Ctrl+O"}, "open a project or a mesh file", "open"},
      {kWindowKeys, {"Ctrl+S"}, "save", "save"},
      {kWindowKeys, {"Ctrl+Shift+S"}, "save as", "saveAs"},
      {kWindowKeys, {"Ctrl+Z"}, "undo", "undo"},
      {kWindowKeys, {"Ctrl+Shift+Z"}, "redo", "redo"},
      {kWindowKeys, {"Ctrl+A"}, "select every object", "selectAll"},
      {kWindowKeys, {"Shift+D"}, "duplicate the selection", "duplicate"},
      {kWindowKeys, {"Ctrl+,"}, "preferences", "preferences"},
      {kWindowKeys, {"F1"}, "show these controls (Help → Controls)", "controls"},
      {kWindowKeys, {"Ctrl+Q"}, "quit", "quit"},
  };
  return rows;
}

QString controlsHtml(bool withWindowKeys) {
  QString html;
  QString section;
  for (const ControlRow& row : controlRows()) {
    if (!withWindowKeys && row.section == kWindowKeys) continue;
    if (row.section != section) {
      if (!section.isEmpty()) html += "</table>\n";
      section = row.section;
      html += "<h3>" + section.toHtmlEscaped() + "</h3>\n<table>\n";
    }
    QStringList inputs;
    for (const QString& input : row.inputs) inputs.push_back(input.toHtmlEscaped());
    html += "<tr><td>" + joined(inputs, "<b>", "</b>") + "</td><td>" + row.action.toHtmlEscaped() + "</td></tr>\n";
  }
  if (!section.isEmpty()) html += "</table>\n";
  html += "<p>Moving the camera is not an undo step; every change of the scene is.</p>";
  if (!withWindowKeys) html += "<p>Help → Controls (F1) lists the menus' keys too.</p>";
  return html;
}

void showControlsDialog(QWidget* parent) {
  QMessageBox box(parent);
  box.setWindowTitle(QObject::tr("Controls"));
  box.setTextFormat(Qt::RichText);
  box.setText(controlsHtml());
  box.exec();
}

QString controlsMarkdown() {
  QString markdown = "| Input | Action |\n|---|---|\n";
  QString section;
  for (const ControlRow& row : controlRows()) {
    if (row.section != section) {
      section = row.section;
      markdown += "| **" + markdownCell(section) + "** | |\n";
    }
    markdown += "| " + markdownCell(joined(row.inputs, {}, {})) + " | " + markdownCell(row.action) + " |\n";
  }
  return markdown;
}

}  // namespace hgrid::studio
