#include "steerfeel/plant/ode_vehicle.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "steerfeel/plant/rig_param_check.h"

namespace steerfeel::plant {
namespace {

void Require(bool ok, const char* field, double value, const char* rule) {
  plant::Require(ok, (std::string("OdeVehicleParams.") + field).c_str(), value, rule);
}

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }
bool NonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// ODE is initialised once for all instances and closed with the last one.
std::mutex g_ode_mutex;
int g_ode_users = 0;

void AcquireOde() {
  std::lock_guard<std::mutex> lock(g_ode_mutex);
  if (g_ode_users == 0) {
    if (dInitODE2(0) == 0) throw std::runtime_error("ODE: dInitODE2 failed");
    if (dCheckConfiguration("ODE_double_precision") != 1) {
      const std::string config = dGetConfiguration();
      dCloseODE();
      throw std::runtime_error(
          "ODE: the library is not built in double precision (dGetConfiguration: '" + config +
          "'); the full vehicle needs ODE_double_precision");
    }
  }
  ++g_ode_users;
}

void ReleaseOde() {
  std::lock_guard<std::mutex> lock(g_ode_mutex);
  if (--g_ode_users == 0) dCloseODE();
}

double WrapPi(double x) { return std::remainder(x, 2.0 * std::numbers::pi); }

constexpr int kFL = 0, kFR = 1, kRL = 2, kRR = 3;

}  // namespace

void OdeVehicleParams::Validate() const {
  Require(Positive(mass_kg), "mass_kg", mass_kg, "must be > 0");
  Require(Positive(roll_inertia_kgm2), "roll_inertia_kgm2", roll_inertia_kgm2, "must be > 0");
  Require(Positive(pitch_inertia_kgm2), "pitch_inertia_kgm2", pitch_inertia_kgm2, "must be > 0");
  Require(Positive(yaw_inertia_kgm2), "yaw_inertia_kgm2", yaw_inertia_kgm2, "must be > 0");
  // A rigid body's principal moments obey the triangle inequality.
  Require(yaw_inertia_kgm2 <= roll_inertia_kgm2 + pitch_inertia_kgm2, "yaw_inertia_kgm2",
          yaw_inertia_kgm2, "must be <= roll + pitch inertia (a rigid body's moments)");
  Require(Positive(wheelbase_m), "wheelbase_m", wheelbase_m, "must be > 0");
  Require(Positive(cg_to_front_axle_m), "cg_to_front_axle_m", cg_to_front_axle_m,
          "must be > 0 (CG between the axles)");
  Require(Positive(cg_to_rear_axle_m), "cg_to_rear_axle_m", cg_to_rear_axle_m,
          "must be > 0 (CG between the axles)");
  Require(std::abs(cg_to_front_axle_m + cg_to_rear_axle_m - wheelbase_m) <= 1e-3,
          "cg_to_front_axle_m + cg_to_rear_axle_m", cg_to_front_axle_m + cg_to_rear_axle_m,
          "must equal wheelbase_m (within 1 mm)");
  Require(Positive(cg_height_m), "cg_height_m", cg_height_m, "must be > 0");
  Require(Positive(front_track_m) && front_track_m < wheelbase_m, "front_track_m", front_track_m,
          "must be in (0, wheelbase_m)");
  Require(Positive(rear_track_m) && rear_track_m < wheelbase_m, "rear_track_m", rear_track_m,
          "must be in (0, wheelbase_m)");
  Require(Positive(gravity_mps2), "gravity_mps2", gravity_mps2, "must be > 0");
  Require(NonNegative(friction_coefficient) && friction_coefficient <= 2.0,
          "friction_coefficient", friction_coefficient, "must be in [0, 2]");
  Require(Positive(steering_gear_ratio), "steering_gear_ratio", steering_gear_ratio,
          "must be > 0");
  Require(Positive(steering_gear_efficiency) && steering_gear_efficiency <= 1.0,
          "steering_gear_efficiency", steering_gear_efficiency, "must be in (0, 1]");
  Require(Positive(max_road_wheel_angle_rad) && max_road_wheel_angle_rad <= 1.2,
          "max_road_wheel_angle_rad", max_road_wheel_angle_rad,
          "must be in (0, 1.2] (the Ackermann inner wheel stays below pi/2)");
  Require(NonNegative(ackermann_factor) && ackermann_factor <= 1.0, "ackermann_factor",
          ackermann_factor, "must be in [0, 1]");
  Require(Positive(front_spring_N_per_m), "front_spring_N_per_m", front_spring_N_per_m,
          "must be > 0");
  Require(Positive(rear_spring_N_per_m), "rear_spring_N_per_m", rear_spring_N_per_m,
          "must be > 0");
  Require(NonNegative(front_damper_Ns_per_m), "front_damper_Ns_per_m", front_damper_Ns_per_m,
          "must be >= 0");
  Require(NonNegative(rear_damper_Ns_per_m), "rear_damper_Ns_per_m", rear_damper_Ns_per_m,
          "must be >= 0");
  Require(NonNegative(front_anti_roll_N_per_m), "front_anti_roll_N_per_m",
          front_anti_roll_N_per_m, "must be >= 0");
  Require(NonNegative(rear_anti_roll_N_per_m), "rear_anti_roll_N_per_m", rear_anti_roll_N_per_m,
          "must be >= 0");
  Require(NonNegative(speed_gain_per_s), "speed_gain_per_s", speed_gain_per_s, "must be >= 0");
  Require(NonNegative(speed_integral_gain_per_s2), "speed_integral_gain_per_s2",
          speed_integral_gain_per_s2, "must be >= 0");
  Require(NonNegative(low_speed_damping_time_s), "low_speed_damping_time_s",
          low_speed_damping_time_s, "must be >= 0");
  Require(Positive(low_speed_damping_end_mps), "low_speed_damping_end_mps",
          low_speed_damping_end_mps, "must be > 0");
  Require(Positive(max_transient_slip_rad) && max_transient_slip_rad <= 1.5,
          "max_transient_slip_rad", max_transient_slip_rad, "must be in (0, 1.5]");
  Require(Positive(substep_s) && substep_s <= 2e-3, "substep_s", substep_s,
          "must be in (0, 2e-3] s (the suspension and tyre-spring modes need it)");
  front_tire.Validate("OdeVehicleParams.front_tire");
  rear_tire.Validate("OdeVehicleParams.rear_tire");
  Require(Positive(front_tire.relaxation_length_m), "front_tire.relaxation_length_m",
          front_tire.relaxation_length_m, "must be > 0 (the transient slip is a tyre deflection)");
  Require(Positive(rear_tire.relaxation_length_m), "rear_tire.relaxation_length_m",
          rear_tire.relaxation_length_m, "must be > 0 (the transient slip is a tyre deflection)");
  standstill.Validate("OdeVehicleParams.standstill");
}

void RoadPatch::Validate(const std::string& where) const {
  const std::string w = where + ".";
  const auto finite = [&](double v, const char* field) {
    plant::Require(std::isfinite(v), (w + field).c_str(), v, "must be finite");
  };
  finite(x_min_m, "x_min_m");
  finite(x_max_m, "x_max_m");
  finite(y_min_m, "y_min_m");
  finite(y_max_m, "y_max_m");
  plant::Require(x_min_m < x_max_m, (w + "x_max_m").c_str(), x_max_m, "must be > x_min_m");
  plant::Require(y_min_m < y_max_m, (w + "y_max_m").c_str(), y_max_m, "must be > y_min_m");
  plant::Require(NonNegative(friction_coefficient) && friction_coefficient <= 2.0,
                 (w + "friction_coefficient").c_str(), friction_coefficient,
                 "must be in [0, 2] (as road.friction_coefficient)");
}

double FrictionCoefficientAt(const std::vector<RoadPatch>& patches, double road_mu, double x_m,
                             double y_m) {
  // The later patch wins: search from the back.
  for (auto it = patches.rbegin(); it != patches.rend(); ++it) {
    if (it->Contains(x_m, y_m)) return it->friction_coefficient;
  }
  return road_mu;
}

struct OdeFullVehicleModel::Ode {
  dWorldID world = nullptr;
  dBodyID body = nullptr;
  // Each world gets its own (self-threaded) step threading implementation: ODE's built-in
  // default is one shared object, which models stepped from several threads (steerfeel-sim
  // --jobs) would race on.
  dThreadingImplementationID threading = nullptr;
};

namespace {
const OdeVehicleParams& Validated(const OdeVehicleParams& p) {
  p.Validate();
  return p;
}

std::vector<RoadPatch> ValidatedPatches(std::vector<RoadPatch> patches) {
  for (std::size_t i = 0; i < patches.size(); ++i) {
    patches[i].Validate("road_patches[" + std::to_string(i) + "]");
  }
  return patches;
}

// Corner attachment points in the body frame, at the CG's height (x forward, y left).
struct CornerGeometry {
  double x, y;
};
std::array<CornerGeometry, 4> Geometry(const OdeVehicleParams& p) {
  return {{{p.cg_to_front_axle_m, 0.5 * p.front_track_m},
           {p.cg_to_front_axle_m, -0.5 * p.front_track_m},
           {-p.cg_to_rear_axle_m, 0.5 * p.rear_track_m},
           {-p.cg_to_rear_axle_m, -0.5 * p.rear_track_m}}};
}

double StaticCornerLoad(const OdeVehicleParams& p, int i) {
  const double w = p.mass_kg * p.gravity_mps2;
  return i < 2 ? 0.5 * w * p.cg_to_rear_axle_m / p.wheelbase_m
               : 0.5 * w * p.cg_to_front_axle_m / p.wheelbase_m;
}

double Spring(const OdeVehicleParams& p, int i) {
  return i < 2 ? p.front_spring_N_per_m : p.rear_spring_N_per_m;
}
}  // namespace

OdeFullVehicleModel::OdeFullVehicleModel(const OdeVehicleParams& params,
                                         std::vector<RoadPatch> road_patches)
    : p_(Validated(params)),
      patches_(ValidatedPatches(std::move(road_patches))),
      front_(p_.front_tire),
      rear_(p_.rear_tire),
      standstill_(p_.standstill) {
  AcquireOde();
  // ODE's per-thread data for the constructing thread (idempotent).
  dAllocateODEDataForThread(dAllocateMaskAll);
  ode_ = new Ode;
  ode_->world = dWorldCreate();
  ode_->threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(
      ode_->world, dThreadingImplementationGetFunctions(ode_->threading), ode_->threading);
  dWorldSetGravity(ode_->world, 0.0, 0.0, -p_.gravity_mps2);
  dWorldSetAutoDisableFlag(ode_->world, 0);
  ode_->body = dBodyCreate(ode_->world);
  dMass m;
  dMassSetZero(&m);
  dMassSetParameters(&m, p_.mass_kg, 0.0, 0.0, 0.0, p_.roll_inertia_kgm2, p_.pitch_inertia_kgm2,
                     p_.yaw_inertia_kgm2, 0.0, 0.0, 0.0);
  dBodySetMass(ode_->body, &m);
  for (int i = 0; i < 4; ++i) {
    // Free length such that the body rests level with its CG at cg_height_m.
    free_length_m_[i] = p_.cg_height_m + StaticCornerLoad(p_, i) / Spring(p_, i);
  }
  // One warm-up step so ODE reserves its step memory here, not in the first Step().
  Reset(0.0, 0.0);
  Substep(0.0, 0.0, 0.0, true, 1.0, p_.substep_s);
  Reset(0.0, 0.0);
}

OdeFullVehicleModel::~OdeFullVehicleModel() {
  if (ode_) {
    dBodyDestroy(ode_->body);
    dWorldSetStepThreadingImplementation(ode_->world, nullptr, nullptr);
    dWorldDestroy(ode_->world);
    dThreadingFreeImplementation(ode_->threading);
    delete ode_;
    ReleaseOde();
  }
}

void OdeFullVehicleModel::Reset(double road_wheel_angle_rad, double speed_mps) {
  const double u = std::isfinite(speed_mps) ? speed_mps : 0.0;
  const double delta = std::isfinite(road_wheel_angle_rad) ? road_wheel_angle_rad : 0.0;
  dBodySetPosition(ode_->body, 0.0, 0.0, p_.cg_height_m);
  dMatrix3 identity;
  dRSetIdentity(identity);
  dBodySetRotation(ode_->body, identity);
  dBodySetLinearVel(ode_->body, u, 0.0, 0.0);
  dBodySetAngularVel(ode_->body, 0.0, 0.0, 0.0);
  dBodySetForce(ode_->body, 0.0, 0.0, 0.0);
  dBodySetTorque(ode_->body, 0.0, 0.0, 0.0);
  speed_integral_m_ = 0.0;
  last_speed_cmd_mps_ = u;
  heading_rad_ = 0.0;
  last_yaw_rad_ = 0.0;
  mean_delta_rad_ = delta;
  for (int i = 0; i < 4; ++i) {
    corners_[i] = Corner{};
    corners_[i].normal_load_N = StaticCornerLoad(p_, i);
    corners_[i].compression_m = free_length_m_[i] - p_.cg_height_m;
  }
  const auto g = Geometry(p_);
  for (int i = 0; i < 4; ++i) {
    corners_[i].friction_coefficient =
        FrictionCoefficientAt(patches_, p_.friction_coefficient, g[i].x, g[i].y);
  }
  standstill_.Reset(delta);
  out_ = VehicleOutput{};
  out_.speed_mps = u;
  out_.road_wheel_angle_rad = delta;
  out_.front_axle_load_N = corners_[kFL].normal_load_N + corners_[kFR].normal_load_N;
  out_.front_pneumatic_trail_m = p_.front_tire.pneumatic_trail_m;
  out_.kinematic_weight = 0.0;
}

void OdeFullVehicleModel::SetChassisHeightForTest(double height_m) {
  dBodySetPosition(ode_->body, 0.0, 0.0, height_m);
}

OdeFullVehicleModel::BodyState OdeFullVehicleModel::body_state() const {
  BodyState s;
  const dReal* pos = dBodyGetPosition(ode_->body);
  const dReal* vel = dBodyGetLinearVel(ode_->body);
  const dReal* w = dBodyGetAngularVel(ode_->body);
  const dReal* R = dBodyGetRotation(ode_->body);
  for (int k = 0; k < 3; ++k) {
    s.position_m[k] = pos[k];
    s.velocity_mps[k] = vel[k];
    s.angular_velocity_rads[k] = w[k];
    for (int j = 0; j < 3; ++j) s.rotation[3 * k + j] = R[4 * k + j];
  }
  return s;
}

double OdeFullVehicleModel::MechanicalEnergy_J() const {
  const BodyState s = body_state();
  const double m = p_.mass_kg;
  const auto& v = s.velocity_mps;
  double e = 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  // Rotational: omega in the body frame, w_b = R^T w.
  const auto& R = s.rotation;
  const auto& w = s.angular_velocity_rads;
  double wb[3];
  for (int j = 0; j < 3; ++j) wb[j] = R[j] * w[0] + R[3 + j] * w[1] + R[6 + j] * w[2];
  e += 0.5 * (p_.roll_inertia_kgm2 * wb[0] * wb[0] + p_.pitch_inertia_kgm2 * wb[1] * wb[1] +
              p_.yaw_inertia_kgm2 * wb[2] * wb[2]);
  e += m * p_.gravity_mps2 * s.position_m[2];
  const auto g = Geometry(p_);
  double comp[4];
  for (int i = 0; i < 4; ++i) {
    dVector3 q;
    dBodyGetRelPointPos(ode_->body, g[i].x, g[i].y, 0.0, q);
    comp[i] = free_length_m_[i] - q[2];
    if (comp[i] > 0.0) e += 0.5 * Spring(p_, i) * comp[i] * comp[i];
  }
  const double df = comp[kFL] - comp[kFR];
  const double dr = comp[kRL] - comp[kRR];
  e += 0.5 * p_.front_anti_roll_N_per_m * df * df + 0.5 * p_.rear_anti_roll_N_per_m * dr * dr;
  return e;
}

void OdeFullVehicleModel::Substep(double pinion_angle_rad, double speed_cmd_mps,
                                  double accel_cmd_mps2, bool hold, double friction_scale,
                                  double h) {
  dBodyID body = ode_->body;
  const double m = p_.mass_kg;
  const dReal* R = dBodyGetRotation(body);
  // Heading from the body x axis projected on the ground.
  const double yaw = std::atan2(R[4], R[0]);
  const double cpsi = std::cos(yaw);
  const double spsi = std::sin(yaw);

  // Road-wheel angles: the mean from the pinion, the two fronts from Ackermann's condition
  // cot(d_outer) - cot(d_inner) = track / L (scaled by ackermann_factor).
  const double delta = std::clamp(pinion_angle_rad / p_.steering_gear_ratio,
                                  -p_.max_road_wheel_angle_rad, p_.max_road_wheel_angle_rad);
  mean_delta_rad_ = delta;
  const double L = p_.wheelbase_m;
  const double t = std::tan(delta);
  const double half = 0.5 * p_.ackermann_factor * p_.front_track_m * t;
  corners_[kFL].road_wheel_angle_rad = std::atan(L * t / (L - half));
  corners_[kFR].road_wheel_angle_rad = std::atan(L * t / (L + half));
  corners_[kRL].road_wheel_angle_rad = 0.0;
  corners_[kRR].road_wheel_angle_rad = 0.0;

  // Suspension: spring + damper per corner, anti-roll bar per axle; vertical forces.
  const auto g = Geometry(p_);
  dVector3 att[4];
  double spring_force[4];
  for (int i = 0; i < 4; ++i) {
    dVector3 vel;
    dBodyGetRelPointPos(body, g[i].x, g[i].y, 0.0, att[i]);
    dBodyGetRelPointVel(body, g[i].x, g[i].y, 0.0, vel);
    const double comp = free_length_m_[i] - att[i][2];
    const double damper = i < 2 ? p_.front_damper_Ns_per_m : p_.rear_damper_Ns_per_m;
    corners_[i].compression_m = comp;
    spring_force[i] = comp > 0.0 ? Spring(p_, i) * comp - damper * vel[2] : 0.0;
  }
  const double arb_f =
      p_.front_anti_roll_N_per_m * (corners_[kFL].compression_m - corners_[kFR].compression_m);
  const double arb_r =
      p_.rear_anti_roll_N_per_m * (corners_[kRL].compression_m - corners_[kRR].compression_m);
  spring_force[kFL] += arb_f;
  spring_force[kFR] -= arb_f;
  spring_force[kRL] += arb_r;
  spring_force[kRR] -= arb_r;
  // The road's mu at each contact patch (under the corner): the road's or a patch's.
  double mu_max = 0.0;
  for (int i = 0; i < 4; ++i) {
    corners_[i].friction_coefficient =
        FrictionCoefficientAt(patches_, p_.friction_coefficient, att[i][0], att[i][1]) *
        friction_scale;
    mu_max = std::max(mu_max, corners_[i].friction_coefficient);
  }
  double fz_sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    corners_[i].normal_load_N = std::max(0.0, spring_force[i]);
    fz_sum += corners_[i].normal_load_N;
    dBodyAddForceAtPos(body, 0.0, 0.0, corners_[i].normal_load_N, att[i][0], att[i][1],
                       att[i][2]);
  }

  // Speed controller (an idealised drive/brake actuator): the total longitudinal force,
  // shared by the corners in proportion to their normal loads: the commanded acceleration (the
  // command's slope over the Step) as feedforward plus PI on the speed error. Commanded to
  // stand still (`hold`), it is a brake: it opposes the motion and never drives the car
  // backwards.
  const dReal* v = dBodyGetLinearVel(body);
  const double u = v[0] * cpsi + v[1] * spsi;
  const double err = speed_cmd_mps - u;
  double fx_total = 0.0;
  if (hold) {
    speed_integral_m_ = 0.0;
    fx_total = -m * p_.speed_gain_per_s * u;
  } else {
    speed_integral_m_ += err * h;
    // Anti-windup: the integral's force stays within what the road can give (mu g m; on a
    // road with patches, the largest mu under the four tyres).
    const double i_max =
        p_.speed_integral_gain_per_s2 > 0.0
            ? std::max(mu_max, 0.05) * p_.gravity_mps2 / p_.speed_integral_gain_per_s2
            : 0.0;
    speed_integral_m_ = std::clamp(speed_integral_m_, -i_max, i_max);
    fx_total = m * (accel_cmd_mps2 + p_.speed_gain_per_s * err +
                    p_.speed_integral_gain_per_s2 * speed_integral_m_);
  }

  for (int i = 0; i < 4; ++i) {
    Corner& c = corners_[i];
    const MagicFormulaTire& tyre = i < 2 ? front_ : rear_;
    const TireParams& tp = tyre.params();
    const double sigma = tp.relaxation_length_m;
    // Contact patch: on the ground under the corner.
    const double px = att[i][0];
    const double py = att[i][1];
    dVector3 pv;
    dBodyGetPointVel(body, px, py, 0.0, pv);
    const double psi_w = yaw + c.road_wheel_angle_rad;
    const double cw = std::cos(psi_w);
    const double sw = std::sin(psi_w);
    const double vx = pv[0] * cw + pv[1] * sw;
    const double vy = -pv[0] * sw + pv[1] * cw;
    const double avx = std::abs(vx);
    // Transient slip as the tyre's lateral deflection over sigma (Pacejka 2012, ch. 7):
    // sigma d(alpha')/dt + |v_x| alpha' = -v_sy, integrated exactly for the held v_sy.
    const double x = avx * h / sigma;
    const double decay = std::exp(-x);
    const double phi = x > 1e-12 ? -std::expm1(-x) / x : 1.0;
    c.transient_slip_rad = std::clamp(c.transient_slip_rad * decay - vy * h / sigma * phi,
                                      -p_.max_transient_slip_rad, p_.max_transient_slip_rad);
    double alpha = c.transient_slip_rad;
    if (avx < p_.low_speed_damping_end_mps) {
      const double w =
          0.5 * (1.0 + std::cos(std::numbers::pi * avx / p_.low_speed_damping_end_mps));
      alpha -= w * p_.low_speed_damping_time_s * vy / sigma;
    }
    const double fz = c.normal_load_N;
    const double mu = c.friction_coefficient;
    double fy = 0.0;
    double fx = 0.0;
    if (tyre_forces_enabled_ && fz > 0.0) {
      fy = tyre.LateralForce(alpha, fz, mu);
      // Friction ellipse (a circle: one peak factor both ways), lateral force first: the
      // drive/brake force gets what grip is left.
      const double f_max = mu * tp.peak_factor_D * fz;
      const double fx_room = f_max > 0.0 ? f_max * std::sqrt(std::max(0.0, 1.0 - (fy / f_max) *
                                                                                 (fy / f_max)))
                                         : 0.0;
      fx = fz_sum > 0.0 ? std::clamp(fx_total * fz / fz_sum, -fx_room, fx_room) : 0.0;
    }
    c.lateral_force_N = fy;
    c.longitudinal_force_N = fx;
    dBodyAddForceAtPos(body, fx * cw - fy * sw, fx * sw + fy * cw, 0.0, px, py, 0.0);
  }
  dWorldStep(ode_->world, h);
}

const VehicleOutput& OdeFullVehicleModel::Step(const VehicleInput& in, double dt_s) {
  if (RejectNonFiniteInput(in, dt_s, out_)) return out_;
  const double friction_scale = std::max(0.0, in.friction_scale);
  std::uint32_t status = kVehicleOk;
  if (dt_s > 0.0) {
    // A whole number of sub-steps of at most substep_s (1e-9 absorbs dt's rounding).
    double n_real = std::ceil(dt_s / p_.substep_s - 1e-9);
    constexpr double kMaxSubsteps = 10000.0;
    if (n_real > kMaxSubsteps) {
      n_real = kMaxSubsteps;
      status |= kVehicleSubstepLimit;
    }
    const int n = std::max(1, static_cast<int>(n_real));
    const double h = dt_s / n;
    // The command ramps from the last Step's to this one over dt: the feedforward is its slope
    // and each sub-step tracks the ramp's value at its start (the car, accelerated by the
    // feedforward, is there), so a speed ramp is followed without a lag.
    const double from = last_speed_cmd_mps_;
    const double accel = (in.speed_mps - from) / dt_s;
    last_speed_cmd_mps_ = in.speed_mps;
    const bool hold = in.speed_mps == 0.0 && accel == 0.0;
    for (int k = 0; k < n; ++k) {
      Substep(in.pinion_angle_rad, from + accel * (k * h), accel, hold, friction_scale, h);
    }
  }
  FillOutput(dt_s, status);
  return out_;
}

void OdeFullVehicleModel::FillOutput(double dt_s, std::uint32_t status) {
  const BodyState s = body_state();
  const auto& R = s.rotation;
  const double yaw = std::atan2(R[3], R[0]);
  heading_rad_ += WrapPi(yaw - last_yaw_rad_);
  last_yaw_rad_ = yaw;
  const double cpsi = std::cos(yaw);
  const double spsi = std::sin(yaw);
  const auto& v = s.velocity_mps;
  const double u = v[0] * cpsi + v[1] * spsi;
  const double vy = -v[0] * spsi + v[1] * cpsi;

  VehicleOutput o;
  o.status = status;
  o.speed_mps = u;
  o.yaw_rate_rads = s.angular_velocity_rads[2];
  o.sideslip_rad = (u != 0.0 || vy != 0.0) ? std::atan2(vy, std::abs(u)) : 0.0;
  o.x_m = s.position_m[0];
  o.y_m = s.position_m[1];
  o.heading_rad = heading_rad_;
  o.road_wheel_angle_rad = mean_delta_rad_;
  o.kinematic_weight = 0.0;
  // Lateral acceleration of the CG in the heading frame, from the horizontal tyre forces of
  // the last sub-step (gravity and the vertical suspension forces have no horizontal part).
  double fy_heading = 0.0;
  double aligning = 0.0;
  double trail_sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Corner& c = corners_[i];
    const double d = c.road_wheel_angle_rad;
    fy_heading += c.longitudinal_force_N * std::sin(d) + c.lateral_force_N * std::cos(d);
    if (i < 2) {
      const double tp = tyre_forces_enabled_
                            ? front_.PneumaticTrail(c.transient_slip_rad, c.friction_coefficient)
                            : 0.0;
      trail_sum += tp;
      aligning += c.lateral_force_N * (tp + p_.front_tire.mechanical_trail_m);  // eq. 3.2
    }
  }
  o.lat_accel_mps2 = fy_heading / p_.mass_kg;
  o.slip_front_rad = 0.5 * (corners_[kFL].transient_slip_rad + corners_[kFR].transient_slip_rad);
  o.slip_rear_rad = 0.5 * (corners_[kRL].transient_slip_rad + corners_[kRR].transient_slip_rad);
  o.front_lateral_force_N = corners_[kFL].lateral_force_N + corners_[kFR].lateral_force_N;
  o.rear_lateral_force_N = corners_[kRL].lateral_force_N + corners_[kRR].lateral_force_N;
  o.front_axle_load_N = corners_[kFL].normal_load_N + corners_[kFR].normal_load_N;
  o.front_pneumatic_trail_m = 0.5 * trail_sum;
  o.aligning_torque_Nm = aligning;
  // Standstill friction: the front axle's mu, the mean of its two contact patches'.
  const double mu_front =
      0.5 * (corners_[kFL].friction_coefficient + corners_[kFR].friction_coefficient);
  const StandstillOutput ss =
      standstill_.Step(mean_delta_rad_, u, o.front_axle_load_N, mu_front, dt_s);
  o.standstill_torque_Nm = ss.torque_Nm;
  o.kingpin_moment_Nm = -aligning + ss.torque_Nm;
  o.rack_load_Nm = o.kingpin_moment_Nm * p_.steering_gear_efficiency / p_.steering_gear_ratio;
  out_ = o;
}

}  // namespace steerfeel::plant
