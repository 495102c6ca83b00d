// A numeric field that refuses what the engine must never see: text that is
// not a number, NaN, an infinity, or a value outside the field's range is
// refused in the field (a red frame and a message under the mouse, the old
// value back) and never emitted. Up / Down step the value. Every value
// emitted between focusing the field and leaving it carries one interaction
// id, so the undo commands of one field edit merge into one step. An empty
// field shows that the selected objects differ.
#pragma once

#include <QLineEdit>

#include <optional>

namespace hgrid::studio {

class NumberField : public QLineEdit {
  Q_OBJECT

 public:
  NumberField(double minimum, double maximum, double step, QWidget* parent = nullptr);

  void setValue(std::optional<double> value);  // none: the selected objects differ
  std::optional<double> value() const { return m_value; }
  double minimum() const { return m_minimum; }
  double maximum() const { return m_maximum; }

  // Parses `text` for this field: the value, or why it is refused.
  std::optional<double> parse(const QString& text, QString* why) const;

 Q_SIGNALS:
  void valueEdited(double value, quint64 interaction);
  void refused(const QString& message);

 protected:
  void focusInEvent(QFocusEvent* event) override;
  void focusOutEvent(QFocusEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void commit();
  void emitValue(double value);
  void showRefusal(const QString& message);

  double m_minimum, m_maximum, m_step;
  std::optional<double> m_value;
  quint64 m_interaction = 0;
};

}  // namespace hgrid::studio
