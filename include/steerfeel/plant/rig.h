#pragma once
// The thesis's test rig (2.4, 3.1) as one unit: steering wheel + column (column.h) on a 1:9
// planetary gearbox to the FFb actuator in torque mode (ffb_actuator.h) with cogging
// (cogging.h), its encoder (encoder.h) and torque estimator, and the steering-rack actuator
// (rack_actuator.h). docs/plant-rig.md gives the equations and where each value comes from.
//
// One Step, in order (all held over dt):
//   1. inputs checked: a non-finite torque counts as 0, a non-finite pinion reference keeps the
//      last good one; each sets a bit in RigOutput::faults. A non-finite or non-positive dt
//      leaves the state untouched and sets kFaultBadTimeStep.
//   2. FFb actuator: tau_act = lag(clip(ref_torque_Nm))                      (ffb_actuator.h)
//   3. column, eq. 3.1:  J d2delta = tau_driver - tau_act + tau_cog(9 delta) - tau_f - b ddelta
//      with J = J_wheel+column + J_rotor * 9^2 and Karnopp stick/slip          (column.h)
//   4. encoder sampled at the new wheel angle; speed estimate                   (encoder.h)
//   5. estimated torque tau_est = tau_act - tau_cog(new angle) + noise          (ffb_actuator.h)
//   6. rack actuator follows pinion_reference_rad under rack_load_Nm           (rack_actuator.h)
// Step allocates nothing, reads no clock, never throws and is deterministic: the only
// randomness is the estimator noise from the seed given to the constructor.

#include <cstdint>
#include <limits>

#include "steerfeel/plant/cogging.h"
#include "steerfeel/plant/column.h"
#include "steerfeel/plant/encoder.h"
#include "steerfeel/plant/ffb_actuator.h"
#include "steerfeel/plant/rack_actuator.h"

namespace steerfeel::plant {

struct RigParams {
  /// Steering-wheel angle per pinion angle (thesis: 1:1). Used by PinionReferenceFor().
  double steering_ratio = 1.0;
  ColumnParams column;
  GearboxParams gearbox;
  FfbActuatorParams ffb;
  CoggingParams cogging;
  EncoderParams encoder;
  RackActuatorParams rack;

  /// @throws ParamError (std::invalid_argument); the field is dotted ("column.stiction_Nm").
  void Validate() const;

  /// Total inertia at the wheel: wheel + column + FFb rotor reflected through the gearbox.
  double WheelInertia_kgm2() const {
    return column.wheel_column_inertia_kgm2 + ffb.rotor_inertia_kgm2 * gearbox.ratio * gearbox.ratio;
  }
  /// The tightest step limit of the rig's models: rack servo and column (see theirs). The FFb
  /// torque lag and the encoder's speed filter are exact discretisations of first-order lags
  /// (integrator.h, FirstOrderLagStep): stable and exact for a held input at any dt, so they
  /// add no bound; the encoder's window spans speed_window_samples steps, a latency of
  /// window * dt / 2 that a larger dt lengthens but does not destabilise.
  StepLimit MaxStep() const { return Tighter(rack.MaxStep(), column.MaxStep(WheelInertia_kgm2())); }
};

/// Inputs of one step. Angles ISO 8855: + = counter-clockwise wheel = turning left.
struct RigInput {
  /// Driver's hand torque on the wheel, + towards + wheel angle [N m].
  double driver_torque_Nm = 0.0;
  /// Feel generator's reference tau_ref at the wheel, + RESISTS a + wheel angle (the actuator
  /// applies -tau_ref to the column) [N m].
  double ref_torque_Nm = 0.0;
  /// Pinion-angle reference for the rack actuator (the sim: wheel angle / steering_ratio) [rad].
  double pinion_reference_rad = 0.0;
  /// Tyre load on the pinion, + pushes towards + pinion angle [N m].
  double rack_load_Nm = 0.0;
};

/// Fault bits of RigOutput::faults.
enum RigFault : std::uint32_t {
  kFaultNone = 0,
  kFaultNonFiniteDriverTorque = 1u << 0,
  kFaultNonFiniteRefTorque = 1u << 1,
  kFaultNonFinitePinionReference = 1u << 2,
  kFaultNonFiniteRackLoad = 1u << 3,
  kFaultBadTimeStep = 1u << 4,
};

/// State after a step (all at the end of the step).
struct RigOutput {
  // Steering wheel, true values.
  double wheel_angle_rad = 0.0;
  double wheel_rate_rads = 0.0;
  /// The wheel is held by stiction.
  bool wheel_stuck = true;
  // Encoder (what the actuator reports).
  std::int64_t encoder_counts = 0;
  double encoder_angle_rad = 0.0;   // at the wheel
  double encoder_rate_rads = 0.0;   // at the wheel
  // FFb actuator.
  /// Delivered actuator torque at the wheel, sign of tau_ref (+ resists + angle) [N m].
  double actuator_torque_Nm = 0.0;
  /// Same, at the motor shaft [N m].
  double motor_torque_Nm = 0.0;
  /// The reference was clipped by the actuator's torque limit.
  bool actuator_limited = false;
  /// Cogging torque at the wheel, + towards + angle (opposite sign convention to tau_ref) [N m].
  double cogging_torque_Nm = 0.0;
  /// The actuator's torque estimate, sign of tau_ref: actuator - cogging + noise [N m].
  double estimated_torque_Nm = 0.0;
  /// Column friction of the step, + opposing + motion [N m].
  double friction_torque_Nm = 0.0;
  // Rack actuator (pinion).
  double pinion_angle_rad = 0.0;
  double pinion_rate_rads = 0.0;
  double pinion_reference_rad = 0.0;  // the reference actually used
  double rack_actuator_torque_Nm = 0.0;
  bool rack_blocked = false;
  bool rack_at_obstacle = false;
  bool rack_at_end_stop = false;
  /// OR of RigFault bits for this step (0 = all inputs good).
  std::uint32_t faults = kFaultNone;
};

class Rig {
 public:
  /// @param seed seeds the torque estimator's noise (std::mt19937_64).
  /// @throws std::invalid_argument (ParamError) if params are invalid.
  Rig(const RigParams& params, std::uint64_t seed);

  /// Advances the rig by dt_s. Never throws; see the file comment.
  const RigOutput& Step(const RigInput& in, double dt_s);

  /// Restarts at rest: wheel at wheel_angle_rad, pinion at pinion_angle_rad, actuator torque 0.
  /// The noise generator is not reseeded. Not for the real-time loop's hot path (no
  /// allocation either, though).
  void Reset(double wheel_angle_rad, double pinion_angle_rad);
  /// Sets the wheel's state only (tests, initial conditions).
  void SetWheelState(double angle_rad, double rate_rads);
  /// Moves the rack's curb limits (rack_actuator.h). @throws std::invalid_argument.
  void SetObstacles(double min_rad, double max_rad);

  /// Pinion reference for a wheel angle: wheel angle / steering_ratio.
  double PinionReferenceFor(double wheel_angle_rad) const {
    return wheel_angle_rad / p_.steering_ratio;
  }

  const RigOutput& output() const { return out_; }
  const RigParams& params() const { return p_; }
  const Column& column() const { return column_; }
  const FfbActuator& actuator() const { return actuator_; }
  const Cogging& cogging() const { return cogging_; }
  const Encoder& encoder() const { return encoder_; }
  const RackActuator& rack() const { return rack_; }

 private:
  void FillOutputs(double estimated_torque_Nm);
  // Recomputes cogging_now_Nm_ from the column angle; called whenever that angle changes.
  void UpdateCogging();
  RigParams p_;
  Gearbox gearbox_;
  Column column_;
  FfbActuator actuator_;
  Cogging cogging_;
  Encoder encoder_;
  TorqueEstimator estimator_;
  RackActuator rack_;
  double last_pinion_reference_rad_ = 0.0;
  // Cogging torque at the column's current angle. The column moves only in Step, Reset and
  // SetWheelState, which all refresh it, so each step evaluates the cosines once instead of
  // three times (start-of-step torque, estimator, output) with bitwise the same values.
  double cogging_now_Nm_ = 0.0;
  double cogging_motor_angle_rad_ = std::numeric_limits<double>::quiet_NaN();  // its angle
  RigOutput out_;
};

}  // namespace steerfeel::plant
