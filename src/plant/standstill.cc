#include "steerfeel/plant/standstill.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "steerfeel/plant/integrator.h"
#include "steerfeel/plant/rig_param_check.h"

namespace steerfeel::plant {
namespace {

// The plant's one parameter check (rig_param_check.h), with this struct's field prefix.
void Require(bool ok, const std::string& prefix, const char* field, double value,
             const char* rule) {
  plant::Require(ok, (prefix + "." + field).c_str(), value, rule);
}

// 1 at x <= 0, 0 at x >= 1, C1 in between.
double FadeOut(double x) {
  if (x <= 0.0) return 1.0;
  if (x >= 1.0) return 0.0;
  return 1.0 - x * x * (3.0 - 2.0 * x);
}

}  // namespace

void StandstillParams::Validate(const std::string& prefix) const {
  Require(std::isfinite(lever_m) && lever_m >= 0.0, prefix, "lever_m", lever_m, "must be >= 0");
  Require(std::isfinite(twist_stiffness_Nm_per_rad) && twist_stiffness_Nm_per_rad > 0.0, prefix,
          "twist_stiffness_Nm_per_rad", twist_stiffness_Nm_per_rad, "must be > 0");
  Require(std::isfinite(twist_relaxation_length_m) && twist_relaxation_length_m >= 0.0, prefix,
          "twist_relaxation_length_m", twist_relaxation_length_m, "must be >= 0");
  Require(std::isfinite(fade_start_mps) && fade_start_mps >= 0.0, prefix, "fade_start_mps",
          fade_start_mps, "must be >= 0");
  Require(std::isfinite(fade_end_mps) && fade_end_mps > fade_start_mps, prefix, "fade_end_mps",
          fade_end_mps, "must be > fade_start_mps");
}

StandstillFriction::StandstillFriction(const StandstillParams& params) : p_(params) {
  p_.Validate();
}

StandstillOutput StandstillFriction::Step(double road_wheel_angle_rad, double speed_mps,
                                          double front_load_N, double mu, double dt_s) {
  StandstillOutput out;
  if (!std::isfinite(road_wheel_angle_rad) || !std::isfinite(speed_mps) ||
      !std::isfinite(front_load_N) || !std::isfinite(mu) || !std::isfinite(dt_s) || dt_s < 0.0) {
    out.input_fault = true;
    out.weight = 0.0;
    return out;
  }
  if (!p_.enabled) {
    patch_angle_rad_ = road_wheel_angle_rad;
    out.weight = 0.0;
    return out;
  }
  const double v = std::abs(speed_mps);
  // Rolling lays down fresh, untwisted tread: the patch follows the wheel over sigma of travel.
  if (v > 0.0 && p_.twist_relaxation_length_m > 0.0) {
    patch_angle_rad_ = FirstOrderLagStep(patch_angle_rad_, road_wheel_angle_rad,
                                         p_.twist_relaxation_length_m / v, dt_s, lag_gain_);
  } else if (v > 0.0) {
    patch_angle_rad_ = road_wheel_angle_rad;
  }
  const double k = p_.twist_stiffness_Nm_per_rad;
  const double limit = std::max(0.0, front_load_N) * std::max(0.0, mu) * p_.lever_m;  // eq. 3.4
  double twist = road_wheel_angle_rad - patch_angle_rad_;
  if (k * std::abs(twist) > limit) {
    // Slide: the patch moves just enough that the spring torque equals the friction limit.
    twist = std::copysign(limit / k, twist);
    patch_angle_rad_ = road_wheel_angle_rad - twist;
    out.sliding = true;
  }
  out.weight = FadeOut((v - p_.fade_start_mps) / (p_.fade_end_mps - p_.fade_start_mps));
  out.twist_rad = twist;
  out.friction_limit_Nm = limit;
  out.torque_Nm = -k * twist * out.weight;
  return out;
}

}  // namespace steerfeel::plant
