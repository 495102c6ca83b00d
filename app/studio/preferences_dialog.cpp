#include "preferences_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QSpinBox>
#include <QThread>
#include <QVBoxLayout>

namespace hgrid::studio {

PreferencesDialog::PreferencesDialog(const settings::Preferences& p, QWidget* parent) : QDialog(parent) {
  setObjectName("preferencesDialog");
  setWindowTitle(tr("Preferences"));

  m_threads = new QSpinBox(this);
  m_threads->setObjectName("threads");
  m_threads->setRange(0, settings::kMaxThreads);
  m_threads->setSpecialValueText(tr("Every core (%1)").arg(QThread::idealThreadCount()));
  m_threads->setValue(p.threads);
  m_threads->setToolTip(tr("Threads the viewport traces on; a change restarts the render"));

  m_autosave = new QSpinBox(this);
  m_autosave->setObjectName("autosaveSeconds");
  m_autosave->setRange(0, settings::kMaxAutosaveSeconds);
  m_autosave->setSuffix(tr(" s"));
  m_autosave->setSpecialValueText(tr("Off"));
  m_autosave->setValue(p.autosaveSeconds);
  m_autosave->setToolTip(tr("How often unsaved changes are written to a recovery file"));

  m_previews = new QCheckBox(tr("Coarse preview passes after each change"), this);
  m_previews->setObjectName("previews");
  m_previews->setChecked(p.previews);

  m_structure = new QComboBox(this);
  m_structure->setObjectName("defaultStructure");
  for (AccelKind kind : allAccelKinds()) {
    if (kind == AccelKind::Brute) continue;  // an oracle, not a structure to edit with
    m_structure->addItem(QString::fromUtf8(accelName(kind).data()), int(kind));
  }
  m_structure->setCurrentIndex(m_structure->findData(int(p.defaultStructure)));
  m_structure->setToolTip(tr("The structure of new scenes and of mesh files opened as scenes"));

  auto* form = new QFormLayout;
  form->addRow(tr("Tracing &threads:"), m_threads);
  form->addRow(tr("&Autosave every:"), m_autosave);
  form->addRow(tr("&Previews:"), m_previews);
  form->addRow(tr("&Default structure:"), m_structure);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(buttons);
}

settings::Preferences PreferencesDialog::preferences() const {
  settings::Preferences p;
  p.threads = m_threads->value();
  p.autosaveSeconds = m_autosave->value();
  p.previews = m_previews->isChecked();
  p.defaultStructure = AccelKind(m_structure->currentData().toInt());
  return p;
}

}  // namespace hgrid::studio
