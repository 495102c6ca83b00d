// The property panel's page with nothing selected (property_panel.h): the
// structure (switched live) and its resolution, levels, branching, cells
// per object axis and rebuild threshold, each enabled where the structure
// has it; render samples, depth and mode; the camera's field of view.
// Every edit is an intent signal.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "property_page.h"
#include "render/progressive_renderer.h"
#include "scene/scene.h"

class QComboBox;
class QSpinBox;

namespace hgrid::studio {

class NumberField;

class ScenePage : public PropertyPage {
  Q_OBJECT

 public:
  explicit ScenePage(QWidget* parent = nullptr);

  // What to show; refresh() after either changes.
  void setScene(const Scene* scene, const RenderOptions* options) {
    m_scene = scene;
    m_options = options;
  }

 Q_SIGNALS:
  void settingsRequested(const hgrid::SceneSettings& settings);
  void renderOptionsRequested(const hgrid::RenderOptions& options, quint64 interaction);
  void fieldOfViewRequested(float degrees, quint64 interaction);

 protected:
  void refreshFields() override;

 private:
  QWidget* makeStructureBox();
  QWidget* makeRenderBox();
  QWidget* makeCameraBox();
  QSpinBox* addSpin(const QString& name, int lo, int hi, const QString& special = {});
  // A list of (label, integer value) choices; set(value) when one is chosen.
  QComboBox* addChoice(const QString& name, const std::vector<std::pair<QString, int>>& items,
                       std::function<void(int)> set);
  void editSettings(const std::function<void(SceneSettings&)>& change);
  void editRender(const std::function<void(RenderOptions&)>& change, quint64 interaction);

  const Scene* m_scene = nullptr;
  const RenderOptions* m_options = nullptr;

  QComboBox* m_accel = nullptr;
  QSpinBox* m_resolution = nullptr;
  QSpinBox* m_levels = nullptr;
  QComboBox* m_branching = nullptr;
  QComboBox* m_cellsPerAxis = nullptr;
  QComboBox* m_bricks = nullptr;
  NumberField* m_rebuildThreshold = nullptr;
  QSpinBox* m_spp = nullptr;
  QSpinBox* m_depth = nullptr;
  QComboBox* m_mode = nullptr;
  NumberField* m_fov = nullptr;
};

}  // namespace hgrid::studio
