#pragma once
// The FFb actuator's position encoder and speed estimate (thesis 2.1.1: 4096 positions per
// revolution of the rotor). The rotor turns ratio (9) times per wheel revolution, so
//   counts = floor(motor_angle / (2 pi / counts_per_rev)),  motor_angle = ratio * wheel angle
//   wheel angle estimate = counts * 2 pi / counts_per_rev / ratio   (step 1.70e-4 rad = 0.0098 deg)
// The count is multi-turn (int64) and zero at wheel angle 0.
//
// Speed: the count difference over the last speed_window_samples steps divided by their total
// time, then a first-order lag of speed_filter_time_constant_s (exact, integrator.h). For a
// constant rate the window difference is exact at the window's centre. Latency for a ramp:
// window/2 plus, for the exact discrete lag, dt (1 - k) / k with k = 1 - exp(-dt/tau)
// (about tau - dt/2): defaults at 1 kHz 2 ms + 1.54 ms = 3.54 ms. Resolution before the filter:
// one count step / window time (0.043 rad/s at 4 ms).

#include <array>
#include <cstdint>

#include "steerfeel/plant/lag_gain.h"

namespace steerfeel::plant {

struct EncoderParams {
  /// Encoder positions per rotor revolution (thesis 2.1.1).
  int counts_per_rev = 4096;
  /// Steps the speed difference spans, 1 .. Encoder::kMaxWindowSamples.
  int speed_window_samples = 4;
  /// First-order lag on the windowed speed [s]; 0 = off.
  double speed_filter_time_constant_s = 0.002;

  /// @throws ParamError (std::invalid_argument) naming the field, its value and the rule.
  void Validate() const;
};

class Encoder {
 public:
  static constexpr int kMaxWindowSamples = 64;

  /// @param gear_ratio rotor revolutions per wheel revolution, > 0.
  /// @throws std::invalid_argument if params are invalid or gear_ratio <= 0.
  Encoder(const EncoderParams& params, double gear_ratio);

  /// Restarts at `wheel_angle_rad` at rest (the speed history is cleared).
  void Reset(double wheel_angle_rad);
  /// Samples the true wheel angle after a step of dt_s (> 0, finite). Allocation-free.
  void Step(double wheel_angle_rad, double dt_s);

  std::int64_t counts() const { return counts_; }
  /// Quantised wheel angle [rad].
  double angle_rad() const { return static_cast<double>(counts_) * wheel_step_rad_; }
  /// Speed estimate at the wheel [rad/s].
  double rate_rads() const { return rate_rads_; }
  /// One count at the wheel: 2 pi / (counts_per_rev * ratio) [rad].
  double wheel_step_rad() const { return wheel_step_rad_; }
  std::int64_t CountsFor(double wheel_angle_rad) const;

 private:
  EncoderParams p_;
  double gear_ratio_;
  double motor_step_rad_;
  double wheel_step_rad_;
  std::int64_t counts_ = 0;
  double rate_rads_ = 0.0;
  LagGain lag_gain_;
  // Ring of the last window+1 (time, counts) samples; time accumulates the dt passed in.
  std::array<std::int64_t, kMaxWindowSamples + 1> hist_counts_{};
  std::array<double, kMaxWindowSamples + 1> hist_time_s_{};
  int head_ = 0;
  int filled_ = 1;
  double time_s_ = 0.0;
};

}  // namespace steerfeel::plant
