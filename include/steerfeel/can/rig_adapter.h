#pragma once
// The one place that knows how the rig's actuators count: FFb rotor encoder counts <-> steering-
// wheel angle. Edit this (and config/can/steerfeel_rig.dbc) to fit other actuators; see
// docs/can.md "Using your own actuators".
//
//   wheel_angle_rad = counts * 2 pi / (counts_per_rev * gearbox_ratio)
//
// SIGN: counts + left (counter-clockwise seen by the driver), like every angle (DESIGN.md). An
// encoder that counts the other way: give a negative gearbox_ratio (it flips the direction).
// Pure functions; no plant headers.

#include <cstdint>

namespace steerfeel::can {

struct RigAdapterParams {
  std::int32_t counts_per_rev = 4096;  // encoder counts per rotor revolution
  double gearbox_ratio = 9.0;          // rotor angle / wheel angle (planetary 1:9)

  /// @throws std::invalid_argument naming the field, its value and the rule if counts_per_rev
  /// <= 0 or gearbox_ratio is zero or not finite.
  void Validate() const;
};

/// Steering-wheel angle [rad] of a rotor position [counts].
double WheelAngleFromRotorCounts(std::int32_t counts, const RigAdapterParams& p);

/// Rotor position [counts] nearest to a wheel angle [rad]. Returns false, writing nothing, if
/// the angle is not finite or the counts do not fit an int32 (the DBC signal is narrower:
/// Encode checks that).
bool RotorCountsFromWheelAngle(double wheel_angle_rad, const RigAdapterParams& p,
                               std::int32_t* counts);

}  // namespace steerfeel::can
