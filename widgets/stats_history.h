// What the stats dock charts: the figures of every frame of the last 30 s
// (the session's samplesSince, so a frame the GUI thread never saw is
// there too), turned into points on one time axis, seconds since the
// first frame it was given.
// Which frames a quantity takes its points from is written here once: Mrays/s
// from frames that traced a pass, edit latency and update time from frames
// that show a new edit, spp and the diagonal ratio from every frame. A
// rebuild is marked at the first frame whose rebuild count went up.
//
// Above maxPoints points a series is thinned by min-max buckets (each bucket
// keeps its lowest and highest point, in time order), so a spike of latency
// survives and the chart's cost stays bounded however fast frames come.
#pragma once

#include <QList>
#include <QPointF>

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include "render/frame.h"

namespace hgrid::studio {

enum class StatsQuantity { Mrays, SamplesPerPixel, EditLatency, UpdateTime, DiagonalRatio };

class StatsHistory {
 public:
  explicit StatsHistory(double windowSeconds = 30.0);

  // Samples newer than lastNumber(), oldest first; older ones are ignored.
  // Drops what falls out of the window behind the newest.
  void append(const std::vector<FrameSample>& samples);
  // Forgets everything, the frame numbering and the time origin too (a new
  // session counts its frames from 1 again).
  void clear();

  std::uint64_t lastNumber() const { return m_lastNumber; }
  bool empty() const { return m_samples.empty(); }
  const std::deque<FrameSample>& samples() const { return m_samples; }
  const FrameSample* newest() const { return m_samples.empty() ? nullptr : &m_samples.back(); }

  double secondsOf(SessionClock::time_point t) const;
  // The time axis: the window ending at the whole second after the newest
  // sample (or at one window from the origin, until that much has passed).
  std::pair<double, double> range() const;
  // Whether a sample gives a point of the quantity, and its value.
  static bool hasPoint(StatsQuantity quantity, const FrameSample& sample);
  static double valueOf(StatsQuantity quantity, const FrameSample& sample);
  QList<QPointF> points(StatsQuantity quantity, int maxPoints) const;
  // The times of the rebuilds swapped in within the window.
  const std::deque<double>& rebuildTimes() const { return m_rebuildTimes; }

 private:
  std::optional<SessionClock::time_point> m_origin;  // the first sample's publication
  double m_window;
  std::deque<FrameSample> m_samples;
  std::deque<double> m_rebuildTimes;
  std::uint64_t m_lastNumber = 0;
  std::uint64_t m_rebuilds = 0;  // the newest sample's count
};

}  // namespace hgrid::studio
