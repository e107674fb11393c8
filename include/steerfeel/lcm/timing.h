#pragma once
// Small pieces both LCM nodes share: waiting on LCM's socket with a sub-millisecond timeout,
// and the period-error window STEERFEEL_STATUS reports.

#include <cstddef>
#include <vector>

#include "steerfeel/status_t.hpp"

namespace steerfeel::lcmio {

enum class WaitResult { kReadable, kTimeout, kFailed };

/// Waits up to wait_s (>= 0, sub-millisecond) for `fd` to be readable. EINTR counts as a
/// timeout (the caller's loop checks its stop flag); a hang-up or error of the socket fails.
WaitResult WaitReadable(int fd, double wait_s);

/// The q-quantile (nearest rank) of `v`, 0 when empty.
double Percentile(std::vector<double> v, double q);

/// |interval - period| of the loop since the last report: p50, p99, max for STEERFEEL_STATUS.
class PeriodErrorWindow {
 public:
  PeriodErrorWindow() { errors_s_.reserve(4096); }
  void Add(double error_s);
  /// Writes p50/p99/max into `s` and starts a new window.
  void Report(status_t* s);

 private:
  static constexpr std::size_t kMaxSamples = 65536;  // > a minute at 1 kHz between reports
  std::vector<double> errors_s_;
  double max_s_ = 0.0;
};

}  // namespace steerfeel::lcmio
