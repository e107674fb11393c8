#include "virtual_actuators.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace steerfeel::apps {
namespace {

std::unique_ptr<plant::Driver> BuildDriver(const sim::Scenario& sc) {
  std::vector<plant::Driver::Entry> entries;
  for (const auto& spec : sc.driver) {
    if (spec.type == "path_following") {
      throw std::invalid_argument(
          sc.file + ": driver phase '" + spec.type +
          "' needs the car's position and heading, which the CAN bus does not carry "
          "(steerfeel-can-actuators runs torque_profile, breakaway_ramp, hands_off and "
          "angle_tracking phases)");
    }
    entries.push_back({spec.make(), spec.start_s});
  }
  return std::make_unique<plant::Driver>(std::move(entries));
}

can::CanFrame Frame(const can::FrameSpec& s, const std::uint8_t* data) {
  can::CanFrame f;
  f.id = s.frame_id;
  f.len = s.dlc;
  std::memcpy(f.data, data, s.dlc);
  return f;
}

}  // namespace

VirtualActuators::VirtualActuators(const sim::Scenario& sc, double command_timeout_s)
    : sc_(sc), rig_(sc.rig, sc.seed), driver_(BuildDriver(sc)), timeout_s_(command_timeout_s) {
  if (!(command_timeout_s > 0.0) || !std::isfinite(command_timeout_s))
    throw std::invalid_argument("command timeout = " + std::to_string(command_timeout_s) +
                                " s: must be positive");
  adapter_.counts_per_rev = sc.rig.encoder.counts_per_rev;
  adapter_.gearbox_ratio = sc.rig.gearbox.ratio;
  adapter_.Validate();
  const double pinion0 = rig_.PinionReferenceFor(sc.initial_wheel_angle_rad);
  rig_.Reset(sc.initial_wheel_angle_rad, pinion0);
}

template <class M>
bool VirtualActuators::Accept(const can::CanFrame& f, M* m, const bool* have,
                              std::uint8_t* last_counter) {
  const can::DecodeResult r = can::Decode(f.data, f.len, m);
  if (!r.ok()) {
    ++(r.status == can::CodecStatus::kBadCrc ? n_.crc_errors : n_.malformed);
    return false;
  }
  // A stale frame (the counter did not advance) is dropped; a gap is accepted (resync).
  if (have && *have && r.counter == *last_counter) {
    ++n_.repeated;
    return false;
  }
  if (last_counter) *last_counter = r.counter;
  return true;
}

void VirtualActuators::OnFrame(double now_s, const can::CanFrame& f) {
  if (f.error || f.extended || f.rtr || f.fd) {
    ++n_.foreign;
    return;
  }
  if (f.id == can::FfbTorqueCmd::kSpec.frame_id) {
    can::FfbTorqueCmd m;
    if (!Accept(f, &m, &have_ffb_, &ffb_counter_rx_)) return;
    ffb_ = m;
    have_ffb_ = true;
    ffb_s_ = now_s;
    enabled_once_ = enabled_once_ || (m.enable && m.mode == can::FfbTorqueCmd::kModeTorque);
    ++n_.commands_accepted;
  } else if (f.id == can::RackPosCmd::kSpec.frame_id) {
    can::RackPosCmd m;
    if (!Accept(f, &m, &have_rack_, &rack_counter_rx_)) return;
    rack_ = m;
    have_rack_ = true;
    rack_s_ = now_s;
    ++n_.commands_accepted;
  } else if (f.id == can::VehSpeed::kSpec.frame_id) {
    can::VehSpeed m;
    if (!Accept(f, &m, nullptr, nullptr)) return;
    speed_mps_ = m.speed_mps;
    have_speed_ = true;
  } else if (f.id != can::FfbStatus::kSpec.frame_id && f.id != can::RackStatus::kSpec.frame_id) {
    ++n_.foreign;
  }
}

int VirtualActuators::Step(double now_s, double t_s, double dt_s, can::CanFrame out[2]) {
  const plant::RigOutput& r0 = rig_.output();
  // The actuators' own command timeouts.
  const bool ffb_fresh = have_ffb_ && now_s - ffb_s_ <= timeout_s_;
  const bool rack_fresh = have_rack_ && now_s - rack_s_ <= timeout_s_;
  if (have_ffb_ && !ffb_fresh && !ffb_timed_out_) ++n_.ffb_timeouts;
  if (have_rack_ && !rack_fresh && !rack_timed_out_) ++n_.rack_timeouts;
  ffb_timed_out_ = have_ffb_ && !ffb_fresh;
  rack_timed_out_ = have_rack_ && !rack_fresh;

  plant::DriverObservation obs;
  obs.t_s = t_s;
  obs.wheel_angle_rad = r0.wheel_angle_rad;
  obs.wheel_rate_rads = r0.wheel_rate_rads;
  obs.speed_mps = have_speed_ ? speed_mps_ : sc_.speed_mps(t_s);
  obs.steering_ratio = sc_.rig.steering_ratio;
  obs.steering_gear_ratio = sc_.vehicle.steering_gear_ratio;
  hand_torque_Nm_ = driver_->step(obs, dt_s).hand_torque_Nm;

  plant::RigInput in;
  in.driver_torque_Nm = hand_torque_Nm_;
  const bool torque_on = ffb_fresh && ffb_.enable && ffb_.mode == can::FfbTorqueCmd::kModeTorque;
  in.ref_torque_Nm = torque_on ? ffb_.torque_setpoint_Nm : 0.0;
  const bool rack_on = rack_fresh && rack_.enable;
  in.pinion_reference_rad = rack_on ? rack_.pinion_reference_rad : r0.pinion_angle_rad;
  in.rack_load_Nm = 0.0;
  const plant::RigOutput& r = rig_.Step(in, dt_s);

  int n = 0;
  std::uint8_t buf[can::kMaxDlc];
  can::FfbStatus fs;
  fs.faults = ffb_timed_out_ ? can::FfbStatus::kFaultCommandTimeout : 0;
  const bool counts_fit = r.encoder_counts >= -(std::int64_t{1} << 23) &&
                          r.encoder_counts < (std::int64_t{1} << 23);
  if (!counts_fit) fs.faults |= can::FfbStatus::kFaultEncoder;
  fs.rotor_position_counts = counts_fit ? static_cast<std::int32_t>(r.encoder_counts) : 0;
  fs.speed_rads = r.encoder_rate_rads;
  fs.torque_estimate_Nm = r.estimated_torque_Nm;
  if (can::Encode(fs, ffb_counter_tx_.Next(), buf).ok()) {
    out[n++] = Frame(can::FfbStatus::kSpec, buf);
  } else {
    ++n_.malformed;  // a value beyond the DBC (e.g. a speed over 20 rad/s): no frame this cycle
  }
  if (step_ % 2 == 0) {
    can::RackStatus rs;
    rs.faults = rack_timed_out_ ? can::RackStatus::kFaultCommandTimeout : 0;
    rs.pinion_angle_rad = r.pinion_angle_rad;
    rs.pinion_rate_rads = r.pinion_rate_rads;
    rs.load_Nm = r.rack_actuator_torque_Nm;
    if (can::Encode(rs, rack_counter_tx_.Next(), buf).ok()) {
      out[n++] = Frame(can::RackStatus::kSpec, buf);
    } else {
      ++n_.malformed;
    }
  }
  ++step_;
  ++n_.steps;
  return n;
}

}  // namespace steerfeel::apps
