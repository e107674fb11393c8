#pragma once
// The rig's actuators as the CAN bus sees them (steerfeel-can-actuators): the plant's rig model
// (steering wheel + column, 1:9 gearbox, FFb actuator in torque mode with cogging and its
// torque estimate, rack actuator with its 6 rad/s limit; plant/rig.h) driven by the scenario's
// driver, taking FFB_TorqueCmd and RACK_PosCmd and answering with FFB_Status (every 1 ms) and
// RACK_Status (every 2 ms) as the real actuators would. Models meet the transport here, in the
// apps layer (DESIGN.md); this class does no I/O and reads no clock.
//
// As a real servo does, each actuator has its own command timeout: no valid command for
// command_timeout_s -> FFb torque 0 (rack: holds its position) and the *_Faults bit
// "command timeout" set, until commands come again. Received commands are E2E-checked (CRC with
// the DataID; a repeated counter is a stale frame) and dropped when bad.
//
// The rig's rack carries no road load (the real rig's rack actuator has none either; the
// vehicle's aligning torque reaches the driver through the feel model). A driver phase that
// needs the car's pose (path_following) is refused: the bus carries only the vehicle speed.

#include <cstdint>
#include <memory>

#include "steerfeel/can/codec.h"
#include "steerfeel/can/e2e.h"
#include "steerfeel/can/rig_adapter.h"
#include "steerfeel/can/socketcan.h"
#include "steerfeel/plant/driver.h"
#include "steerfeel/plant/rig.h"
#include "steerfeel/sim/scenario.h"

namespace steerfeel::apps {

struct VirtualActuatorCounters {
  std::int64_t commands_accepted = 0;
  std::int64_t crc_errors = 0;
  std::int64_t repeated = 0;
  std::int64_t malformed = 0;
  std::int64_t foreign = 0;
  std::int64_t ffb_timeouts = 0;   // command-timeout episodes of the FFb
  std::int64_t rack_timeouts = 0;
  std::int64_t steps = 0;
};

class VirtualActuators {
 public:
  /// @throws std::invalid_argument for a scenario the bus cannot drive (path_following).
  explicit VirtualActuators(const sim::Scenario& scenario, double command_timeout_s = 0.010);

  /// A frame from the bus at now_s (the actuators' clock, the same as Step's t_s).
  void OnFrame(double now_s, const can::CanFrame& frame);
  /// Advances the rig by dt_s and returns the status frames due (FFB_Status every step,
  /// RACK_Status every second step), how many in the return value. now_s: the actuators' clock
  /// (OnFrame's, for the command timeouts); t_s: the scenario's time (the driver's programme).
  int Step(double now_s, double t_s, double dt_s, can::CanFrame out[2]);

  const plant::RigOutput& rig() const { return rig_.output(); }
  double hand_torque_Nm() const { return hand_torque_Nm_; }
  /// True once an enabled torque-mode FFB_TorqueCmd has arrived.
  bool ffb_enabled_once() const { return enabled_once_; }
  const VirtualActuatorCounters& counters() const { return n_; }

 private:
  // Decodes f into *m (bad CRC / malformed: counted, false); with `have`: a counter equal to
  // *last_counter of an accepted frame (*have) is a stale repeat (counted, false).
  template <class M>
  bool Accept(const can::CanFrame& f, M* m, const bool* have, std::uint8_t* last_counter);

  const sim::Scenario& sc_;
  plant::Rig rig_;
  std::unique_ptr<plant::Driver> driver_;
  can::RigAdapterParams adapter_;
  double timeout_s_;
  // Newest valid commands.
  bool have_ffb_ = false, have_rack_ = false, enabled_once_ = false;
  can::FfbTorqueCmd ffb_{};
  can::RackPosCmd rack_{};
  double ffb_s_ = 0.0, rack_s_ = 0.0;
  bool ffb_timed_out_ = false, rack_timed_out_ = false;
  std::uint8_t ffb_counter_rx_ = 0, rack_counter_rx_ = 0;  // of the last accepted command
  double speed_mps_ = 0.0;
  bool have_speed_ = false;
  can::AliveCounter ffb_counter_tx_, rack_counter_tx_;
  double hand_torque_Nm_ = 0.0;
  std::int64_t step_ = 0;
  VirtualActuatorCounters n_;
};

}  // namespace steerfeel::apps
