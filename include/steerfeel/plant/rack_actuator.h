#pragma once
// The steering-rack actuator (thesis 2.3, 3.1): a position-controlled pinion following a
// pinion-angle reference. The rack is not coupled mechanically to the wheel (steer-by-wire).
//
// Model (pinion angle theta, rate omega, all at the pinion):
//   omega_cmd = clip(Kp * (theta_ref - theta), +-max_rate_rads)         position loop
//   tau_act   = clip(Kv * (omega_cmd - omega) + I, +-max_torque_Nm)     velocity PI loop
//   I'        = Ki * (omega_cmd - omega)      (frozen while tau_act is saturated that way)
//   J * omega' = tau_act + load_torque_Nm - b * omega
// integrated by SemiImplicitEulerStep (integrator.h). Hard limits that hold ALWAYS, also when
// the load back-drives the actuator: |omega| <= max_rate_rads (thesis: 6 rad/s, the motor's
// speed limit) and theta within [lo, hi] = [max(-travel, obstacle_min), min(travel,
// obstacle_max)] (thesis: +-9 rad). A stop is hard (position clamped, rate into it zeroed).
// obstacle_min_rad / obstacle_max_rad model a curb: the pinion stops there while the reference
// runs on, so reference - measured grows (what the feel model's obstacle detection, 4.3.1,
// looks for). load_torque_Nm: + pushes the pinion towards + angle.
// Stability needs Kv / J * dt < 2 (defaults: 0.25 at 1 kHz). MaxStep() states the range in
// which the discrete servo is also accurate (see there); beyond it the pinion limit-cycles
// between +-max_rate_rads (at the defaults and dt = 30 ms: test/sim/physics_test.cc).

#include "steerfeel/plant/integrator.h"

namespace steerfeel::plant {

struct RackActuatorParams {
  /// Rack + actuator inertia at the pinion [kg m^2].
  double inertia_kgm2 = 0.04;
  /// Viscous damping at the pinion [N m s/rad].
  double damping_Nms_per_rad = 0.2;
  /// Actuator torque limit at the pinion [N m].
  double max_torque_Nm = 100.0;
  /// Pinion rate limit (thesis 3.1: 6 rad/s) [rad/s].
  double max_rate_rads = 6.0;
  /// Pinion travel, +-travel_rad (thesis 3.1: 9 rad) [rad].
  double travel_rad = 9.0;
  /// Position-loop gain Kp [1/s].
  double position_gain_per_s = 30.0;
  /// Velocity-loop proportional gain Kv [N m s/rad].
  double velocity_gain_Nms_per_rad = 10.0;
  /// Velocity-loop integral gain Ki [N m/rad].
  double velocity_integral_gain_Nm_per_rad = 200.0;
  /// Curb / obstacle limits [rad]; at or beyond +-travel_rad they have no effect.
  double obstacle_min_rad = -9.0;
  double obstacle_max_rad = 9.0;
  /// blocked() when at a stop with the reference beyond it by more than this [rad].
  double blocked_tolerance_rad = 0.05;

  /// @throws ParamError (std::invalid_argument) naming the field, its value and the rule.
  void Validate() const;

  /// The largest step at which the servo's discrete update is accurate and stable, from its
  /// gains (model parameters), the tightest of:
  ///  - velocity loop: the semi-implicit Euler pole 1 - (Kv + b) dt / J must stay in [0, 1)
  ///    (no sign-alternating overshoot; < 2 is the bare stability edge): dt <= J / (Kv + b);
  ///  - velocity PI: its natural frequency sqrt(Ki / J) sampled >= 12 times a period:
  ///    dt <= 0.5 / sqrt(Ki / J);
  ///  - position loop: pole 1 - Kp dt in [0.5, 1): dt <= 0.5 / Kp.
  /// Defaults: 3.92 ms (velocity loop), so the thesis's 1 ms is well inside.
  StepLimit MaxStep() const;
};

class RackActuator {
 public:
  /// @throws std::invalid_argument if params are invalid.
  explicit RackActuator(const RackActuatorParams& params);

  /// Advances by dt_s (> 0, finite; Rig checks) following `reference_rad` under
  /// `load_torque_Nm`. Non-finite inputs must be filtered by the caller. Allocation-free.
  void Step(double reference_rad, double load_torque_Nm, double dt_s);

  /// Moves the curb limits at run time (a curb appears in a scenario). If the pinion is already
  /// beyond a new limit it is not moved; it just cannot go further out.
  /// @throws std::invalid_argument if min_rad >= max_rad, either is not finite, or the range
  /// leaves no travel.
  void SetObstacles(double min_rad, double max_rad);
  /// Restarts at rest at `angle_rad` (clamped to the limits), controller state cleared.
  void Reset(double angle_rad);

  double angle_rad() const { return theta_; }
  double rate_rads() const { return omega_; }
  /// Actuator torque at the pinion of the last step, + towards + angle [N m].
  double actuator_torque_Nm() const { return torque_Nm_; }
  double reference_rad() const { return ref_rad_; }
  /// At a stop (end stop or obstacle) with the reference beyond it by > blocked_tolerance_rad.
  bool blocked() const { return blocked_; }
  /// Resting on an obstacle limit that lies inside the travel.
  bool at_obstacle() const { return at_obstacle_; }
  /// Resting on a +-travel_rad end stop.
  bool at_end_stop() const { return at_end_stop_; }
  double lower_limit_rad() const { return lo_; }
  double upper_limit_rad() const { return hi_; }
  const RackActuatorParams& params() const { return p_; }

 private:
  void UpdateLimits();
  void UpdateFlags();
  RackActuatorParams p_;
  double lo_ = 0.0, hi_ = 0.0;
  double theta_ = 0.0, omega_ = 0.0, integral_Nm_ = 0.0, torque_Nm_ = 0.0, ref_rad_ = 0.0;
  bool blocked_ = false, at_obstacle_ = false, at_end_stop_ = false;
};

}  // namespace steerfeel::plant
