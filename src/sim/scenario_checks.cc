#include "scenario_checks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "steerfeel/config/field_yaml.h"
#include "steerfeel/sim/metrics.h"

namespace steerfeel::sim::detail {
namespace {

std::string Num(double v) { return config::FormatDouble(v); }

}  // namespace

void CheckStepCount(const config::MapReader& root, double duration_s, double dt_s) {
  const double steps = duration_s / dt_s;
  if (!(std::isfinite(steps) && steps <= kMaxSteps)) {
    root.Fail("duration_s", root.Child("duration_s"),
              "duration_s / dt_s = " + Num(steps) + " steps (dt_s = " + Num(dt_s) +
                  "): at most 1e10 steps");
  }
}

void CheckExpectation(const config::MapReader& r, const Expectation& e, const Scenario& s) {
  try {
    const MetricAccumulator parsed(e.metric, e.from_s, e.to_s);
    (void)parsed;
  } catch (const std::invalid_argument& ex) {  // "metric 'max(x)': unknown column 'x'"
    r.Fail("metric", r.Child("metric"), ex.what());
  }
  const double from = e.from_s.value_or(0.0);
  if (e.to_s && !(*e.to_s > from)) {
    r.Fail("to_s", r.Child("to_s"),
           "the window ends before it starts: to_s must be > from_s (" + Num(from) + " s)");
  }
  if (e.from_s && *e.from_s > s.duration_s + 1e-9) {
    r.Fail("from_s", r.Child("from_s"),
           "the window lies beyond the run: from_s must be <= duration_s (" +
               Num(s.duration_s) + " s)");
  }
  const double to = std::min(e.to_s.value_or(s.duration_s), s.duration_s);
  const double sample_s = s.dt_s * s.record_every;
  if (to - from < sample_s * (1.0 - 1e-9)) {
    const std::string key = e.to_s ? "to_s" : "from_s";
    r.Fail(key, r.Child(key),
           "the window holds one sample: [" + Num(from) + ", " + Num(to) +
               "] s is shorter than one recording interval (dt_s * record_every = " +
               Num(sample_s) + " s)");
  }
}

void CheckParamsFile(const config::MapReader& r, const std::string& key, const std::string& path) {
  try {
    config::CheckRegularFile(path, config::kMaxYamlFileBytes, "a YAML file");
  } catch (const config::ConfigError& e) {  // "PATH: is a folder, not a file"
    r.Fail(key, r.Child(key), e.what());
  }
}

}  // namespace steerfeel::sim::detail
