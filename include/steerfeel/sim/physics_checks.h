#pragma once
// Load-time physical plausibility of a scenario (issue 10; docs/ranges.md): the plant step
// dt_s within every model's accurate range, speeds a road car reaches, an initial wheel angle
// within the rack's travel, a bounded duration, and a record_every that records more than the
// first row. Called once at the end of LoadScenario.

#include <yaml-cpp/yaml.h>

#include "steerfeel/sim/scenario.h"

namespace steerfeel::sim {

/// Plausibility bounds, each with its source (see docs/ranges.md).
/// Physics of a road car: no production car exceeds ~ 400 km/h; reverse gears are slow
/// (a few tens of km/h at most).
inline constexpr double kMinSpeedKmh = -50.0;
inline constexpr double kMaxSpeedKmh = 400.0;
/// A bound on the run length (~ 11.6 days of simulated time): far beyond any experiment of the
/// thesis (the longest: tens of seconds) while keeping the step count exact in a double.
inline constexpr double kMaxDurationS = 1e6;
/// Physics of a driver: a driver's arms exert a few tens of N m at the steering-wheel rim
/// (the thesis's drivers stay below 8 N m); 100 N m bounds every hand torque a scenario gives
/// (torque_profile knots, breakaway torques, an arm's max_torque_Nm).
inline constexpr double kMaxHandTorqueNm = 100.0;

/// @throws config::ConfigError naming the file, line, field, value and the rule broken.
/// `root` is the scenario's YAML after overrides (for the lines).
void CheckPhysicalPlausibility(const Scenario& sc, const YAML::Node& root);

}  // namespace steerfeel::sim
