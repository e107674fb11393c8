#pragma once
// Real-time pacing for apps (the library reads no clock; apps inject this): tick k starts at
// the absolute deadline epoch + k * period on CLOCK_MONOTONIC, slept to with
// clock_nanosleep(TIMER_ABSTIME), so the period does not drift with the work's duration.
// A tick whose deadline has already passed when WaitForTick() is called is an overrun: it
// starts at once (the deadlines stay absolute, so the loop catches up without skipping).
// The period error (wake-up time - deadline) is kept in a fixed histogram of 1 us bins up to
// 100 ms, so the figures cost no allocation while running.

#include <array>
#include <cstdint>
#include <ctime>
#include <string>
#include <utility>
#include <vector>

#include "steerfeel/sim/pacer.h"

namespace steerfeel::apps {

class RealTimePacer final : public sim::Pacer {
 public:
  /// @throws std::invalid_argument unless 10 us <= period_s <= 10 s.
  /// @param first_paced_tick the tick that starts the clock (its deadline is "now"); ticks
  /// before it are not paced (steerfeel-plant-node: tick 0 waits for the feel node's first
  /// answer, so the clock starts at tick 1).
  explicit RealTimePacer(double period_s, std::int64_t first_paced_tick = 0);
  bool WaitForTick(std::int64_t tick) override;
  /// overruns, ticks, period_error_p50_us, period_error_p99_us, period_error_max_us.
  std::vector<std::pair<std::string, double>> Stats() const override;

  std::int64_t overruns() const { return overruns_; }
  std::int64_t ticks() const { return ticks_; }
  /// Quantile q in [0, 1] of the period error [us] (bin centre; 1 us resolution).
  double PeriodErrorQuantileUs(double q) const;
  double PeriodErrorMaxUs() const { return max_error_ns_ / 1e3; }

 private:
  static constexpr std::size_t kBins = 100000;  // 1 us each: up to 100 ms, then the last bin
  std::int64_t period_ns_;
  std::int64_t epoch_ns_ = 0;
  bool started_ = false;
  std::int64_t first_paced_tick_ = 0;
  std::int64_t overruns_ = 0;
  std::int64_t ticks_ = 0;
  std::int64_t max_error_ns_ = 0;
  std::vector<std::uint32_t> histogram_;
};

}  // namespace steerfeel::apps
