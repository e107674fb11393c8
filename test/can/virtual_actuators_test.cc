// The virtual actuators without a bus: commands in as frames, status frames out. Expected
// values from the rig's parameters (config/rig/thesis_rig.yaml) and physics, not from the code.
#include "virtual_actuators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace steerfeel::apps {
namespace {

const std::string kThesis = std::string(STEERFEEL_SOURCE_DIR) + "/scenarios/thesis/";

sim::Scenario HandsOff() {
  // end_stop_10kmh's rig and car, the driver's hands off all the time.
  return sim::LoadScenario(kThesis + "end_stop_10kmh.yaml", {"driver=[{type: hands_off}]"});
}

can::CanFrame FfbCmd(double torque_Nm, std::uint8_t counter, bool enable = true) {
  can::FfbTorqueCmd m;
  m.enable = enable;
  m.mode = enable ? can::FfbTorqueCmd::kModeTorque : can::FfbTorqueCmd::kModeOff;
  m.torque_setpoint_Nm = torque_Nm;
  can::CanFrame f;
  f.id = can::FfbTorqueCmd::kSpec.frame_id;
  f.len = can::FfbTorqueCmd::kSpec.dlc;
  EXPECT_TRUE(can::Encode(m, counter, f.data).ok());
  return f;
}

can::CanFrame RackCmd(double pinion_rad, std::uint8_t counter) {
  can::RackPosCmd m;
  m.enable = true;
  m.pinion_reference_rad = pinion_rad;
  m.speed_limit_rads = 6.0;
  can::CanFrame f;
  f.id = can::RackPosCmd::kSpec.frame_id;
  f.len = can::RackPosCmd::kSpec.dlc;
  EXPECT_TRUE(can::Encode(m, counter, f.data).ok());
  return f;
}

TEST(VirtualActuators, APathFollowingDriverIsRefusedNamingThePhase) {
  const sim::Scenario sc = sim::LoadScenario(kThesis + "track_short_10kmh.yaml");
  try {
    VirtualActuators a(sc);
    FAIL() << "accepted a path-following driver";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("path_following"), std::string::npos) << e.what();
  }
}

TEST(VirtualActuators, AnswersWithFfbStatusEveryStepAndRackStatusEverySecond) {
  const sim::Scenario sc = HandsOff();
  VirtualActuators a(sc);
  int ffb = 0, rack = 0;
  for (int k = 0; k < 100; ++k) {
    can::CanFrame out[2];
    const int n = a.Step(k * 0.001, 0.0, 0.001, out);
    for (int i = 0; i < n; ++i) {
      if (out[i].id == can::FfbStatus::kSpec.frame_id) {
        can::FfbStatus s;
        ASSERT_TRUE(can::Decode(out[i].data, out[i].len, &s).ok());
        EXPECT_EQ(s.faults, 0);  // no command yet is no timeout: nothing was ever commanded
        ++ffb;
      } else if (out[i].id == can::RackStatus::kSpec.frame_id) {
        ++rack;
      }
    }
  }
  EXPECT_EQ(ffb, 100);
  EXPECT_EQ(rack, 50);
}

TEST(VirtualActuators, TheCommandedTorqueTurnsTheWheelTheWayTheSignSays) {
  const sim::Scenario sc = HandsOff();
  VirtualActuators a(sc);
  // tau_ref = -2 N m: the actuator applies +2 N m to the column (DESIGN.md), more than the
  // column's 0.4 N m stiction + 0.4 N m cogging: the wheel turns to + (left).
  for (int k = 0; k < 100; ++k) {
    a.OnFrame(k * 0.001, FfbCmd(-2.0, static_cast<std::uint8_t>(k % 16)));
    can::CanFrame out[2];
    a.Step(k * 0.001, k * 0.001, 0.001, out);
  }
  EXPECT_TRUE(a.ffb_enabled_once());
  // Torque mode lag 1 ms: after 100 ms the delivered torque is the set-point.
  EXPECT_NEAR(a.rig().actuator_torque_Nm, -2.0, 1e-6);
  EXPECT_GT(a.rig().wheel_angle_rad, 0.0);
  // Upper bound from physics: the whole 2 N m accelerating the column's inertia
  // (0.035 + 81 * 1e-4 kg m^2) from rest for 0.1 s gives at most 0.5 * a * t^2.
  const double inertia = 0.035 + 81 * 1.0e-4;
  EXPECT_LT(a.rig().wheel_angle_rad, 0.5 * (2.0 / inertia) * 0.1 * 0.1);
  EXPECT_EQ(a.counters().commands_accepted, 100);
}

TEST(VirtualActuators, ItsOwnCommandTimeoutDropsTheTorqueAndReportsIt) {
  const sim::Scenario sc = HandsOff();
  VirtualActuators a(sc, 0.010);
  can::CanFrame out[2];
  for (int k = 0; k < 20; ++k) {
    a.OnFrame(k * 0.001, FfbCmd(-2.0, static_cast<std::uint8_t>(k % 16)));
    a.Step(k * 0.001, k * 0.001, 0.001, out);
  }
  // Last command at 0.019 s; timeout 10 ms: at 0.030 s and after, torque 0, fault reported.
  for (int k = 20; k < 40; ++k) a.Step(k * 0.001, k * 0.001, 0.001, out);
  can::FfbStatus s;
  ASSERT_TRUE(can::Decode(out[0].data, out[0].len, &s).ok());
  EXPECT_EQ(s.faults & can::FfbStatus::kFaultCommandTimeout, can::FfbStatus::kFaultCommandTimeout);
  EXPECT_NEAR(a.rig().actuator_torque_Nm, 0.0, 1e-4);  // 10 lag time constants after the step
  EXPECT_EQ(a.counters().ffb_timeouts, 1);
}

TEST(VirtualActuators, BadCrcAndRepeatedCommandsAreDropped) {
  const sim::Scenario sc = HandsOff();
  VirtualActuators a(sc);
  can::CanFrame bad = FfbCmd(-2.0, 0);
  bad.data[2] ^= 0x10;
  a.OnFrame(0.0, bad);
  EXPECT_EQ(a.counters().crc_errors, 1);
  EXPECT_FALSE(a.ffb_enabled_once());
  a.OnFrame(0.001, FfbCmd(-2.0, 3));
  a.OnFrame(0.002, FfbCmd(-5.0, 3));  // same counter: stale, dropped
  EXPECT_EQ(a.counters().repeated, 1);
  can::CanFrame out[2];
  for (int k = 0; k < 5; ++k) a.Step(0.002 + k * 0.001, 0.0, 0.001, out);
  EXPECT_NEAR(a.rig().actuator_torque_Nm, -2.0, 0.05);  // -2 applied, not -5
}

TEST(VirtualActuators, TheRackFollowsItsReferenceNoFasterThanSixRadPerSecond) {
  const sim::Scenario sc = HandsOff();
  VirtualActuators a(sc);
  can::CanFrame out[2];
  double max_rate = 0.0;
  for (int k = 0; k < 1500; ++k) {
    if (k % 2 == 0) a.OnFrame(k * 0.001, RackCmd(3.0, static_cast<std::uint8_t>((k / 2) % 16)));
    a.Step(k * 0.001, k * 0.001, 0.001, out);
    max_rate = std::max(max_rate, std::abs(a.rig().pinion_rate_rads));
    // Thesis 3.1: the rack actuator's pinion moves at most 6 rad/s: 3 rad takes >= 0.5 s.
    if (k == 249) {
      EXPECT_LT(a.rig().pinion_angle_rad, 6.0 * 0.25 + 1e-9);
    }
  }
  EXPECT_LE(max_rate, 6.0 + 1e-6);
  EXPECT_NEAR(a.rig().pinion_angle_rad, 3.0, 0.01);  // settled after 1.5 s
}

}  // namespace
}  // namespace steerfeel::apps
