// What the property panel's pages (object_page.h, scene_page.h) share: the
// fields by name, for tests; the making of a number field, which passes its
// refusals on; and the flag that keeps the fields quiet while they are being
// set from the scene (or hidden, which may end an edit): a change then asks
// for nothing.
#pragma once

#include <QWidget>

#include <map>

class QString;

namespace hgrid::studio {

class NumberField;

class PropertyPage : public QWidget {
  Q_OBJECT

 public:
  explicit PropertyPage(QWidget* parent = nullptr) : QWidget(parent) {}

  // The page's field of that name, or null.
  QWidget* field(const QString& name) const;
  // Shows the scene (and selection) as they are now, the fields quiet.
  void refresh();

  // While one lives, the page's fields are quiet.
  class Quiet {
   public:
    explicit Quiet(PropertyPage& page) : m_page(page), m_was(page.m_refreshing) { page.m_refreshing = true; }
    ~Quiet() { m_page.m_refreshing = m_was; }
    Quiet(const Quiet&) = delete;
    Quiet& operator=(const Quiet&) = delete;

   private:
    PropertyPage& m_page;
    bool m_was;
  };

 Q_SIGNALS:
  void refused(const QString& message);

 protected:
  virtual void refreshFields() = 0;
  bool refreshing() const { return m_refreshing; }
  NumberField* addField(const QString& name, double lo, double hi, double step);
  // Names `widget` (its objectName too) for field().
  void addNamed(const QString& name, QWidget* widget);

 private:
  std::map<QString, QWidget*> m_fields;
  bool m_refreshing = false;
};

}  // namespace hgrid::studio
