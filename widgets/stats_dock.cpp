#include "stats_dock.h"

#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QBoxLayout>
#include <QChart>
#include <QElapsedTimer>
#include <QGraphicsLayout>
#include <QLabel>
#include <QLegend>
#include <QLineSeries>
#include <QLocale>
#include <QLogValueAxis>
#include <QValueAxis>

#include <algorithm>
#include <cmath>

namespace hgrid::studio {

namespace {

QFont smallFont(QFont font) {
  font.setPointSizeF(font.pointSizeF() * 0.85);
  return font;
}

QChart* makeChart(const QString& title, const QFont& font) {
  auto* chart = new QChart;
  chart->setTitle(title);
  chart->setTitleFont(font);
  chart->setMargins(QMargins(2, 2, 2, 2));
  chart->layout()->setContentsMargins(0, 0, 0, 0);
  chart->setBackgroundRoundness(0);
  chart->legend()->setAlignment(Qt::AlignTop);
  chart->legend()->setFont(font);
  chart->setAnimationOptions(QChart::NoAnimation);
  return chart;
}

QValueAxis* makeValueAxis(QChart* chart, Qt::Alignment where, const QString& title, const QFont& font) {
  auto* axis = new QValueAxis;
  axis->setTitleText(title);
  axis->setTitleFont(font);
  axis->setLabelsFont(font);
  axis->setLabelFormat("%.4g");
  axis->setTickCount(5);
  chart->addAxis(axis, where);
  return axis;
}

QLineSeries* addLine(QChart* chart, const QString& name, const QColor& colour, std::initializer_list<QAbstractAxis*> axes,
                     Qt::PenStyle style = Qt::SolidLine) {
  auto* series = new QLineSeries;
  series->setName(name);
  series->setPen(QPen(colour, 1.5, style));
  chart->addSeries(series);
  for (QAbstractAxis* axis : axes) series->attachAxis(axis);
  return series;
}

// A round top for a value axis over [0, max] with 5 ticks (1, 2, 4, 6, 8 or
// 10 times a power of ten), never below `least`: it changes only when the
// data outgrows it or falls well below, so the axis is not laid out anew
// at every redraw.
double axisTop(const QList<QPointF>& points, double least) {
  double top = least;
  for (const QPointF& p : points) top = std::max(top, p.y());
  const double power = std::pow(10.0, std::floor(std::log10(top)));
  for (const double step : {1.0, 2.0, 4.0, 6.0, 8.0, 10.0})
    if (top <= step * power) return step * power;
  return 10.0 * power;
}

// Qt Charts lays a chart out again on any new title, even the same text.
void setTitle(QChart* chart, const QString& title) {
  if (chart->title() != title) chart->setTitle(title);
}

QString structureName(const Scene* scene) {
  return scene ? QString::fromUtf8(accelName(scene->settings.accel).data()) : QString();
}

}  // namespace

struct StatsDock::TimeChart {
  QChart* chart;
  ChartView* view;
  QValueAxis* time;
};

StatsDock::StatsDock(QWidget* parent)
    : QDockWidget(tr("Statistics"), parent) {
  setObjectName("statsDock");
  const QFont font = smallFont(this->font());

  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->setSpacing(2);
  m_summary = new QLabel(body);
  m_summary->setObjectName("statsSummary");
  m_summary->setFont(font);
  m_summary->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);  // a new text lays nothing out again
  toggleViewAction()->setToolTip(tr("Live charts of the render and of the structure's grid levels"));
  m_summary->setToolTip(tr("Every frame's figures over the last 30 s (none is skipped, whatever the window shows); "
                           "dashed red lines mark the background rebuilds. The charts redraw at most 10 times a "
                           "second, only when new figures came, and not while the dock is hidden."));
  layout->addWidget(m_summary);
  m_charts = new QBoxLayout(QBoxLayout::LeftToRight);
  m_charts->setSpacing(2);
  layout->addLayout(m_charts, 1);
  setWidget(body);

  // Throughput: Mrays/s on the left axis, samples per pixel on the right.
  TimeChart throughput = makeTimeChart(tr("Throughput"));
  m_mraysAxis = makeValueAxis(throughput.chart, Qt::AlignLeft, tr("Mrays/s"), font);
  m_sppAxis = makeValueAxis(throughput.chart, Qt::AlignRight, tr("spp"), font);
  m_mrays = addLine(throughput.chart, tr("Mrays/s"), QColor(40, 110, 200), {throughput.time, m_mraysAxis});
  m_spp = addLine(throughput.chart, tr("samples per pixel"), QColor(120, 120, 120), {throughput.time, m_sppAxis},
                  Qt::DotLine);

  // Latency of the edits: post to first frame showing them, and applying them.
  TimeChart latency = makeTimeChart(tr("Edits"));
  m_msAxis = makeValueAxis(latency.chart, Qt::AlignLeft, tr("ms"), font);
  m_latency = addLine(latency.chart, tr("edit to visible"), QColor(220, 120, 30), {latency.time, m_msAxis});
  m_update = addLine(latency.chart, tr("update"), QColor(60, 160, 80), {latency.time, m_msAxis});

  // The grid's stretch against the scene's rebuild threshold.
  TimeChart ratio = makeTimeChart(tr("Logical / physical diagonal"));
  m_ratioChart = ratio.chart;
  m_ratioAxis = makeValueAxis(ratio.chart, Qt::AlignLeft, tr("ratio"), font);
  m_ratio = addLine(ratio.chart, tr("ratio"), QColor(140, 60, 170), {ratio.time, m_ratioAxis});
  m_threshold = addLine(ratio.chart, tr("rebuild threshold"), QColor(200, 60, 60), {ratio.time, m_ratioAxis},
                        Qt::DashLine);

  // Per level of the structure now: occupied cells and objects, on a log axis
  // (a leaf level has thousands of cells, the root a handful of objects).
  m_levelsChart = makeChart(tr("Per level"), font);
  m_bars = new QBarSeries;
  m_levelsChart->addSeries(m_bars);
  m_levelAxis = new QBarCategoryAxis;
  m_levelAxis->setTitleText(tr("level (0 = leaves)"));
  m_levelAxis->setTitleFont(font);
  m_levelAxis->setLabelsFont(font);
  m_levelsChart->addAxis(m_levelAxis, Qt::AlignBottom);
  m_bars->attachAxis(m_levelAxis);
  m_countAxis = new QLogValueAxis;
  m_countAxis->setLabelFormat("%g");
  m_countAxis->setLabelsFont(font);
  m_countAxis->setBase(10.0);
  m_countAxis->setRange(kLogAxisFloor, 10.0);
  m_levelsChart->addAxis(m_countAxis, Qt::AlignLeft);
  m_bars->attachAxis(m_countAxis);
  setLevelBars({}, {});
  auto* levelsView = new ChartView(m_levelsChart, body);
  levelsView->setObjectName("levelsChart");
  m_views.push_back(levelsView);
  m_charts->addWidget(levelsView, 1);

  // Side by side when the dock is wide (bottom, top, floating), stacked at the sides.
  const auto follow = [this](Qt::DockWidgetArea area) {
    const bool side = !isFloating() && (area == Qt::LeftDockWidgetArea || area == Qt::RightDockWidgetArea);
    m_charts->setDirection(side ? QBoxLayout::TopToBottom : QBoxLayout::LeftToRight);
  };
  connect(this, &QDockWidget::dockLocationChanged, this, follow);
  connect(this, &QDockWidget::topLevelChanged, this, [this, follow] { follow(Qt::BottomDockWidgetArea); });

  m_timer.setInterval(kRedrawIntervalMs);
  connect(&m_timer, &QTimer::timeout, this, &StatsDock::tick);
  m_timer.start();
  updateSummary();
}

StatsDock::~StatsDock() = default;

StatsDock::TimeChart StatsDock::makeTimeChart(const QString& title) {
  const QFont font = smallFont(this->font());
  QChart* chart = makeChart(title, font);
  QValueAxis* time = makeValueAxis(chart, Qt::AlignBottom, tr("s"), font);
  time->setTickType(QValueAxis::TicksDynamic);  // at whole multiples of 5 s, as the window scrolls
  time->setTickAnchor(0.0);
  time->setTickInterval(5.0);
  time->setLabelFormat("%.0f");
  auto* view = new ChartView(chart, widget());
  view->setObjectName(title);
  m_views.push_back(view);
  m_timeViews.push_back(view);
  m_timeAxes.push_back(time);
  m_charts->addWidget(view, 1);
  return {chart, view, time};
}

void StatsDock::setSampleSource(SampleSource source) { m_source = std::move(source); }

void StatsDock::setScene(const Scene* scene) {
  m_scene = scene;
  m_dirty = true;
}

void StatsDock::showFrame(const std::shared_ptr<const Frame>& frame) {
  m_frame = frame;
  if (frame && frame->levels != m_shownLevels) m_dirty = true;
}

void StatsDock::showEvent(QShowEvent* event) {
  QDockWidget::showEvent(event);
  m_dirty = true;  // what came while hidden is drawn at the next tick
}

void StatsDock::sessionRestarted() {
  m_history.clear();
  m_frame.reset();
  m_dirty = true;
}

void StatsDock::tick() {
  ++m_ticks;
  if (m_source) {
    std::vector<FrameSample> samples = m_source(m_history.lastNumber());
    if (!samples.empty()) {
      m_history.append(samples);
      m_dirty = true;
    }
  }
  if (m_dirty && isVisible()) redraw();
}

QLineSeries* StatsDock::series(StatsQuantity quantity) const {
  switch (quantity) {
    case StatsQuantity::Mrays: return m_mrays;
    case StatsQuantity::SamplesPerPixel: return m_spp;
    case StatsQuantity::EditLatency: return m_latency;
    case StatsQuantity::UpdateTime: return m_update;
    case StatsQuantity::DiagonalRatio: return m_ratio;
  }
  return nullptr;
}

QString StatsDock::levelsTitle() const { return m_levelsChart->title(); }

const std::vector<double>& StatsDock::rebuildMarkers() const { return m_timeViews.front()->markers(); }

void StatsDock::redraw() {
  QElapsedTimer clock;
  clock.start();
  const auto [start, end] = m_history.range();
  for (QValueAxis* axis : m_timeAxes)
    if (axis->min() != start || axis->max() != end) axis->setRange(start, end);

  const auto fill = [&](QLineSeries* series, StatsQuantity quantity) {
    QList<QPointF> points = m_history.points(quantity, kMaxPointsPerSeries);
    series->replace(points);  // one update, not one per point
    return points;
  };
  const auto setTop = [](QValueAxis* axis, double top) {
    if (axis->max() != top || axis->min() != 0.0) axis->setRange(0.0, top);
  };
  setTop(m_mraysAxis, axisTop(fill(m_mrays, StatsQuantity::Mrays), 1.0));
  setTop(m_sppAxis, axisTop(fill(m_spp, StatsQuantity::SamplesPerPixel), 1.0));
  const double latencyTop = axisTop(fill(m_latency, StatsQuantity::EditLatency), 1.0);
  setTop(m_msAxis, std::max(latencyTop, axisTop(fill(m_update, StatsQuantity::UpdateTime), 1.0)));

  const std::vector<double> rebuilds(m_history.rebuildTimes().begin(), m_history.rebuildTimes().end());
  m_timeViews[0]->setMarkers(rebuilds, m_mrays);
  m_timeViews[1]->setMarkers(rebuilds, m_latency);
  m_timeViews[2]->setMarkers(rebuilds, m_ratio);
  redrawRatio(start, end);
  redrawLevels();
  updateSummary();
  m_dirty = false;
  ++m_redraws;
  m_updateCosts.add(double(clock.nsecsElapsed()) / 1e6);
}

void StatsDock::redrawRatio(double start, double end) {
  const QList<QPointF> points = m_history.points(StatsQuantity::DiagonalRatio, kMaxPointsPerSeries);
  m_ratio->replace(points);
  const bool wraps = m_scene && isWrappedGrid(m_scene->settings.accel);
  const float threshold = m_scene ? m_scene->settings.accelSettings.rebuildThreshold : 0.0f;
  double top = 0.0;
  for (const QPointF& p : points) top = std::max(top, p.y());
  if (wraps && std::isfinite(threshold)) {
    m_threshold->replace({QPointF(start, threshold), QPointF(end, threshold)});
    // A threshold far above the ratio (rebuilds turned off in effect) stays out of view.
    if (threshold <= 4.0 * std::max(top, 1.0)) top = std::max(top, double(threshold));
    setTitle(m_ratioChart, tr("Logical / physical diagonal (rebuild above %1)").arg(double(threshold)));
  } else {
    m_threshold->clear();
    setTitle(m_ratioChart, wraps ? tr("Logical / physical diagonal (no rebuild)")
                                 : tr("Logical / physical diagonal (%1 does not wrap)").arg(structureName(m_scene)));
  }
  // From 1, in steps of a quarter of the round excess above 1.
  const double ratioTop = 1.0 + axisTop({QPointF(0.0, 1.1 * (top - 1.0))}, 0.1);
  if (m_ratioAxis->max() != ratioTop || m_ratioAxis->min() != 1.0) m_ratioAxis->setRange(1.0, ratioTop);
}

void StatsDock::redrawLevels() {
  const std::vector<LevelStats> levels = m_frame ? m_frame->levels : std::vector<LevelStats>{};
  const QString structure = structureName(m_scene);
  if (levels == m_shownLevels && structure == m_shownStructure && !m_levelsChart->title().isEmpty()) return;
  m_shownLevels = levels;
  m_shownStructure = structure;
  if (levels.empty())
    setTitle(m_levelsChart, tr("%1: not a grid, no levels").arg(structure));
  else if (levels.size() == 1)
    setTitle(m_levelsChart, tr("%1: one level").arg(structure));
  else
    setTitle(m_levelsChart, tr("%1: cells and objects per level").arg(structure));

  QStringList categories;
  QList<qreal> occupied, objects;
  double top = 10.0;
  for (const LevelStats& level : levels) {
    categories << QString::number(level.level);
    occupied << std::max(qreal(level.occupiedCells), kLogAxisFloor);
    objects << std::max(qreal(level.objects), kLogAxisFloor);
    top = std::max({top, double(level.occupiedCells), double(level.objects)});
  }
  // The axis first: the log domain must never see a bar below its floor.
  m_countAxis->setRange(kLogAxisFloor, std::pow(10.0, std::ceil(std::log10(top)) + 0.01));
  m_levelAxis->setCategories(categories);
  setLevelBars(occupied, objects);
}

void StatsDock::setLevelBars(const QList<qreal>& occupied, const QList<qreal>& objects) {
  // New sets, each whole when it joins the series: a set growing beside
  // another would have its missing values laid out as 0, which a log axis
  // cannot place.
  m_bars->clear();
  m_occupiedSet = new QBarSet(tr("occupied cells"));
  m_objectsSet = new QBarSet(tr("objects"));
  m_occupiedSet->setColor(QColor(40, 110, 200));
  m_objectsSet->setColor(QColor(220, 120, 30));
  m_occupiedSet->append(occupied);
  m_objectsSet->append(objects);
  m_bars->append(QList<QBarSet*>{m_occupiedSet, m_objectsSet});
}

void StatsDock::updateSummary() {
  const FrameSample* newest = m_history.newest();
  const QLocale locale;
  QString text = structureName(m_scene);
  if (newest)
    text += tr(" · %1 objects · %2 frames in the last 30 s · rebuilds %3")
                .arg(locale.toString(qulonglong(newest->stats.objects)))
                .arg(m_history.samples().size())
                .arg(newest->stats.rebuilds);
  if (!m_updateCosts.values().empty())
    text += tr(" · chart update %1 ms (median)").arg(m_updateCosts.median(), 0, 'f', 2);
  m_summary->setText(text);
}

}  // namespace hgrid::studio
