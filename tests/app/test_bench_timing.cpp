// The statistics every benchmark figure goes through (bench_timing.h):
// quantiles by linear interpolation between order statistics, and the
// calibrated repetition count. No test here asserts a time.
#include <catch2/catch.hpp>

#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bench/bench_timing.h"

using namespace hgrid::bench;

TEST_CASE("quantile interpolates between order statistics of the sorted values", "[bench]") {
  const std::vector<double> values{40.0, 10.0, 30.0, 20.0};  // unsorted on purpose
  CHECK(quantile(values, 0.0) == 10.0);
  CHECK(quantile(values, 1.0) == 40.0);
  CHECK(quantile(values, 0.5) == Approx(25.0));
  CHECK(quantile(values, 1.0 / 3.0) == Approx(20.0));
  CHECK(quantile(values, 0.1) == Approx(13.0));  // position 0.3 between 10 and 20
  // q is clamped to [0, 1].
  CHECK(quantile(values, -1.0) == 10.0);
  CHECK(quantile(values, 2.0) == 40.0);
  CHECK(quantile({7.0}, 0.9) == 7.0);
  CHECK_THROWS_AS(quantile({}, 0.5), std::invalid_argument);
}

TEST_CASE("median of an odd and an even count, and Timing's accessors", "[bench]") {
  CHECK(median({3.0, 1.0, 2.0}) == 2.0);
  CHECK(median({4.0, 1.0, 3.0, 2.0}) == Approx(2.5));
  std::vector<double> sample{5.0, 1.0, 3.0};
  CHECK(median(sample) == 3.0);
  CHECK(sample == std::vector<double>{5.0, 1.0, 3.0});  // the caller's order is kept

  const Timing timing{{0.3, 0.1, 0.2, 0.5}};
  CHECK(timing.median() == Approx(0.25));
  CHECK(timing.min() == 0.1);
  CHECK(timing.quantile(1.0) == 0.5);
}

TEST_CASE("timeInterleaved runs warm-ups, then the jobs round-robin", "[bench]") {
  std::vector<int> order;
  const std::vector<Timing> timings =
      timeInterleaved({[&] { order.push_back(0); }, [&] { order.push_back(1); }}, {.warmup = 1, .repeats = 2});
  CHECK(order == std::vector<int>{0, 1, 0, 1, 0, 1});
  REQUIRE(timings.size() == 2);
  CHECK(timings[0].seconds.size() == 2);
  CHECK(timings[1].seconds.size() == 2);
  CHECK_THROWS_AS(timeRuns([] {}, {.warmup = 0, .repeats = 0}), std::invalid_argument);
}

TEST_CASE("calibrateCount returns a multiple of its step", "[bench]") {
  volatile unsigned sink = 0;
  const auto spin = [&](int count) {
    for (int i = 0; i < count; ++i) sink = sink + 1u;
  };
  for (int step : {1, 2, 3}) {
    const int count = calibrateCount(spin, 1e-3, step);
    CHECK(count >= step);
    CHECK(count % step == 0);
  }
  CHECK_THROWS_AS(calibrateCount(spin, 1e-3, 0), std::invalid_argument);
}

TEST_CASE("calibrateCount answers one step for a job that outlasts the target", "[bench]") {
  int calls = 0;
  // Every run sleeps at least ten targets, whatever the count.
  const auto slow = [&](int) {
    ++calls;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  CHECK(calibrateCount(slow, 1e-4, 2) == 2);
  CHECK(calls == 1);  // the warm-up run was enough
}
