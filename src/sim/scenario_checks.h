#pragma once
// Load-time checks of a scenario that need more than one field (issue 10): the number of steps,
// and every expectation's metric expression and time window. Private to the sim library.

#include "steerfeel/config/yaml_util.h"
#include "steerfeel/sim/scenario.h"

namespace steerfeel::sim::detail {

/// The most steps a scenario may have (duration_s / dt_s).
inline constexpr double kMaxSteps = 1e10;

/// @throws ConfigError at duration_s if duration_s / dt_s is not finite or above kMaxSteps.
void CheckStepCount(const config::MapReader& root, double duration_s, double dt_s);

/// Parses the expectation's metric (a MetricAccumulator, as the run will) and checks its window
/// against the scenario: to_s > from_s, not past duration_s, at least two recorded samples.
/// `r` is the expectation's map. @throws ConfigError naming the file, the line, the expression.
void CheckExpectation(const config::MapReader& r, const Expectation& e, const Scenario& s);

/// Refuses a `params:` file that is missing, a folder, a device or FIFO, or too large, at the
/// scenario's line and field (r's `key`), before the params loader opens it.
void CheckParamsFile(const config::MapReader& r, const std::string& key, const std::string& path);

}  // namespace steerfeel::sim::detail
