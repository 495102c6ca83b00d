// StatsHistory, the stats dock's data: the 30 s window, which frames give a
// point of which quantity, the rebuild marks, and the min-max thinning,
// checked against brute force over synthetic frame samples.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "stats_history.h"

namespace hgrid::studio {
namespace {

// n samples, one every `step` seconds from `start`, with latency spikes now and then.
std::vector<FrameSample> samples(std::uint64_t first, int n, double step, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const SessionClock::time_point zero{};
  std::vector<FrameSample> out;
  for (int i = 0; i < n; ++i) {
    FrameSample s;
    s.number = first + std::uint64_t(i);
    s.publishedAt = zero + std::chrono::duration_cast<SessionClock::duration>(
                               std::chrono::duration<double>(double(s.number) * step));
    s.samplesPerPixel = 1 + i % 16;
    s.stats.rays = i % 3 == 0 ? 0 : 1000;  // every third frame without a pass
    s.stats.mraysPerSecond = 10.0 + u(rng);
    s.stats.editLatencyMs = i % 2 == 0 ? 5.0 + (u(rng) < 0.01 ? 500.0 : u(rng)) : 0.0;
    s.stats.updateMs = u(rng);
    s.stats.rebuilds = std::uint64_t(i / 700);
    s.stats.logicalOverPhysicalDiagonal = float(1.0 + u(rng));
    out.push_back(s);
  }
  return out;
}

}  // namespace

TEST_CASE("StatsHistory keeps the last 30 s, marks rebuilds and gives each quantity its frames' points",
          "[studio][stats]") {
  StatsHistory history;
  const std::vector<FrameSample> all = samples(1, 5000, 0.01, 1);  // 50 s at 100 frames/s
  history.append({all.begin(), all.begin() + 2000});
  history.append({all.begin() + 1500, all.end()});  // the overlap is ignored
  REQUIRE(history.lastNumber() == 5000);
  const auto [start, end] = history.range();
  CHECK(end - start == 30.0);
  CHECK(end >= history.secondsOf(all.back().publishedAt));
  // In the window, all of them, once each and in order.
  std::vector<FrameSample> inWindow;
  for (const FrameSample& s : all)
    if (history.secondsOf(s.publishedAt) >= start) inWindow.push_back(s);
  REQUIRE(history.samples().size() == inWindow.size());
  CHECK(std::equal(inWindow.begin(), inWindow.end(), history.samples().begin()));

  // A mark at each frame whose count went up, within the window.
  std::vector<double> marks;
  for (std::size_t i = 1; i < all.size(); ++i)
    if (all[i].stats.rebuilds > all[i - 1].stats.rebuilds && history.secondsOf(all[i].publishedAt) >= start)
      marks.push_back(history.secondsOf(all[i].publishedAt));
  CHECK(std::vector<double>(history.rebuildTimes().begin(), history.rebuildTimes().end()) == marks);

  // Unthinned: exactly the frames that have the quantity.
  const auto traced = history.points(StatsQuantity::Mrays, 1 << 20);
  const auto expected = std::count_if(inWindow.begin(), inWindow.end(), [](auto& s) { return s.stats.rays > 0; });
  CHECK(traced.size() == expected);
  const auto latencies = history.points(StatsQuantity::EditLatency, 1 << 20);
  CHECK(latencies.size() ==
        std::count_if(inWindow.begin(), inWindow.end(), [](auto& s) { return s.stats.editLatencyMs > 0.0; }));
}

TEST_CASE("StatsHistory thins a series by min-max buckets, keeping every spike", "[studio][stats]") {
  StatsHistory history;
  history.append(samples(1, 3000, 0.01, 2));
  const int maxPoints = 200;
  const QList<QPointF> all = history.points(StatsQuantity::EditLatency, 1 << 20);
  const QList<QPointF> thin = history.points(StatsQuantity::EditLatency, maxPoints);
  REQUIRE(all.size() > maxPoints);
  CHECK(thin.size() <= maxPoints);
  // Every thinned point is a real one, in time order.
  for (const QPointF& p : thin) CHECK(std::find(all.begin(), all.end(), p) != all.end());
  CHECK(std::is_sorted(thin.begin(), thin.end(), [](QPointF a, QPointF b) { return a.x() < b.x(); }));
  // Each bucket's lowest and highest value survive (brute force over the buckets).
  const auto [start, end] = history.range();
  const double width = (end - start) / (maxPoints / 2);
  for (int b = 0; b < maxPoints / 2; ++b) {
    double low = INFINITY, high = -INFINITY;
    for (const QPointF& p : all)
      if (std::clamp(int((p.x() - start) / width), 0, maxPoints / 2 - 1) == b) {
        low = std::min(low, p.y());
        high = std::max(high, p.y());
      }
    if (std::isinf(low)) continue;
    const auto has = [&](double y) {
      return std::any_of(thin.begin(), thin.end(), [&](QPointF p) {
        return p.y() == y && std::clamp(int((p.x() - start) / width), 0, maxPoints / 2 - 1) == b;
      });
    };
    INFO("bucket " << b);
    CHECK(has(low));
    CHECK(has(high));
  }
  const double spike = std::max_element(all.begin(), all.end(), [](QPointF a, QPointF b) { return a.y() < b.y(); })->y();
  CHECK(spike > 100.0);
  CHECK(std::any_of(thin.begin(), thin.end(), [&](QPointF p) { return p.y() == spike; }));
}

}  // namespace hgrid::studio
