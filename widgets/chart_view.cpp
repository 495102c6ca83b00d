#include "chart_view.h"

#include <QElapsedTimer>
#include <QPainter>

#include <algorithm>

namespace hgrid::studio {

void CostLog::add(double ms) {
  if (m_values.size() == kKept) m_values.erase(m_values.begin());
  m_values.push_back(ms);
}

double CostLog::median() const {
  if (m_values.empty()) return 0.0;
  std::vector<double> sorted = m_values;
  const auto middle = sorted.begin() + std::ptrdiff_t(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  return *middle;
}

double CostLog::max() const { return m_values.empty() ? 0.0 : *std::max_element(m_values.begin(), m_values.end()); }

ChartView::ChartView(QChart* chart, QWidget* parent) : QChartView(chart, parent) {
  setRenderHint(QPainter::Antialiasing);
  setMinimumSize(200, 190);
}

void ChartView::setMarkers(std::vector<double> xs, QAbstractSeries* series) {
  if (xs == m_markers && series == m_markerSeries) return;
  m_markers = std::move(xs);
  m_markerSeries = series;
  viewport()->update();
}

void ChartView::paintEvent(QPaintEvent* event) {
  QElapsedTimer clock;
  clock.start();
  QChartView::paintEvent(event);
  m_paintCosts.add(double(clock.nsecsElapsed()) / 1e6);
}

void ChartView::drawForeground(QPainter* painter, const QRectF& rect) {
  QChartView::drawForeground(painter, rect);
  if (m_markers.empty() || !m_markerSeries) return;
  const QRectF plot = chart()->mapRectToScene(chart()->plotArea());
  painter->save();
  painter->setPen(QPen(QColor(200, 60, 60), 1.0, Qt::DashLine));
  for (double x : m_markers) {
    const double at = chart()->mapToScene(chart()->mapToPosition(QPointF(x, 0.0), m_markerSeries)).x();
    if (at >= plot.left() && at <= plot.right()) painter->drawLine(QPointF(at, plot.top()), QPointF(at, plot.bottom()));
  }
  painter->restore();
}

}  // namespace hgrid::studio
