// The link between plant and controller: delay line and in-process link.
#include "steerfeel/sim/link.h"

#include <gtest/gtest.h>

#include "steerfeel/sim/health.h"

namespace steerfeel::sim {
namespace {

TEST(DelayLine, ZeroPeriodsPassesEachItemAtOnce) {
  DelayLine<int> d(0);
  for (int i = 1; i <= 5; ++i) {
    d.Push(i);
    const auto out = d.Pop();
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(*out, i);
  }
}

TEST(DelayLine, ThreePeriodsDelaysByThreePushes) {
  // Pushed 1..8 one per period; by hand: nothing for three periods, then 1, 2, 3, 4, 5.
  DelayLine<int> d(3);
  const int expected[] = {0, 0, 0, 1, 2, 3, 4, 5};
  for (int i = 1; i <= 8; ++i) {
    d.Push(i);
    const auto out = d.Pop();
    if (expected[i - 1] == 0) {
      EXPECT_FALSE(out.has_value()) << "period " << i;
    } else {
      ASSERT_TRUE(out.has_value()) << "period " << i;
      EXPECT_EQ(*out, expected[i - 1]);
    }
  }
}

TEST(DelayLine, NothingPushedNothingPopped) {
  DelayLine<int> d(0);
  EXPECT_FALSE(d.Pop().has_value());
  d.Push(7);
  EXPECT_EQ(*d.Pop(), 7);
  EXPECT_FALSE(d.Pop().has_value());  // no new push: nothing new to deliver
}

TEST(InProcessLink, CarriesFramesAndCommandsUnchanged) {
  InProcessLink link;
  control::SensorFrame f;
  f.sequence = 3;
  f.encoder_angle_rad = 0.125;
  f.vehicle_speed_mps = 8.5;
  link.SendFrame(f);
  const auto got = link.ReceiveFrame();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->sequence, 3u);
  EXPECT_EQ(got->encoder_angle_rad, 0.125);
  EXPECT_EQ(got->vehicle_speed_mps, 8.5);
  control::ActuatorCommand c;
  c.torque_ref_Nm = -1.5;
  c.answers_sequence = 3;
  link.SendCommand(c);
  const auto cmd = link.ReceiveCommand();
  ASSERT_TRUE(cmd.has_value());
  EXPECT_EQ(cmd->torque_ref_Nm, -1.5);
  EXPECT_EQ(cmd->answers_sequence, 3u);
}

TEST(HealthMonitor, CountsRaisedBitsAndLatchesOnlyFaults) {
  HealthMonitor m;
  EXPECT_EQ(m.Tick(kHealthFeelLimited), kHealthFeelLimited);
  EXPECT_FALSE(m.faulted());
  EXPECT_EQ(m.Tick(0), 0u);  // a status does not latch
  EXPECT_EQ(m.Tick(kHealthLinkMissing), kHealthLinkMissing);
  EXPECT_TRUE(m.faulted());
  EXPECT_EQ(m.first_fault_tick(), 2);
  EXPECT_EQ(m.Tick(0), kHealthLinkMissing);  // the fault stays in the word
  EXPECT_EQ(m.Tick(kHealthFeelLimited), kHealthLinkMissing | kHealthFeelLimited);
  EXPECT_EQ(m.CountOf(kHealthLinkMissing), 1);
  EXPECT_EQ(m.CountOf(kHealthFeelLimited), 2);
  EXPECT_EQ(m.ticks(), 5);
}

TEST(HealthBits, EveryBitIsNamedOnceAndStatusAndFaultMasksSplitThem) {
  std::uint32_t seen = 0;
  for (const auto& b : kHealthBits) {
    EXPECT_EQ(seen & b.bit, 0u) << b.name;
    seen |= b.bit;
    EXPECT_FALSE(b.name.empty());
  }
  EXPECT_FALSE(IsFault(kHealthFeelLimited));
  EXPECT_FALSE(IsFault(kHealthLinkStartup));
  EXPECT_TRUE(IsFault(kHealthPlantNonFinite));
  EXPECT_TRUE(IsFault(kHealthPacerOverrun));
}

}  // namespace
}  // namespace steerfeel::sim
