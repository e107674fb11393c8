#pragma once
// Steering wheel + column of the test rig, thesis eq. 3.1, with friction that can stick.
//
//   J * d2(delta)/dt2 = tau_applied - tau_f - b * d(delta)/dt
//   tau_applied = tau_driver - tau_actuator_at_wheel + tau_cogging_at_wheel   (Rig sums these)
//
// J is the wheel + column inertia plus whatever the caller reflects onto it (the FFb rotor
// through the gearbox, J_rotor * ratio^2; see Rig). All angles at the steering wheel, positive
// counter-clockwise as the driver sees it; torques positive towards positive angle.
//
// Friction (Karnopp): while |rate| < stick_velocity_rads the wheel holds (rate set to exactly 0)
// as long as |tau_applied| <= stiction_Nm; otherwise it slips against the Coulomb torque
// coulomb_friction_Nm * sign(.) plus the viscous b * rate. A slipping wheel whose velocity would
// change sign within a step is stopped at zero (and held if it can be) instead of chattering.
// Integration: steerfeel::plant::SemiImplicitEulerStep (integrator.h).

#include "steerfeel/plant/integrator.h"

namespace steerfeel::plant {

struct ColumnParams {
  /// Steering wheel + column inertia, without the FFb rotor [kg m^2].
  double wheel_column_inertia_kgm2 = 0.035;
  /// Viscous damping b of eq. 3.1 [N m s/rad].
  double damping_Nms_per_rad = 0.05;
  /// Kinetic (Coulomb) friction while slipping [N m]; eq. 3.1's "constant" tau_f.
  double coulomb_friction_Nm = 0.3;
  /// Breakaway (stiction) torque, >= coulomb_friction_Nm [N m].
  double stiction_Nm = 0.4;
  /// Karnopp band: below this |rate| the wheel may stick [rad/s].
  double stick_velocity_rads = 1e-3;

  /// @throws ParamError (std::invalid_argument) naming the field, its value and the rule.
  void Validate() const;

  /// The largest step at which the column's update is accurate, for total inertia J (the
  /// wheel's plus what is reflected onto it): the viscous pole 1 - b dt / J of the
  /// semi-implicit Euler step must stay in [0, 1): dt <= J / b (model parameters; defaults
  /// 0.86 s, no practical bound). Stiction needs no bound: a velocity that would cross zero
  /// within a step is stopped there (Step), whatever dt.
  StepLimit MaxStep(double total_inertia_kgm2) const;
};

class Column {
 public:
  /// @param reflected_inertia_kgm2 inertia added to the wheel's (e.g. J_rotor * ratio^2), >= 0.
  /// @throws std::invalid_argument if params are invalid or reflected_inertia_kgm2 < 0.
  explicit Column(const ColumnParams& params, double reflected_inertia_kgm2 = 0.0);

  /// Advances the wheel by dt_s under `applied_torque_Nm` (everything except friction and the
  /// viscous damping; + towards + angle), held over the step. dt_s must be > 0 and finite (Rig
  /// checks). Allocation-free.
  void Step(double applied_torque_Nm, double dt_s);

  /// Sets the state (initial conditions, tests). The wheel is marked stuck iff rate == 0.
  void SetState(double angle_rad, double rate_rads);

  double angle_rad() const { return q_(0); }
  double rate_rads() const { return v_(0); }
  /// True if the last step held the wheel by stiction.
  bool stuck() const { return stuck_; }
  /// Friction torque of the last step, + opposing + motion (excludes the viscous term) [N m].
  double friction_torque_Nm() const { return friction_Nm_; }
  /// Total inertia J used in eq. 3.1 [kg m^2].
  double inertia_kgm2() const { return inertia_kgm2_; }
  const ColumnParams& params() const { return p_; }

 private:
  ColumnParams p_;
  double inertia_kgm2_;
  Vec<1> q_ = Vec<1>::Zero();
  Vec<1> v_ = Vec<1>::Zero();
  bool stuck_ = true;
  double friction_Nm_ = 0.0;
};

}  // namespace steerfeel::plant
