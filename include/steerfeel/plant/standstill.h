#pragma once
// Tyre-ground friction torque of the front axle about the kingpins at standstill and very low
// speed (thesis 3.3, eq. 3.4: tau = F_zf mu l sign(ddelta)), with the elastic twist of the
// contact patch in front of it: the patch sticks to the road while the tyre twists like a
// torsional spring, and slides once the spring torque reaches the friction limit F_zf mu l.
// A parked car's rack therefore feels a spring, then a constant friction torque, and springs
// back by limit / stiffness when released. While rolling, the twist relaxes over the rolling
// distance (time constant sigma / |v|) and the torque is faded out with speed, since eq. 3.4
// matters only when stationary or very slow (3.3). See docs/plant-vehicle.md.
//
// Sign: the returned torque is about the kingpin in the +z sense (ISO 8855): positive pushes
// the road wheels towards a positive (left) angle. Turning the wheels left from rest gives a
// negative torque.

#include <string>

#include "steerfeel/plant/lag_gain.h"

namespace steerfeel::plant {

struct StandstillParams {
  bool enabled = true;
  /// l of eq. 3.4 [m]. Assumption: 2/3 of the equivalent contact-patch radius, see the YAML.
  double lever_m = 0.07;
  /// Kingpin torque per rad of road-wheel twist, whole axle [Nm/rad]. Assumption: chosen so
  /// the patch slides at 0.5 rad pinion angle (thesis 4.1.1, fig. 6.17), see the YAML.
  double twist_stiffness_Nm_per_rad = 21000.0;
  /// Rolling distance over which the twist relaxes [m] (assumption: as the lateral sigma).
  double twist_relaxation_length_m = 0.5;
  /// The torque is weighted 1 at |v| <= fade_start and 0 at |v| >= fade_end (smoothstep).
  double fade_start_mps = 0.0;
  double fade_end_mps = 2.0;

  /// @throws std::invalid_argument naming `prefix`.field, its value and the rule broken.
  void Validate(const std::string& prefix = "StandstillParams") const;
};

struct StandstillOutput {
  double torque_Nm = 0.0;          // about the kingpin, + pushes left (already faded)
  double twist_rad = 0.0;          // road-wheel angle minus contact-patch angle
  double friction_limit_Nm = 0.0;  // F_zf mu l
  double weight = 1.0;             // speed fade, 1 = stationary
  bool sliding = false;            // the patch slid this step
  bool input_fault = false;        // non-finite input: state untouched, torque 0
};

/// Elasto-plastic (spring + Coulomb slider) contact-patch twist. Allocation-free, exact: the
/// stick/slide decision is made once per step from the spring torque.
class StandstillFriction {
 public:
  /// @throws std::invalid_argument if `params` fails Validate().
  explicit StandstillFriction(const StandstillParams& params);

  /// @param road_wheel_angle_rad  steer angle of the road wheels, + left
  /// @param speed_mps             vehicle speed (sign ignored)
  /// @param front_load_N          F_zf, front axle normal load
  /// @param mu                    tyre-ground friction coefficient
  StandstillOutput Step(double road_wheel_angle_rad, double speed_mps, double front_load_N,
                        double mu, double dt_s);

  /// Places the contact patch at `road_wheel_angle_rad` (no twist).
  void Reset(double road_wheel_angle_rad = 0.0) { patch_angle_rad_ = road_wheel_angle_rad; }
  double patch_angle_rad() const { return patch_angle_rad_; }
  const StandstillParams& params() const { return p_; }

 private:
  StandstillParams p_;
  double patch_angle_rad_ = 0.0;
  LagGain lag_gain_;
};

}  // namespace steerfeel::plant
