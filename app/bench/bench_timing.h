// Timing for the benchmarks: every figure is the median of repeated runs
// after a warm-up, and structures compared in a ratio are timed interleaved
// (run 1 of each, then run 2 of each, ...) in one process, so a noisy
// neighbour slows all of them alike. A single absolute time is never a
// result; the suites report ratios against a baseline timed beside it.
#pragma once

#include <chrono>
#include <functional>
#include <vector>

namespace hgrid::bench {

struct RepeatPolicy {
  int warmup = 1;    // untimed runs first
  int repeats = 5;   // timed runs; the median is the figure
};

struct Timing {
  std::vector<double> seconds;  // every timed run
  double median() const;
  double min() const;
  double quantile(double q) const;  // q in [0, 1], linear between order statistics
};

// Median-of-runs timing of one job.
Timing timeRuns(const std::function<void()>& job, RepeatPolicy policy = {});

// Several jobs timed round-robin: all warm-ups, then repeat r of job 0, of
// job 1, ... Result i is job i's timing.
std::vector<Timing> timeInterleaved(const std::vector<std::function<void()>>& jobs, RepeatPolicy policy = {});

// Seconds since `start`, on the steady clock.
inline double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The median of any sample (copied, so the caller's order is kept).
double median(std::vector<double> values);
double quantile(std::vector<double> values, double q);

}  // namespace hgrid::bench
