// The plant's caches that must not change a single bit (README "Performance"): LagGain against
// FirstOrderLagStep, and the rig's cogging torque kept between steps.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "steerfeel/plant/cogging.h"
#include "steerfeel/plant/integrator.h"
#include "steerfeel/plant/rig.h"

namespace steerfeel::plant {
namespace {

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

TEST(PlantExact, LagGainGivesBitwiseFirstOrderLagStep) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // (tau, dt) pairs: repeats, changes, back again, signed zeros, no lag, infinities, NaN.
  const std::vector<std::pair<double, double>> seq = {
      {0.005, 1e-3}, {0.005, 1e-3}, {0.005, 2e-3}, {0.005, 1e-3}, {0.03, 1e-3},  {0.03, 1e-3},
      {0.005, 1e-3}, {0.0, 1e-3},   {0.005, 0.0},  {0.005, -0.0}, {0.005, 0.0},  {inf, 1e-3},
      {0.005, inf},  {nan, 1e-3},   {0.005, nan},  {0.005, 1e-3}, {-1.0, 1e-3}, {1e-300, 1.0}};
  LagGain gain;
  double y_ref = 0.25, y = 0.25;
  for (std::size_t k = 0; k < seq.size(); ++k) {
    const double u = std::sin(0.3 * static_cast<double>(k) + 1.0);
    y_ref = FirstOrderLagStep(y_ref, u, seq[k].first, seq[k].second);
    y = FirstOrderLagStep(y, u, seq[k].first, seq[k].second, gain);
    ASSERT_EQ(Bits(y), Bits(y_ref)) << "k=" << k;
  }
}

TEST(PlantExact, TheRigsCoggingTorqueIsBitwiseTheOneAtTheColumnAngle) {
  RigParams p;
  const Cogging cogging(p.cogging);
  Rig rig(p, 7);
  auto expect_at_wheel = [&](const char* where) {
    const double expected =
        cogging.Torque_Nm(Gearbox(p.gearbox).MotorAngle_rad(rig.output().wheel_angle_rad));
    ASSERT_EQ(Bits(rig.output().cogging_torque_Nm), Bits(expected)) << where;
  };
  expect_at_wheel("after construction");
  RigInput in;
  for (int k = 0; k < 3000; ++k) {
    // Hands on, then off (the wheel sticks: the cached torque is reused), then on again.
    in.driver_torque_Nm = k < 1000 || k >= 2000 ? 1.5 * std::sin(3e-3 * k) : 0.0;
    rig.Step(in, 1e-3);
    expect_at_wheel("step");
  }
  rig.SetWheelState(0.321, 0.0);
  expect_at_wheel("SetWheelState");
  rig.Reset(-0.0, 0.0);
  expect_at_wheel("Reset(-0)");
  rig.Reset(1.0, 0.0);
  expect_at_wheel("Reset(1)");
}

}  // namespace
}  // namespace steerfeel::plant
