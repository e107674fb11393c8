#include "steerfeel/can/rig_adapter.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace steerfeel::can {

void RigAdapterParams::Validate() const {
  if (counts_per_rev <= 0) {
    throw std::invalid_argument("RigAdapterParams: counts_per_rev = " +
                                std::to_string(counts_per_rev) + ": must be > 0");
  }
  if (!std::isfinite(gearbox_ratio) || gearbox_ratio == 0.0) {
    throw std::invalid_argument("RigAdapterParams: gearbox_ratio = " +
                                std::to_string(gearbox_ratio) +
                                ": must be finite and non-zero (negative flips the direction)");
  }
}

double WheelAngleFromRotorCounts(std::int32_t counts, const RigAdapterParams& p) {
  return static_cast<double>(counts) * (2.0 * std::numbers::pi) /
         (static_cast<double>(p.counts_per_rev) * p.gearbox_ratio);
}

bool RotorCountsFromWheelAngle(double wheel_angle_rad, const RigAdapterParams& p,
                               std::int32_t* counts) {
  const double c = std::round(wheel_angle_rad * static_cast<double>(p.counts_per_rev) *
                              p.gearbox_ratio / (2.0 * std::numbers::pi));
  // The comparison is false for NaN; the bounds are exact doubles, so the cast is defined.
  if (!(c >= static_cast<double>(std::numeric_limits<std::int32_t>::min()) &&
        c <= static_cast<double>(std::numeric_limits<std::int32_t>::max()))) {
    return false;
  }
  *counts = static_cast<std::int32_t>(c);
  return true;
}

}  // namespace steerfeel::can
