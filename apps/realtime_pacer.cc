#include "realtime_pacer.h"

#include <cerrno>
#include <cmath>
#include <stdexcept>

namespace steerfeel::apps {
namespace {

std::int64_t NowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

}  // namespace

RealTimePacer::RealTimePacer(double period_s, std::int64_t first_paced_tick)
    : first_paced_tick_(first_paced_tick), histogram_(kBins, 0) {
  if (!(period_s >= 1e-5 && period_s <= 10.0)) {
    throw std::invalid_argument("real-time pacer: period " + std::to_string(period_s) +
                                " s must be in [10 us, 10 s]");
  }
  period_ns_ = static_cast<std::int64_t>(std::llround(period_s * 1e9));
}

bool RealTimePacer::WaitForTick(std::int64_t tick) {
  if (tick < first_paced_tick_) return false;  // not paced yet
  if (!started_) {
    // The first paced tick starts now; every later deadline is counted from here.
    started_ = true;
    epoch_ns_ = NowNs() - tick * period_ns_;
  }
  const std::int64_t deadline = epoch_ns_ + tick * period_ns_;
  const bool late = NowNs() > deadline;
  if (!late) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(deadline / 1000000000);
    ts.tv_nsec = static_cast<long>(deadline % 1000000000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
  const std::int64_t error = NowNs() - deadline;
  const std::int64_t e = error > 0 ? error : 0;
  if (e > max_error_ns_) max_error_ns_ = e;
  const std::size_t bin = static_cast<std::size_t>(e / 1000);
  ++histogram_[bin < kBins ? bin : kBins - 1];
  ++ticks_;
  // The first paced tick defines the epoch and cannot be late.
  if (late && tick > first_paced_tick_) ++overruns_;
  return late && tick > first_paced_tick_;
}

double RealTimePacer::PeriodErrorQuantileUs(double q) const {
  if (ticks_ == 0) return 0.0;
  const double target = q * static_cast<double>(ticks_);
  double seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += histogram_[i];
    if (seen >= target && histogram_[i] > 0) return static_cast<double>(i) + 0.5;
  }
  return static_cast<double>(kBins);
}

std::vector<std::pair<std::string, double>> RealTimePacer::Stats() const {
  return {{"overruns", static_cast<double>(overruns_)},
          {"ticks", static_cast<double>(ticks_)},
          {"period_error_p50_us", PeriodErrorQuantileUs(0.5)},
          {"period_error_p99_us", PeriodErrorQuantileUs(0.99)},
          {"period_error_max_us", PeriodErrorMaxUs()}};
}

}  // namespace steerfeel::apps
