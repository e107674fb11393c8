#include "steerfeel/plant/rig.h"

#include <bit>
#include <cmath>

#include "steerfeel/plant/rig_param_check.h"

namespace steerfeel::plant {

void RigParams::Validate() const {
  Require(std::isfinite(steering_ratio) && steering_ratio > 0.0, "steering_ratio",
          steering_ratio, "must be finite and > 0");
  auto sub = [](const char* prefix, const auto& s) {
    try {
      s.Validate();
    } catch (const ParamError& e) {
      throw e.WithPrefix(prefix);
    }
  };
  sub("column.", column);
  sub("gearbox.", gearbox);
  sub("ffb.", ffb);
  sub("cogging.", cogging);
  sub("encoder.", encoder);
  sub("rack.", rack);
}

namespace {
const RigParams& Checked(const RigParams& p) {
  p.Validate();
  return p;
}
}  // namespace

Rig::Rig(const RigParams& params, std::uint64_t seed)
    : p_(Checked(params)),
      gearbox_(p_.gearbox),
      column_(p_.column, gearbox_.ReflectedInertia_kgm2(p_.ffb.rotor_inertia_kgm2)),
      actuator_(p_.ffb, p_.gearbox),
      cogging_(p_.cogging),
      encoder_(p_.encoder, p_.gearbox.ratio),
      estimator_(p_.ffb.torque_estimate_noise_std_Nm, seed),
      rack_(p_.rack) {
  Reset(0.0, 0.0);
}

void Rig::Reset(double wheel_angle_rad, double pinion_angle_rad) {
  const double wheel = std::isfinite(wheel_angle_rad) ? wheel_angle_rad : 0.0;
  column_.SetState(wheel, 0.0);
  actuator_.Reset();
  encoder_.Reset(wheel);
  rack_.Reset(pinion_angle_rad);
  last_pinion_reference_rad_ = rack_.angle_rad();
  out_ = RigOutput{};
  UpdateCogging();
  FillOutputs(-cogging_now_Nm_);
}

void Rig::SetWheelState(double angle_rad, double rate_rads) {
  column_.SetState(angle_rad, rate_rads);
  encoder_.Reset(angle_rad);
  UpdateCogging();
  FillOutputs(actuator_.wheel_torque_Nm() - cogging_now_Nm_);
}

void Rig::SetObstacles(double min_rad, double max_rad) {
  rack_.SetObstacles(min_rad, max_rad);
  p_.rack = rack_.params();
  FillOutputs(out_.estimated_torque_Nm);
}

const RigOutput& Rig::Step(const RigInput& in, double dt_s) {
  std::uint32_t faults = kFaultNone;
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    out_.faults = kFaultBadTimeStep;
    return out_;
  }
  auto finite_or = [&faults](double v, double fallback, std::uint32_t bit) {
    if (std::isfinite(v)) return v;
    faults |= bit;
    return fallback;
  };
  const double driver = finite_or(in.driver_torque_Nm, 0.0, kFaultNonFiniteDriverTorque);
  const double ref = finite_or(in.ref_torque_Nm, 0.0, kFaultNonFiniteRefTorque);
  const double pinion_ref =
      finite_or(in.pinion_reference_rad, last_pinion_reference_rad_, kFaultNonFinitePinionReference);
  const double load = finite_or(in.rack_load_Nm, 0.0, kFaultNonFiniteRackLoad);
  last_pinion_reference_rad_ = pinion_ref;

  const double tau_act = actuator_.Step(ref, dt_s);
  const double tau_cog = cogging_now_Nm_;  // at the column angle the step starts from
  column_.Step(driver - tau_act + tau_cog, dt_s);  // eq. 3.1
  encoder_.Step(column_.angle_rad(), dt_s);
  UpdateCogging();  // at the new angle: for the estimator, the output and the next step
  const double tau_est = estimator_.Estimate(tau_act, cogging_now_Nm_);
  rack_.Step(pinion_ref, load, dt_s);

  FillOutputs(tau_est);
  out_.faults = faults;
  return out_;
}

void Rig::UpdateCogging() {
  // A stuck wheel keeps its angle (bit for bit): then the torque is the one already computed.
  const double motor_angle = gearbox_.MotorAngle_rad(column_.angle_rad());
  if (std::bit_cast<std::uint64_t>(motor_angle) ==
      std::bit_cast<std::uint64_t>(cogging_motor_angle_rad_)) {
    return;
  }
  cogging_motor_angle_rad_ = motor_angle;
  cogging_now_Nm_ = cogging_.Torque_Nm(motor_angle);
}

void Rig::FillOutputs(double estimated_torque_Nm) {
  out_.wheel_angle_rad = column_.angle_rad();
  out_.wheel_rate_rads = column_.rate_rads();
  out_.wheel_stuck = column_.stuck();
  out_.encoder_counts = encoder_.counts();
  out_.encoder_angle_rad = encoder_.angle_rad();
  out_.encoder_rate_rads = encoder_.rate_rads();
  out_.actuator_torque_Nm = actuator_.wheel_torque_Nm();
  out_.motor_torque_Nm = actuator_.motor_torque_Nm();
  out_.actuator_limited = actuator_.limited();
  out_.cogging_torque_Nm = cogging_now_Nm_;
  out_.estimated_torque_Nm = estimated_torque_Nm;
  out_.friction_torque_Nm = column_.friction_torque_Nm();
  out_.pinion_angle_rad = rack_.angle_rad();
  out_.pinion_rate_rads = rack_.rate_rads();
  out_.pinion_reference_rad = rack_.reference_rad();
  out_.rack_actuator_torque_Nm = rack_.actuator_torque_Nm();
  out_.rack_blocked = rack_.blocked();
  out_.rack_at_obstacle = rack_.at_obstacle();
  out_.rack_at_end_stop = rack_.at_end_stop();
}

}  // namespace steerfeel::plant
