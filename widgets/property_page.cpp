#include "property_page.h"

#include "number_field.h"

namespace hgrid::studio {

QWidget* PropertyPage::field(const QString& name) const {
  const auto it = m_fields.find(name);
  return it == m_fields.end() ? nullptr : it->second;
}

void PropertyPage::refresh() {
  const Quiet quiet(*this);
  refreshFields();
}

NumberField* PropertyPage::addField(const QString& name, double lo, double hi, double step) {
  auto* f = new NumberField(lo, hi, step);
  addNamed(name, f);
  connect(f, &NumberField::refused, this, &PropertyPage::refused);
  return f;
}

void PropertyPage::addNamed(const QString& name, QWidget* widget) {
  widget->setObjectName(name);
  m_fields[name] = widget;
}

}  // namespace hgrid::studio
