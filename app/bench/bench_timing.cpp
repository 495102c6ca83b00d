#include "bench/bench_timing.h"

#include <algorithm>
#include <stdexcept>

namespace hgrid::bench {

double Timing::median() const { return hgrid::median(seconds); }
double Timing::min() const { return *std::min_element(seconds.begin(), seconds.end()); }
double Timing::quantile(double q) const { return hgrid::quantile(seconds, q); }

std::vector<Timing> timeInterleaved(const std::vector<std::function<void()>>& jobs, RepeatPolicy policy) {
  if (policy.repeats < 1) throw std::invalid_argument("a timing needs at least one timed run");
  for (int w = 0; w < policy.warmup; ++w)
    for (const auto& job : jobs) job();
  std::vector<Timing> timings(jobs.size());
  for (int r = 0; r < policy.repeats; ++r)
    for (std::size_t j = 0; j < jobs.size(); ++j) timings[j].seconds.push_back(secondsOf(jobs[j]));
  return timings;
}

int calibrateCount(const std::function<void(int)>& job, double target, int step) {
  if (step < 1) throw std::invalid_argument("a calibrated count needs a step of at least one");
  // The caps only stop a job that does no measurable work.
  constexpr int kMaxDoubled = 1 << 24, kMaxCount = 1 << 26;
  const auto timeOnce = [&](int count) { return secondsOf([&] { job(count); }); };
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
