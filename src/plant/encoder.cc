#include "steerfeel/plant/encoder.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "steerfeel/plant/integrator.h"
#include "steerfeel/plant/rig_param_check.h"

namespace steerfeel::plant {

void EncoderParams::Validate() const {
  Require(counts_per_rev >= 1, "counts_per_rev", counts_per_rev, "must be an integer >= 1");
  Require(speed_window_samples >= 1 && speed_window_samples <= Encoder::kMaxWindowSamples,
          "speed_window_samples", speed_window_samples,
          "must be an integer in [1, " + std::to_string(Encoder::kMaxWindowSamples) + "]");
  Require(std::isfinite(speed_filter_time_constant_s) && speed_filter_time_constant_s >= 0.0,
          "speed_filter_time_constant_s", speed_filter_time_constant_s,
          "must be finite and >= 0");
}

namespace {
const EncoderParams& Checked(const EncoderParams& p, double ratio) {
  p.Validate();
  Require(std::isfinite(ratio) && ratio > 0.0, "gear_ratio", ratio, "must be finite and > 0");
  return p;
}
}  // namespace

Encoder::Encoder(const EncoderParams& params, double gear_ratio)
    : p_(Checked(params, gear_ratio)),
      gear_ratio_(gear_ratio),
      motor_step_rad_(2.0 * std::numbers::pi / params.counts_per_rev),
      wheel_step_rad_(2.0 * std::numbers::pi / params.counts_per_rev / gear_ratio) {
  Reset(0.0);
}

std::int64_t Encoder::CountsFor(double wheel_angle_rad) const {
  // A double beyond int64's range (or NaN) converted to int64 is undefined behaviour: saturate
  // (+-inf, huge angles) and read NaN as 0. -2^63 is exact in a double; 2^63 is one past max.
  const double c = std::floor(gear_ratio_ * wheel_angle_rad / motor_step_rad_);
  constexpr double kTwo63 = 9223372036854775808.0;
  if (std::isnan(c)) return 0;
  if (c >= kTwo63) return std::numeric_limits<std::int64_t>::max();
  if (c < -kTwo63) return std::numeric_limits<std::int64_t>::min();
  return static_cast<std::int64_t>(c);
}

void Encoder::Reset(double wheel_angle_rad) {
  counts_ = CountsFor(wheel_angle_rad);
  rate_rads_ = 0.0;
  time_s_ = 0.0;
  head_ = 0;
  filled_ = 1;
  hist_counts_[0] = counts_;
  hist_time_s_[0] = 0.0;
}

void Encoder::Step(double wheel_angle_rad, double dt_s) {
  counts_ = CountsFor(wheel_angle_rad);
  time_s_ += dt_s;
  constexpr int kRing = kMaxWindowSamples + 1;
  head_ = (head_ + 1) % kRing;
  hist_counts_[head_] = counts_;
  hist_time_s_[head_] = time_s_;
  if (filled_ < p_.speed_window_samples + 1) ++filled_;
  const int oldest = (head_ - (filled_ - 1) + kRing) % kRing;
  const double span_s = time_s_ - hist_time_s_[oldest];
  const double raw = span_s > 0.0 ? (static_cast<double>(counts_) - static_cast<double>(hist_counts_[oldest])) *
                                        wheel_step_rad_ / span_s
                                  : 0.0;
  rate_rads_ = FirstOrderLagStep(rate_rads_, raw, p_.speed_filter_time_constant_s, dt_s, lag_gain_);
}

}  // namespace steerfeel::plant
