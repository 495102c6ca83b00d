#include "bench/bench_timing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hgrid::bench {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile of no values");
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * double(values.size() - 1);
  const auto below = std::size_t(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - double(below)) * (values[above] - values[below]);
}

double median(std::vector<double> values) { return quantile(std::move(values), 0.5); }

double Timing::median() const { return bench::median(seconds); }
double Timing::min() const { return *std::min_element(seconds.begin(), seconds.end()); }
double Timing::quantile(double q) const { return bench::quantile(seconds, q); }

std::vector<Timing> timeInterleaved(const std::vector<std::function<void()>>& jobs, RepeatPolicy policy) {
  if (policy.repeats < 1) throw std::invalid_argument("a timing needs at least one timed run");
  for (int w = 0; w < policy.warmup; ++w)
    for (const auto& job : jobs) job();
  std::vector<Timing> timings(jobs.size());
  for (int r = 0; r < policy.repeats; ++r)
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      const auto start = std::chrono::steady_clock::now();
      jobs[j]();
      timings[j].seconds.push_back(secondsSince(start));
    }
  return timings;
}

int calibrateCount(const std::function<void(int)>& job, double target, int step) {
  if (step < 1) throw std::invalid_argument("a calibrated count needs a step of at least one");
  // The caps only stop a job that does no measurable work.
  constexpr int kMaxDoubled = 1 << 24, kMaxCount = 1 << 26;
  const auto timeOnce = [&](int count) {
    const auto start = std::chrono::steady_clock::now();
    job(count);
    return secondsSince(start);
  };
  if (timeOnce(step) >= 10.0 * target) return step;
  int count = step;
  double seconds = timeOnce(count);
  if (seconds >= target) return step;
  while (seconds < 0.1 * target && count < kMaxDoubled) seconds = timeOnce(count *= 2);
  seconds = std::min({seconds, timeOnce(count), timeOnce(count)});
  const double scaled = double(count) * target / std::max(seconds, 1e-9);
  return step * int(std::clamp(scaled, double(step), double(kMaxCount)) / step);
}

Timing timeRuns(const std::function<void()>& job, RepeatPolicy policy) { return timeInterleaved({job}, policy)[0]; }

}  // namespace hgrid::bench
