// The timing helpers of everything that times the structures: the
// benchmarks (app/bench) and the structure comparison. Seconds are read on
// the steady clock; a figure is an order statistic of repeated runs (the
// median, or a quantile interpolated linearly between order statistics), so
// one disturbed run does not move it.
#pragma once

#include <chrono>
#include <vector>

namespace hgrid {

// Seconds since `start`, on the steady clock.
inline double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// How long one call of `job` takes, in seconds.
template <class Job>
double secondsOf(Job&& job) {
  const auto start = std::chrono::steady_clock::now();
  job();
  return secondsSince(start);
}

// The q-quantile (q clamped to [0, 1]) of a sample, linear between its order
// statistics; the sample is copied, so the caller's order is kept. Throws
// std::invalid_argument for an empty sample.
double quantile(std::vector<double> values, double q);
double median(std::vector<double> values);

}  // namespace hgrid
