// The plant's caches that must not change a single bit (README "Performance"): LagGain against
// FirstOrderLagStep, the rig's cogging torque kept between steps, and the track's segment
// hints.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "steerfeel/plant/cogging.h"
#include "steerfeel/plant/integrator.h"
#include "steerfeel/plant/rig.h"
#include "steerfeel/plant/track.h"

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

TEST(PlantExact, TrackSegmentHintsChangeNoResult) {
  std::vector<Eigen::Vector2d> open_pts;
  for (int i = 0; i < 40; ++i) open_pts.emplace_back(0.7 * i, std::sin(0.3 * i));
  const Track tracks[] = {MakeLongTrack(), MakeShortTrack(), Track(open_pts, false)};
  for (const Track& tr : tracks) {
    const std::size_t n = tr.num_points();
    const std::size_t hints[] = {Track::kNoSegmentHint, 0, 1, n / 2, n - 2, n - 1, n, n + 5};
    for (int k = 0; k < 400; ++k) {
      const double s = tr.length_m() * (1.3 * std::sin(0.37 * k) - 0.1);  // also < 0, > length
      const Eigen::Vector2d p = tr.point_at(s) + Eigen::Vector2d(0.4 * std::cos(k), 0.0);
      const Eigen::Vector2d a = tr.point_at(s);
      const Track::ClosestPoint c = tr.closest_near(p, s, 5.0);
      for (std::size_t h : hints) {
        for (std::size_t hint : {h, std::min(c.segment + h % 7, n + 3), c.segment - h % 3}) {
          const Eigen::Vector2d b = tr.point_at(s, hint);
          ASSERT_EQ(Bits(a.x()), Bits(b.x()));
          ASSERT_EQ(Bits(a.y()), Bits(b.y()));
          const Track::ClosestPoint d = tr.closest_near(p, s, 5.0, hint);
          ASSERT_EQ(Bits(c.s_m), Bits(d.s_m));
          ASSERT_EQ(Bits(c.distance_m), Bits(d.distance_m));
          ASSERT_EQ(Bits(c.lateral_offset_m), Bits(d.lateral_offset_m));
          ASSERT_EQ(Bits(c.point_m.x()), Bits(d.point_m.x()));
          ASSERT_EQ(Bits(c.point_m.y()), Bits(d.point_m.y()));
          ASSERT_EQ(c.segment, d.segment);
        }
      }
    }
  }
}

}  // namespace
}  // namespace steerfeel::plant
