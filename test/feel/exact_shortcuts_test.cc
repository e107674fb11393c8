// The generator's shortcuts that must not change a single bit (README "Performance"): the
// caches reset() keeps, the transcendental calls skipped at a rate of exactly +-0, and the
// active-feature bits.
#include <bit>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "feel_test_util.h"
#include "steerfeel/feel/feel_model.h"

namespace steerfeel::feel {
namespace {

using testing::kKmh;
using testing::ParamsWith;

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void ExpectBitwiseEqual(const FeelOutput& a, const FeelOutput& b) {
  EXPECT_EQ(Bits(a.torque_Nm), Bits(b.torque_Nm));
  EXPECT_EQ(Bits(a.torque_request_Nm), Bits(b.torque_request_Nm));
  for (std::size_t i = 0; i < kFeatureCount; ++i) {
    EXPECT_EQ(Bits(a.contribution_Nm[i]), Bits(b.contribution_Nm[i])) << kFeatureNames[i];
  }
  EXPECT_EQ(a.active.bits(), b.active.bits());
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(Bits(a.stationary_centre_rad), Bits(b.stationary_centre_rad));
  EXPECT_EQ(Bits(a.x_slip_start_rad), Bits(b.x_slip_start_rad));
  EXPECT_EQ(Bits(a.end_position_rad), Bits(b.end_position_rad));
  EXPECT_EQ(Bits(a.rack_prediction_rad), Bits(b.rack_prediction_rad));
}

FeelInput In(double angle, double rate, double speed, double shift = 0.0) {
  FeelInput in;
  in.pinion_angle_rad = angle;
  in.pinion_rate_rads = rate;
  in.rack_pinion_angle_rad = angle;
  in.vehicle_speed_mps = speed;
  in.zero_torque_shift_rad = shift;
  return in;
}

TEST(FeelExact, AStepAfterResetIsBitwiseANewModelsFirstStep) {
  for (FeatureSet f : {FeatureSet::All(), FeatureSet::ThesisDefault()}) {
    const FeelParams p = ParamsWith(f);
    FeelModel used(p);
    for (int k = 0; k < 200; ++k) {  // fill the state and the caches (speed, dt)
      used.step(In(0.3 * std::sin(0.05 * k), 2.0 * std::cos(0.05 * k), (10 + k % 7) * kKmh,
                   0.1),
                k % 3 ? 1e-3 : 2e-3);
    }
    for (double speed : {0.0, 2.0 * kKmh, 16 * kKmh, 60 * kKmh}) {
      for (double angle : {-7.5, -0.2, 0.0, 0.4, 8.0}) {
        for (double rate : {0.0, -0.0, 0.7}) {
          const FeelInput in = In(angle, rate, speed, -0.3);
          used.reset();
          FeelModel fresh(p);
          ExpectBitwiseEqual(used.step(in, 1e-3), fresh.step(in, 1e-3));
          EXPECT_EQ(Bits(used.step(in, 1e-3).torque_Nm), Bits(fresh.step(in, 1e-3).torque_Nm));
        }
      }
    }
  }
}

// At a rate of +-0 the on-centre damping term wm * b * w and the friction term
// wm * amplitude * tanh(gradient * w) are zeros with the sign of w, whatever b is.
TEST(FeelExact, AtAZeroRateDampingAndFrictionAreZerosWithTheRatesSign) {
  const FeelParams p = ParamsWith({Feature::kOnCentreDamping, Feature::kFriction});
  for (double speed : {20 * kKmh, 60 * kKmh, 120 * kKmh}) {
    for (double angle : {-1.0, 0.0, 0.05, 3.0}) {
      for (double rate : {0.0, -0.0}) {
        const FeelOutput o = testing::EvalFresh(p, angle, rate, speed);
        EXPECT_EQ(Bits(o.contribution(Feature::kOnCentreDamping)), Bits(rate));
        EXPECT_EQ(Bits(o.contribution(Feature::kFriction)), Bits(rate));
      }
    }
  }
  // And a rate just off zero still goes through the Gaussian and the tanh.
  const FeelOutput o = testing::EvalFresh(p, 0.0, 1e-300, 60 * kKmh);
  EXPECT_GT(o.contribution(Feature::kOnCentreDamping), 0.0);
  EXPECT_GT(o.contribution(Feature::kFriction), 0.0);
}

TEST(FeelExact, ActiveBitsAreTheNonZeroContributions) {
  const FeelParams p = ParamsWith(FeatureSet::All());
  FeelModel m(p);
  // Modifiers are set by rule, not by a contribution.
  const FeatureSet modifiers{Feature::kDisplacement, Feature::kSpeedBlend,
                             Feature::kStationaryCapture, Feature::kObstacleRateModel};
  for (int k = 0; k < 2000; ++k) {
    const double t = 1e-3 * k;
    const FeelOutput o = m.step(In(9.0 * std::sin(2.0 * t), 18.0 * std::cos(2.0 * t),
                                   std::abs(20.0 * std::sin(0.7 * t))),
                                1e-3);
    for (std::size_t i = 0; i < kFeatureCount; ++i) {
      const auto f = static_cast<Feature>(i);
      if (modifiers.Has(f)) continue;
      EXPECT_EQ(o.active.Has(f), o.contribution_Nm[i] != 0.0) << kFeatureNames[i] << " k=" << k;
    }
  }
}

}  // namespace
}  // namespace steerfeel::feel
