#pragma once
// The rig outside the process (HIL: the real FFb and rack actuators behind the CAN gateway, or
// their virtual stand-ins). With an external rig the engine runs the scenario's vehicle alone:
// at each controller tick the rig step is replaced by the newest sample the rig reported, the
// vehicle steps with its pinion angle, and the vehicle's rack load is recorded but applied to
// nothing (the rig's rack actuator is position-controlled). The scenario's driver does not run
// (the hand torque comes from the human on the rig). engine.h has the tick order.
//
// Signs and units as in control/frames.h and lcmtypes/rig_state_t.lcm: SI, + left, torques
// with the sign of tau_ref.

#include <cstdint>
#include <optional>

namespace steerfeel::sim {

/// One report of the rig's sensors (the fields of rig_state_t).
struct RigSample {
  double time_s = 0.0;               // the rig's time of the sample [s]
  std::uint64_t sequence = 0;        // +1 per sample, first 1
  double encoder_angle_rad = 0.0;    // steering-wheel angle from the FFb encoder, + left
  double encoder_rate_rads = 0.0;
  double estimated_torque_Nm = 0.0;  // the FFb actuator's torque estimate, sign of tau_ref
  double pinion_angle_rad = 0.0;     // the rack actuator's measured pinion angle, + left
  double pinion_rate_rads = 0.0;
  std::uint32_t health = 0;          // the rig side's health word (sim/health.h bits)
};

class ExternalRig {
 public:
  virtual ~ExternalRig() = default;
  /// The newest sample that arrived since the last call, or nothing if none did. Called once
  /// per controller tick, before the tick's frame is sent.
  virtual std::optional<RigSample> TakeSample() = 0;
  /// No new sample (or command) for longer than timeout_s() is kHealthLinkMissing (the vehicle
  /// keeps the last pinion angle) [s], once the run's time is beyond timeout_at_start_s(): the
  /// start is a grace period (the first samples may come in bursts while the bus settles).
  virtual double timeout_s() const { return 0.05; }
  virtual double timeout_at_start_s() const { return 0.5; }
};

}  // namespace steerfeel::sim
