#include "property_panel.h"

#include <QScrollArea>
#include <QStackedWidget>

#include "scene_page.h"

namespace hgrid::studio {

PropertyPanel::PropertyPanel(QWidget* parent) : QDockWidget(tr("Properties"), parent) {
  setObjectName("propertyPanel");
  m_pages = new QStackedWidget(this);
  m_scenePage = new ScenePage;
  m_objectPage = new ObjectPage;
  m_pages->addWidget(m_scenePage);
  m_pages->addWidget(m_objectPage);
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setWidget(m_pages);
  setWidget(scroll);

  connect(m_objectPage, &ObjectPage::transformsRequested, this, &PropertyPanel::transformsRequested);
  connect(m_objectPage, &ObjectPage::renameRequested, this, &PropertyPanel::renameRequested);
  connect(m_objectPage, &ObjectPage::materialRequested, this, &PropertyPanel::materialRequested);
  connect(m_scenePage, &ScenePage::settingsRequested, this, &PropertyPanel::settingsRequested);
  connect(m_scenePage, &ScenePage::renderOptionsRequested, this, &PropertyPanel::renderOptionsRequested);
  connect(m_scenePage, &ScenePage::fieldOfViewRequested, this, &PropertyPanel::fieldOfViewRequested);
  for (PropertyPage* page : {static_cast<PropertyPage*>(m_objectPage), static_cast<PropertyPage*>(m_scenePage)})
    connect(page, &PropertyPage::refused, this, &PropertyPanel::refused);
}

QWidget* PropertyPanel::field(const QString& name) const {
  if (QWidget* f = m_objectPage->field(name)) return f;
  return m_scenePage->field(name);
}

void PropertyPanel::setScene(const Scene* scene, const RenderOptions* options) {
  m_objectPage->setScene(scene);
  m_scenePage->setScene(scene, options);
  refresh();
}

void PropertyPanel::setSelection(const ObjectIds& ids) {
  m_objectPage->setSelection(ids);
  refresh();
}

void PropertyPanel::refresh() {
  const bool objects = !m_objectPage->selectedObjects().empty();
  {
    // Hiding a page may end an edit in one of its fields: that asks for nothing.
    const PropertyPage::Quiet quietObjects(*m_objectPage), quietScene(*m_scenePage);
    m_pages->setCurrentWidget(objects ? static_cast<QWidget*>(m_objectPage) : m_scenePage);
  }
  if (objects)
    m_objectPage->refresh();
  else
    m_scenePage->refresh();
}

}  // namespace hgrid::studio
