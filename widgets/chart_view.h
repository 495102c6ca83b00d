// A QChartView for the stats dock: it draws vertical markers at given x
// values over the plot area (the rebuilds on the time charts; painted in
// the foreground rather than as one series per marker, so a marker costs a
// line and no legend entry), and it times its own paint, for the dock's
// measured chart cost.
#pragma once

#include <QChartView>

#include <cstddef>
#include <vector>

namespace hgrid::studio {

// The last durations of something, in ms, for a median and a maximum.
class CostLog {
 public:
  static constexpr std::size_t kKept = 1000;
  void add(double ms);
  const std::vector<double>& values() const { return m_values; }
  double median() const;
  double max() const;

 private:
  std::vector<double> m_values;
};

class ChartView : public QChartView {
 public:
  explicit ChartView(QChart* chart, QWidget* parent = nullptr);

  // x values (in the units of the x axis of `series`) to mark; repaints.
  void setMarkers(std::vector<double> xs, QAbstractSeries* series);
  const std::vector<double>& markers() const { return m_markers; }
  const CostLog& paintCosts() const { return m_paintCosts; }

 protected:
  void paintEvent(QPaintEvent* event) override;
  void drawForeground(QPainter* painter, const QRectF& rect) override;

 private:
  std::vector<double> m_markers;
  QAbstractSeries* m_markerSeries = nullptr;
  CostLog m_paintCosts;
};

}  // namespace hgrid::studio
