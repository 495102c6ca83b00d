// Edit → Preferences: tracing threads, the autosave interval, preview passes
// on or off, and the structure of new scenes and opened mesh files. The
// dialog only edits a settings::Preferences value; the main window stores it
// and applies it (a new thread count restarts the render session from the
// document, which is the editor's truth, so nothing is lost).
#pragma once

#include <QDialog>

#include "studio_settings.h"

class QCheckBox;
class QComboBox;
class QSpinBox;

namespace hgrid::studio {

class PreferencesDialog : public QDialog {
  Q_OBJECT

 public:
  explicit PreferencesDialog(const settings::Preferences& preferences, QWidget* parent = nullptr);
  settings::Preferences preferences() const;

 private:
  QSpinBox* m_threads = nullptr;
  QSpinBox* m_autosave = nullptr;
  QCheckBox* m_previews = nullptr;
  QComboBox* m_structure = nullptr;
};

}  // namespace hgrid::studio
