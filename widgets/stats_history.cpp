#include "stats_history.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace hgrid::studio {

StatsHistory::StatsHistory(double windowSeconds) : m_window(windowSeconds) {}

void StatsHistory::append(const std::vector<FrameSample>& samples) {
  for (const FrameSample& s : samples) {
    if (s.number <= m_lastNumber) continue;
    if (!m_origin) m_origin = s.publishedAt;
    // The first sample only sets the count: rebuilds before it are not in view.
    if (!m_samples.empty() && s.stats.rebuilds > m_rebuilds) m_rebuildTimes.push_back(secondsOf(s.publishedAt));
    m_rebuilds = s.stats.rebuilds;
    m_lastNumber = s.number;
    m_samples.push_back(s);
  }
  if (m_samples.empty()) return;
  const double start = range().first;
  while (!m_samples.empty() && secondsOf(m_samples.front().publishedAt) < start) m_samples.pop_front();
  while (!m_rebuildTimes.empty() && m_rebuildTimes.front() < start) m_rebuildTimes.pop_front();
}

void StatsHistory::clear() { *this = StatsHistory(m_window); }

double StatsHistory::secondsOf(SessionClock::time_point t) const {
  return m_origin ? std::chrono::duration<double>(t - *m_origin).count() : 0.0;
}

std::pair<double, double> StatsHistory::range() const {
  // Ends at the whole second after the newest sample: the axis moves once a
  // second, not at every redraw.
  const double newest = m_samples.empty() ? 0.0 : secondsOf(m_samples.back().publishedAt);
  const double end = std::max(m_window, std::floor(newest) + 1.0);
  return {end - m_window, end};
}

bool StatsHistory::hasPoint(StatsQuantity quantity, const FrameSample& s) {
  switch (quantity) {
    case StatsQuantity::Mrays: return s.stats.rays > 0;
    case StatsQuantity::EditLatency:
    case StatsQuantity::UpdateTime: return s.stats.editLatencyMs > 0.0;
    case StatsQuantity::SamplesPerPixel:
    case StatsQuantity::DiagonalRatio: return true;
  }
  return false;
}

double StatsHistory::valueOf(StatsQuantity quantity, const FrameSample& s) {
  switch (quantity) {
    case StatsQuantity::Mrays: return s.stats.mraysPerSecond;
    case StatsQuantity::SamplesPerPixel: return s.samplesPerPixel;
    case StatsQuantity::EditLatency: return s.stats.editLatencyMs;
    case StatsQuantity::UpdateTime: return s.stats.updateMs;
    case StatsQuantity::DiagonalRatio: return s.stats.logicalOverPhysicalDiagonal;
  }
  return 0.0;
}

QList<QPointF> StatsHistory::points(StatsQuantity quantity, int maxPoints) const {
  QList<QPointF> all;
  for (const FrameSample& s : m_samples)
    if (hasPoint(quantity, s)) all.push_back({secondsOf(s.publishedAt), valueOf(quantity, s)});
  if (all.size() <= maxPoints || maxPoints < 2) return all;

  // Min-max buckets of equal time over the window.
  const auto [start, end] = range();
  const int buckets = maxPoints / 2;
  const double width = (end - start) / buckets;
  QList<QPointF> thinned;
  thinned.reserve(maxPoints);
  for (qsizetype i = 0; i < all.size();) {
    const int bucket = std::clamp(int((all[i].x() - start) / width), 0, buckets - 1);
    qsizetype low = i, high = i, j = i + 1;
    for (; j < all.size() && std::clamp(int((all[j].x() - start) / width), 0, buckets - 1) == bucket; ++j) {
      if (all[j].y() < all[low].y()) low = j;
      if (all[j].y() > all[high].y()) high = j;
    }
    thinned.push_back(all[std::min(low, high)]);
    if (low != high) thinned.push_back(all[std::max(low, high)]);
    i = j;
  }
  return thinned;
}

}  // namespace hgrid::studio
