#pragma once
// LagGain: the gain of an exact first-order lag step (FirstOrderLagStep, integrator.h),
// remembered between steps. A header of its own so that model headers can hold one without
// pulling in Eigen.

#include <cmath>
#include <limits>

namespace steerfeel::plant {

/// The gain k = 1 - exp(-dt/tau) of FirstOrderLagStep, remembered for the last (tau, dt) it was
/// asked for: most lags see the same tau and dt at every step, so the exp runs once. Same
/// expression on the same operands, so the gain has bitwise the value FirstOrderLagStep uses.
class LagGain {
 public:
  double operator()(double tau_s, double dt_s) {
    if (!(tau_s == tau_s_ && dt_s == dt_s_)) {
      tau_s_ = tau_s;
      dt_s_ = dt_s;
      k_ = 1.0 - std::exp(-dt_s / tau_s);
    }
    return k_;
  }

 private:
  double tau_s_ = std::numeric_limits<double>::quiet_NaN();  // NaN: nothing cached yet
  double dt_s_ = std::numeric_limits<double>::quiet_NaN();
  double k_ = 0.0;
};

}  // namespace steerfeel::plant
