#pragma once
// Force-feedback (FFb) actuator of the rig (thesis 2.1.1) behind its planetary gearbox (2.1.2),
// run in torque mode, and its integrated torque estimator.
//
// SIGN: every torque here is expressed at the steering wheel in the sign of the feel
// generator's reference tau_ref: POSITIVE RESISTS A POSITIVE WHEEL ANGLE. The actuator applies
// MINUS this torque to the column, i.e. in the column equation (column.h)
//   tau_applied = tau_driver - FfbActuator::wheel_torque_Nm() + tau_cogging.
//
// Gearbox (1:9): motor angle = ratio * wheel angle; wheel torque = ratio * efficiency * motor
// torque; the rotor's inertia appears at the wheel as J_rotor * ratio^2.
//
// Torque mode: the drive converts the wheel-torque set-point to a motor torque with the nominal
// gearbox (tau_ref / (ratio * efficiency)), clips it to +-max_motor_torque_Nm (current limit),
// and delivers it through a first-order lag of torque_time_constant_s (current-loop bandwidth),
// integrated exactly (FirstOrderLagStep, integrator.h). So at the wheel
//   tau_act = lag(clip(tau_ref, +-ratio * efficiency * max_motor_torque_Nm)).

#include <cstdint>
#include <random>

#include "steerfeel/plant/lag_gain.h"

namespace steerfeel::plant {

struct GearboxParams {
  /// Rotor revolutions per wheel revolution (thesis 2.1.2: 1:9).
  double ratio = 9.0;
  /// Torque efficiency, wheel torque = ratio * efficiency * motor torque, in (0, 1].
  double efficiency = 0.9;

  /// @throws ParamError (std::invalid_argument) naming the field, its value and the rule.
  void Validate() const;
};

/// Planetary gearbox: pure kinematic/static relations.
class Gearbox {
 public:
  /// @throws std::invalid_argument if params are invalid.
  explicit Gearbox(const GearboxParams& params);
  double MotorAngle_rad(double wheel_angle_rad) const { return p_.ratio * wheel_angle_rad; }
  double WheelAngle_rad(double motor_angle_rad) const { return motor_angle_rad / p_.ratio; }
  double WheelTorque_Nm(double motor_torque_Nm) const {
    return p_.ratio * p_.efficiency * motor_torque_Nm;
  }
  double MotorTorque_Nm(double wheel_torque_Nm) const {
    return wheel_torque_Nm / (p_.ratio * p_.efficiency);
  }
  double ReflectedInertia_kgm2(double rotor_inertia_kgm2) const {
    return rotor_inertia_kgm2 * p_.ratio * p_.ratio;
  }
  const GearboxParams& params() const { return p_; }

 private:
  GearboxParams p_;
};

struct FfbActuatorParams {
  /// Rotor inertia at the motor shaft [kg m^2]; reflected onto the wheel by the Rig.
  double rotor_inertia_kgm2 = 1.0e-4;
  /// Motor torque limit (current limit) [N m at the motor shaft].
  double max_motor_torque_Nm = 1.5;
  /// Torque-mode lag time constant [s]; 0 = no lag.
  double torque_time_constant_s = 0.001;
  /// Standard deviation of the torque estimator's Gaussian noise, at the wheel [N m].
  double torque_estimate_noise_std_Nm = 0.02;

  /// @throws ParamError (std::invalid_argument) naming the field, its value and the rule.
  void Validate() const;
};

class FfbActuator {
 public:
  /// @throws std::invalid_argument if either params struct is invalid.
  FfbActuator(const FfbActuatorParams& params, const GearboxParams& gearbox);

  /// Advances the torque loop by dt_s with set-point `ref_torque_Nm` (tau_ref at the wheel,
  /// + resists + angle) held over the step. Returns wheel_torque_Nm(). A non-finite set-point
  /// is treated as 0 (Rig flags it). Allocation-free.
  double Step(double ref_torque_Nm, double dt_s);

  /// Delivered torque at the wheel, sign of tau_ref (applied to the column as minus this) [N m].
  double wheel_torque_Nm() const { return gearbox_.WheelTorque_Nm(motor_torque_Nm_); }
  /// Delivered motor torque at the rotor, same sign [N m].
  double motor_torque_Nm() const { return motor_torque_Nm_; }
  /// The largest |wheel torque| the actuator can deliver [N m].
  double max_wheel_torque_Nm() const { return gearbox_.WheelTorque_Nm(p_.max_motor_torque_Nm); }
  /// True if the last set-point was clipped by the torque limit.
  bool limited() const { return limited_; }
  void Reset() { motor_torque_Nm_ = 0.0; limited_ = false; }
  const Gearbox& gearbox() const { return gearbox_; }
  const FfbActuatorParams& params() const { return p_; }

 private:
  FfbActuatorParams p_;
  Gearbox gearbox_;
  double motor_torque_Nm_ = 0.0;
  bool limited_ = false;
  LagGain lag_gain_;
};

/// The actuator's integrated torque estimator as the thesis plots it ("estimated torque"): the
/// net torque the actuator side exerts on the wheel, in tau_ref's sign, INCLUDING the cogging
///   tau_est = tau_act - tau_cogging + N(0, noise_std^2)
/// (tau_cogging + towards + angle, so a cogging torque pushing the wheel forward lowers the
/// resisting torque). Noise from a std::mt19937_64 seeded by the constructor, turned Gaussian
/// by Box-Muller on the raw 64-bit output, so the sequence is fixed by the seed alone.
class TorqueEstimator {
 public:
  /// @throws std::invalid_argument if noise_std_Nm is negative or not finite.
  TorqueEstimator(double noise_std_Nm, std::uint64_t seed);
  double Estimate(double actuator_wheel_torque_Nm, double cogging_wheel_torque_Nm);

 private:
  double Gaussian();
  double std_Nm_;
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace steerfeel::plant
