#include "steerfeel/plant/tire.h"

#include <algorithm>
#include <cmath>
#include <numbers>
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

bool Finite(double x) { return std::isfinite(x); }

}  // namespace

void TireParams::Validate(const std::string& prefix) const {
  Require(Finite(stiffness_factor_B) && stiffness_factor_B > 0.0, prefix, "stiffness_factor_B",
          stiffness_factor_B, "must be > 0");
  Require(Finite(shape_factor_C) && shape_factor_C > 1.0 && shape_factor_C < 2.0, prefix,
          "shape_factor_C", shape_factor_C, "must be in (1, 2) so the force has a peak");
  Require(Finite(peak_factor_D) && peak_factor_D > 0.0, prefix, "peak_factor_D", peak_factor_D,
          "must be > 0");
  Require(Finite(curvature_factor_E) && curvature_factor_E <= 1.0, prefix, "curvature_factor_E",
          curvature_factor_E, "must be <= 1 (Magic Formula)");
  Require(Finite(pneumatic_trail_m) && pneumatic_trail_m >= 0.0, prefix, "pneumatic_trail_m",
          pneumatic_trail_m, "must be >= 0");
  Require(Finite(mechanical_trail_m), prefix, "mechanical_trail_m", mechanical_trail_m,
          "must be finite");
  Require(Finite(trail_zero_slip_ratio) && trail_zero_slip_ratio > 0.0, prefix,
          "trail_zero_slip_ratio", trail_zero_slip_ratio, "must be > 0");
  Require(Finite(relaxation_length_m) && relaxation_length_m >= 0.0, prefix,
          "relaxation_length_m", relaxation_length_m, "must be >= 0");
}

MagicFormulaTire::MagicFormulaTire(const TireParams& params) : p_(params) {
  p_.Validate();
  // The peak is where C atan(phi) = pi/2, i.e. phi(x) = (1-E) x + E atan(x) = tan(pi/(2C)).
  // phi is strictly increasing for E <= 1, so bisection on x converges to the unique root.
  const double target = std::tan(std::numbers::pi / (2.0 * p_.shape_factor_C));
  const double e = p_.curvature_factor_E;
  auto phi = [e](double x) { return (1.0 - e) * x + e * std::atan(x); };
  double lo = 0.0;
  double hi = 1.0;
  while (phi(hi) < target) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (phi(mid) < target ? lo : hi) = mid;
  }
  peak_x_ = 0.5 * (lo + hi);
}

double MagicFormulaTire::LateralForce(double alpha_rad, double fz_N, double mu) const {
  if (!Finite(alpha_rad) || !Finite(fz_N) || !Finite(mu) || mu <= 0.0 || fz_N <= 0.0) return 0.0;
  const double bx = p_.stiffness_factor_B * alpha_rad / mu;
  const double e = p_.curvature_factor_E;
  const double phi = bx - e * (bx - std::atan(bx));
  return mu * p_.peak_factor_D * fz_N * std::sin(p_.shape_factor_C * std::atan(phi));
}

double MagicFormulaTire::PeakSlip(double mu) const {
  if (!Finite(mu) || mu <= 0.0) return 0.0;
  return peak_x_ * mu / p_.stiffness_factor_B;
}

double MagicFormulaTire::PneumaticTrail(double alpha_rad, double mu) const {
  const double zero_at = p_.trail_zero_slip_ratio * PeakSlip(mu);
  if (!Finite(alpha_rad) || !(zero_at > 0.0)) return 0.0;
  const double f = 1.0 - std::abs(alpha_rad) / zero_at;
  return f > 0.0 ? p_.pneumatic_trail_m * f : 0.0;
}

double MagicFormulaTire::CorneringStiffness(double fz_N) const {
  if (!Finite(fz_N) || fz_N <= 0.0) return 0.0;
  return p_.stiffness_factor_B * p_.shape_factor_C * p_.peak_factor_D * fz_N;
}

MagicFormulaTire::Forces MagicFormulaTire::Evaluate(double alpha_rad, double fz_N,
                                                    double mu) const {
  Forces f;
  f.lateral_force_N = LateralForce(alpha_rad, fz_N, mu);
  f.pneumatic_trail_m = PneumaticTrail(alpha_rad, mu);
  f.aligning_torque_Nm = f.lateral_force_N * (f.pneumatic_trail_m + p_.mechanical_trail_m);
  return f;
}

SlipLag::SlipLag(double relaxation_length_m, double min_speed_mps)
    : sigma_m_(relaxation_length_m), min_speed_mps_(min_speed_mps) {
  Require(Finite(relaxation_length_m) && relaxation_length_m >= 0.0, "SlipLag",
          "relaxation_length_m", relaxation_length_m, "must be >= 0");
  Require(Finite(min_speed_mps) && min_speed_mps > 0.0, "SlipLag", "min_speed_mps",
          min_speed_mps, "must be > 0");
}

double SlipLag::TimeConstant(double speed_mps) const {
  return sigma_m_ / std::max(std::abs(speed_mps), min_speed_mps_);
}

double SlipLag::Step(double steady_slip_rad, double speed_mps, double dt_s) {
  if (!Finite(steady_slip_rad) || !Finite(speed_mps) || !Finite(dt_s) || dt_s < 0.0) {
    return slip_rad_;
  }
  slip_rad_ = FirstOrderLagStep(slip_rad_, steady_slip_rad, TimeConstant(speed_mps), dt_s, lag_gain_);
  return slip_rad_;
}

}  // namespace steerfeel::plant
