#include "number_field.h"

#include <QKeyEvent>
#include <QLocale>
#include <QToolTip>

#include <algorithm>
#include <cmath>

#include "studio_types.h"

namespace hgrid::studio {

NumberField::NumberField(double minimum, double maximum, double step, QWidget* parent)
    : QLineEdit(parent), m_minimum(minimum), m_maximum(maximum), m_step(step) {
  setAlignment(Qt::AlignRight);
  setMinimumWidth(60);
  connect(this, &QLineEdit::editingFinished, this, &NumberField::commit);
  connect(this, &QLineEdit::textEdited, this, [this] { setStyleSheet({}); });
}

void NumberField::setValue(std::optional<double> value) {
  m_value = value;
  if (hasFocus() && isModified()) return;  // never overwrite what the user is typing
  setText(value ? QLocale::c().toString(*value, 'g', 7) : QString());
  setPlaceholderText(value ? QString() : tr("mixed"));
  setModified(false);
}

std::optional<double> NumberField::parse(const QString& text, QString* why) const {
  bool ok = false;
  const double v = QLocale::c().toDouble(text.trimmed(), &ok);
  // QLocale reads "nan" and "inf" as numbers: refuse them by value.
  if (!ok) {
    if (why) *why = tr("'%1' is not a number").arg(text.trimmed());
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    if (why) *why = tr("%1 is not a finite number").arg(text.trimmed());
    return std::nullopt;
  }
  if (v < m_minimum || v > m_maximum) {
    if (why)
      *why = tr("%1 is outside [%2, %3]")
                 .arg(QLocale::c().toString(v, 'g', 7), QLocale::c().toString(m_minimum, 'g', 7),
                      QLocale::c().toString(m_maximum, 'g', 7));
    return std::nullopt;
  }
  return v;
}

void NumberField::commit() {
  if (!isModified()) return;
  setModified(false);
  if (text().trimmed().isEmpty() && !m_value) return;  // still mixed
  QString why;
  const auto v = parse(text(), &why);
  if (!v) {
    showRefusal(why);
    setValue(m_value);
    return;
  }
  emitValue(*v);
}

void NumberField::emitValue(double value) {
  setStyleSheet({});
  if (m_interaction == 0) m_interaction = newInteraction();
  m_value = value;
  setText(QLocale::c().toString(value, 'g', 7));
  Q_EMIT valueEdited(value, m_interaction);
}

void NumberField::showRefusal(const QString& message) {
  setStyleSheet("QLineEdit { border: 2px solid #e04040; }");
  setToolTip(message);
  QToolTip::showText(mapToGlobal(QPoint(0, height())), message, this);
  Q_EMIT refused(message);
}

void NumberField::focusInEvent(QFocusEvent* event) {
  m_interaction = newInteraction();
  QLineEdit::focusInEvent(event);
}

void NumberField::focusOutEvent(QFocusEvent* event) {
  QLineEdit::focusOutEvent(event);  // editingFinished commits first
  m_interaction = 0;
}

void NumberField::keyPressEvent(QKeyEvent* event) {
  if ((event->key() == Qt::Key_Up || event->key() == Qt::Key_Down) && m_value) {
    const double next = std::clamp(*m_value + (event->key() == Qt::Key_Up ? m_step : -m_step), m_minimum, m_maximum);
    emitValue(next);
    return;
  }
  QLineEdit::keyPressEvent(event);
}

}  // namespace hgrid::studio
