// The Statistics dock: live charts of the render session beside the image.
// Over the last 30 s on one time axis: Mrays/s and samples per pixel, the
// edit-to-visible latency and the update time of the edits, and the grid's
// logical/physical diagonal ratio against the scene's rebuild threshold,
// with every background rebuild marked by a dashed line; and a bar chart of
// the occupied cells and objects of each grid level of the structure now.
//
// Cost, so that the charts never slow the viewport: frames only hand over
// their pointer (showFrame: the per-level counts, which the session keeps
// at O(levels)); a 10 Hz timer takes the figures of every frame since the
// last tick from the session (samplesSince: none missed, whatever the GUI
// thread saw) and redraws only when something new came and the dock is
// visible. Each redraw is timed (the series' update, and each chart's paint).
#pragma once

#include <QDockWidget>
#include <QList>
#include <QTimer>

#include <functional>
#include <memory>
#include <vector>

#include "chart_view.h"
#include "render/frame.h"
#include "scene/scene.h"
#include "stats_history.h"

class QBarCategoryAxis;
class QBarSeries;
class QBarSet;
class QBoxLayout;
class QChart;
class QLabel;
class QLineSeries;
class QLogValueAxis;
class QValueAxis;

namespace hgrid::studio {

class StatsDock : public QDockWidget {
  Q_OBJECT

 public:
  // The figures of the frames published after frame `afterNumber` (the session's samplesSince).
  using SampleSource = std::function<std::vector<FrameSample>(std::uint64_t afterNumber)>;
  static constexpr int kRedrawIntervalMs = 100;  // at most 10 redraws a second
  static constexpr int kMaxPointsPerSeries = 600;
  // The bottom of the per-level log axis; a count of 0 is drawn as this (an empty bar).
  static constexpr double kLogAxisFloor = 0.5;

  explicit StatsDock(QWidget* parent = nullptr);
  ~StatsDock() override;

  void setSampleSource(SampleSource source);
  void setScene(const Scene* scene);  // the document's: the structure and its rebuild threshold
  void showFrame(const std::shared_ptr<const Frame>& frame);
  // A new session numbers its frames from 1 again: the history starts over.
  void sessionRestarted();

  // What the timer does each tick: take the new figures, redraw when
  // something changed and the dock is visible. Public for tests.
  void tick();

  // For tests and measurements.
  const StatsHistory& history() const { return m_history; }
  QLineSeries* series(StatsQuantity quantity) const;
  QLineSeries* thresholdSeries() const { return m_threshold; }
  QBarSet* occupiedCellsSet() const { return m_occupiedSet; }
  QBarSet* objectsSet() const { return m_objectsSet; }
  QString levelsTitle() const;
  const std::vector<LevelStats>& shownLevels() const { return m_shownLevels; }
  const std::vector<double>& rebuildMarkers() const;
  int ticks() const { return m_ticks; }
  int redraws() const { return m_redraws; }
  // Per redraw, the time to update the series and axes; per paint of a chart, its time.
  const CostLog& updateCosts() const { return m_updateCosts; }
  const std::vector<ChartView*>& chartViews() const { return m_views; }

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  struct TimeChart;
  TimeChart makeTimeChart(const QString& title);
  void redraw();
  void redrawLevels();
  void redrawRatio(double start, double end);
  void setLevelBars(const QList<qreal>& occupied, const QList<qreal>& objects);
  void updateSummary();

  SampleSource m_source;
  const Scene* m_scene = nullptr;
  std::shared_ptr<const Frame> m_frame;  // the latest seen: the per-level counts
  std::vector<LevelStats> m_shownLevels;
  QString m_shownStructure;
  StatsHistory m_history;
  QTimer m_timer;
  bool m_dirty = true;

  QLabel* m_summary = nullptr;
  QBoxLayout* m_charts = nullptr;
  std::vector<ChartView*> m_views;
  std::vector<ChartView*> m_timeViews;  // the ones with the time axis and rebuild markers
  std::vector<QValueAxis*> m_timeAxes;
  QLineSeries* m_mrays = nullptr;
  QLineSeries* m_spp = nullptr;
  QLineSeries* m_latency = nullptr;
  QLineSeries* m_update = nullptr;
  QLineSeries* m_ratio = nullptr;
  QLineSeries* m_threshold = nullptr;
  QValueAxis* m_mraysAxis = nullptr;
  QValueAxis* m_sppAxis = nullptr;
  QValueAxis* m_msAxis = nullptr;
  QValueAxis* m_ratioAxis = nullptr;
  QChart* m_ratioChart = nullptr;
  QChart* m_levelsChart = nullptr;
  QBarSeries* m_bars = nullptr;
  QBarSet* m_occupiedSet = nullptr;
  QBarSet* m_objectsSet = nullptr;
  QBarCategoryAxis* m_levelAxis = nullptr;
  QLogValueAxis* m_countAxis = nullptr;

  int m_ticks = 0;
  int m_redraws = 0;
  CostLog m_updateCosts;
};

}  // namespace hgrid::studio
