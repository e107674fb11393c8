#include "steerfeel/plant/ffb_actuator.h"

#include <algorithm>
#include <cmath>

#include "steerfeel/plant/integrator.h"
#include "steerfeel/plant/rig_param_check.h"

namespace steerfeel::plant {

void GearboxParams::Validate() const {
  Require(std::isfinite(ratio) && ratio > 0.0, "ratio", ratio, "must be finite and > 0");
  Require(std::isfinite(efficiency) && efficiency > 0.0 && efficiency <= 1.0, "efficiency",
          efficiency, "must be in (0, 1]");
}

namespace {
const GearboxParams& Checked(const GearboxParams& p) {
  p.Validate();
  return p;
}
const FfbActuatorParams& Checked(const FfbActuatorParams& p) {
  p.Validate();
  return p;
}
}  // namespace

Gearbox::Gearbox(const GearboxParams& params) : p_(Checked(params)) {}

void FfbActuatorParams::Validate() const {
  Require(std::isfinite(rotor_inertia_kgm2) && rotor_inertia_kgm2 >= 0.0, "rotor_inertia_kgm2",
          rotor_inertia_kgm2, "must be finite and >= 0");
  Require(std::isfinite(max_motor_torque_Nm) && max_motor_torque_Nm > 0.0, "max_motor_torque_Nm",
          max_motor_torque_Nm, "must be finite and > 0");
  Require(std::isfinite(torque_time_constant_s) && torque_time_constant_s >= 0.0,
          "torque_time_constant_s", torque_time_constant_s, "must be finite and >= 0");
  Require(std::isfinite(torque_estimate_noise_std_Nm) && torque_estimate_noise_std_Nm >= 0.0,
          "torque_estimate_noise_std_Nm", torque_estimate_noise_std_Nm, "must be finite and >= 0");
}

FfbActuator::FfbActuator(const FfbActuatorParams& params, const GearboxParams& gearbox)
    : p_(Checked(params)), gearbox_(gearbox) {}

double FfbActuator::Step(double ref_torque_Nm, double dt_s) {
  const double ref = std::isfinite(ref_torque_Nm) ? ref_torque_Nm : 0.0;
  const double cmd = gearbox_.MotorTorque_Nm(ref);
  const double lim = p_.max_motor_torque_Nm;
  limited_ = std::abs(cmd) > lim;
  const double clipped = std::clamp(cmd, -lim, lim);
  motor_torque_Nm_ = FirstOrderLagStep(motor_torque_Nm_, clipped, p_.torque_time_constant_s, dt_s,
                                       lag_gain_);
  return wheel_torque_Nm();
}

TorqueEstimator::TorqueEstimator(double noise_std_Nm, std::uint64_t seed)
    : std_Nm_(noise_std_Nm), rng_(seed) {
  Require(std::isfinite(noise_std_Nm) && noise_std_Nm >= 0.0, "torque_estimate_noise_std_Nm",
          noise_std_Nm, "must be finite and >= 0");
}

double TorqueEstimator::Gaussian() {
  // Box-Muller on the engine's raw output: fixed by the seed on every standard library.
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  constexpr double kTwoPi = 6.283185307179586476925;
  constexpr double kInv53 = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * kInv53;  // (0, 1]
  const double u2 = static_cast<double>(rng_() >> 11) * kInv53;          // [0, 1)
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

double TorqueEstimator::Estimate(double actuator_wheel_torque_Nm, double cogging_wheel_torque_Nm) {
  return actuator_wheel_torque_Nm - cogging_wheel_torque_Nm + std_Nm_ * Gaussian();
}

}  // namespace steerfeel::plant
