#include "steerfeel/sim/physics_checks.h"

#include <cmath>
#include <sstream>
#include <string>

#include "steerfeel/config/yaml_util.h"
#include "steerfeel/plant/driver.h"

namespace steerfeel::sim {
namespace {

using config::MapReader;

std::string Text(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

YAML::Node ChildOf(const YAML::Node& n, const std::string& key) {
  if (!n.IsDefined() || !n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (const auto& kv : n) {
    if (kv.first.Scalar() == key) return kv.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

// The step dt_s against one model's limit.
void CheckStep(const MapReader& top, const YAML::Node& root, double dt, const plant::StepLimit& l,
               const std::string& model) {
  if (dt <= l.max_dt_s) return;
  top.Fail("dt_s", ChildOf(root, "dt_s"),
           "beyond the accurate range of " + model + ": " + l.rule + " needs dt_s <= " +
               Text(l.max_dt_s) + " s with its " + l.fields +
               " (model parameters; a larger step makes the discrete update overshoot or "
               "limit-cycle): lower dt_s or the gains");
}

void CheckTimeStep(const Scenario& sc, const YAML::Node& root) {
  const MapReader top(root, sc.file, "");
  const double dt = sc.dt_s;
  const plant::StepLimit rig = sc.rig.MaxStep();
  CheckStep(top, root, dt, rig, rig.model);
  // Driver arms act on the wheel: their gains against the rig's wheel inertia.
  const YAML::Node d = ChildOf(root, "driver");
  if (!d.IsDefined() || !d.IsSequence()) return;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const YAML::Node ph = d[i];
    const std::string type = ChildOf(ph, "type").IsScalar() ? ChildOf(ph, "type").Scalar() : "";
    if (type != "ramp" && type != "weave" && type != "hold" && type != "path_following") continue;
    plant::HandArmParams arm;  // the defaults unless the phase sets its arm
    const YAML::Node a = ChildOf(ph, "arm");
    if (ChildOf(a, "kp_Nm_per_rad").IsScalar()) arm.kp_Nm_per_rad = ChildOf(a, "kp_Nm_per_rad").as<double>();
    if (ChildOf(a, "kd_Nms_per_rad").IsScalar()) arm.kd_Nms_per_rad = ChildOf(a, "kd_Nms_per_rad").as<double>();
    const plant::StepLimit l =
        arm.MaxStep(sc.rig.WheelInertia_kgm2(), sc.rig.column.damping_Nms_per_rad);
    CheckStep(top, root, dt, l, "driver[" + std::to_string(i) + "] (" + type + ") arm");
  }
}

void CheckSpeeds(const Scenario& sc, const YAML::Node& root) {
  const YAML::Node v = ChildOf(root, "vehicle");
  if (!v.IsMap()) return;  // no vehicle block: speed 0
  const MapReader vr(v, sc.file, "vehicle");
  for (const char* key : {"speed_kmh", "speed_kmh_profile", "speed_mps", "speed_mps_profile"}) {
    const YAML::Node n = ChildOf(v, key);
    if (!n.IsDefined()) continue;
    const bool kmh = std::string(key).find("kmh") != std::string::npos;
    for (std::size_t i = 0; i < sc.speed_mps.knots().size(); ++i) {
      const double mps = sc.speed_mps.knots()[i].second;
      const double k = mps * 3.6;
      if (k >= kMinSpeedKmh && k <= kMaxSpeedKmh) continue;
      const YAML::Node at = n.IsSequence() && i < n.size() ? n[i] : n;
      vr.Fail(key, at,
              "speed " + Text(kmh ? k : mps) + (kmh ? " km/h" : " m/s (" + Text(k) + " km/h)") +
                  " outside [" + Text(kMinSpeedKmh) + ", " + Text(kMaxSpeedKmh) +
                  "] km/h (physics of a road car: none is faster than ~ 400 km/h, reverse is "
                  "slow)");
    }
  }
}

void CheckHandTorques(const Scenario& sc, const YAML::Node& root) {
  const YAML::Node d = ChildOf(root, "driver");
  if (!d.IsDefined() || !d.IsSequence()) return;
  const std::string rule = "beyond +-" + Text(kMaxHandTorqueNm) +
                           " N m (physics: a driver's arms exert a few tens of N m at the rim; "
                           "the thesis's drivers stay below 8 N m)";
  auto too_big = [](const YAML::Node& n) {
    if (!n.IsScalar()) return false;
    try {
      return !(std::abs(n.as<double>()) <= kMaxHandTorqueNm);
    } catch (const YAML::Exception&) {
      return false;  // not a number: the phase's reader has said so
    }
  };
  for (std::size_t i = 0; i < d.size(); ++i) {
    const YAML::Node ph = d[i];
    const std::string where = "driver[" + std::to_string(i) + "]";
    const MapReader pr(ph, sc.file, where);
    const YAML::Node knots = ChildOf(ph, "knots");
    if (knots.IsSequence()) {
      for (const auto& e : knots) {
        if (e.IsSequence() && e.size() == 2 && too_big(e[1])) {
          pr.Fail("knots", e, "hand torque " + e[1].Scalar() + " N m " + rule);
        }
      }
    }
    for (const char* key : {"initial_torque_Nm", "max_torque_Nm"}) {
      if (too_big(ChildOf(ph, key))) pr.Fail(key, ChildOf(ph, key), rule);
    }
    const YAML::Node arm = ChildOf(ph, "arm");
    if (arm.IsMap() && too_big(ChildOf(arm, "max_torque_Nm"))) {
      MapReader(arm, sc.file, where + ".arm")
          .Fail("max_torque_Nm", ChildOf(arm, "max_torque_Nm"), rule);
    }
  }
}

void CheckInitialWheelAngle(const Scenario& sc, const YAML::Node& root) {
  // The rack's end stops (model parameters: rig.rack.travel_rad, thesis 3.1: +-9 rad) through
  // the steering ratio: the wheel angle whose pinion reference lies at an end stop.
  const double travel_wheel = sc.rig.rack.travel_rad * sc.rig.steering_ratio;
  if (std::abs(sc.initial_wheel_angle_rad) <= travel_wheel) return;
  const YAML::Node g = ChildOf(root, "rig");
  if (!g.IsMap()) return;  // the angle comes from the rig block: not reached
  MapReader(g, sc.file, "rig")
      .Fail("initial_wheel_angle_rad", ChildOf(g, "initial_wheel_angle_rad"),
            "must lie within the rack's end stops: |angle| <= rack.travel_rad * steering_ratio = " +
                Text(travel_wheel) + " rad (model parameters; thesis 3.1: +-9 rad at 1:1)");
}

void CheckDurationAndRecording(const Scenario& sc, const YAML::Node& root) {
  const MapReader top(root, sc.file, "");
  if (!(sc.duration_s <= kMaxDurationS)) {
    top.Fail("duration_s", ChildOf(root, "duration_s"),
             "must be <= " + Text(kMaxDurationS) +
                 " s (a bound on the run: ~ 11.6 days, far beyond any thesis experiment)");
  }
  const long long steps = std::llround(sc.duration_s / sc.dt_s);
  if (sc.record_every > steps) {
    top.Fail("record_every", ChildOf(root, "record_every"),
             "larger than the run's " + std::to_string(steps) +
                 " steps (duration_s / dt_s): it records one row; at most " +
                 std::to_string(steps));
  }
}

}  // namespace

void CheckPhysicalPlausibility(const Scenario& sc, const YAML::Node& root) {
  CheckDurationAndRecording(sc, root);
  CheckTimeStep(sc, root);
  CheckSpeeds(sc, root);
  CheckInitialWheelAngle(sc, root);
  CheckHandTorques(sc, root);
}

}  // namespace steerfeel::sim
