// Timing for the benchmarks, on the helpers of check/timing.h: every figure
// is the median of repeated runs after a warm-up, and structures compared in
// a ratio are timed interleaved (run 1 of each, then run 2 of each, ...) in
// one process, so a noisy neighbour slows all of them alike. A single
// absolute time is never a result; the suites report ratios against a
// baseline timed beside it.
#pragma once

#include <functional>
#include <vector>

#include "check/timing.h"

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

// How many repetitions go into one timed run of a job too short to time
// once (an update takes microseconds): the count for which `job(count)` takes
// about `target` seconds, always a multiple of `step` (2 for a job that moves
// objects out and back on alternate repetitions, so a run ends where it
// began). The first run, of `step`, only warms the structure up (its
// per-object tables grow to the new ids, its lists to their working size);
// when it took ten targets (a BVH or Embree rebuild of 10^6 objects), or the
// next run a whole target, `step` is the answer. Otherwise the count doubles
// until one run takes a tenth of the target, and is scaled by the fastest of
// three runs at that count: a neighbour's burst during one of them would
// otherwise shrink every timed run after it.
int calibrateCount(const std::function<void(int)>& job, double target, int step = 1);

// The shared helpers (check/timing.h), by the names the suites use.
using hgrid::median;
using hgrid::quantile;
using hgrid::secondsOf;
using hgrid::secondsSince;

}  // namespace hgrid::bench
