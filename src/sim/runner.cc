#include "steerfeel/sim/runner.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "steerfeel/feel/curve.h"
#include "steerfeel/sim/engine.h"

namespace steerfeel::sim {
namespace {

void WriteCurveCsv(const Scenario& sc, const Recording& rec, const std::string& path) {
  // The static map at each distinct speed the run spends time at (rounded to 0.1 km/h), over
  // the angle range the run covers plus a margin, at rate 0.
  std::set<long> speeds_dkmh;
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < rec.rows(); i += std::max<std::size_t>(1, rec.rows() / 50)) {
    speeds_dkmh.insert(std::lround(rec.at(i, kSpeed) * 36.0));
  }
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    lo = std::min(lo, rec.at(i, kPinionRef));
    hi = std::max(hi, rec.at(i, kPinionRef));
  }
  if (speeds_dkmh.size() > 6) speeds_dkmh = {*speeds_dkmh.begin(), *speeds_dkmh.rbegin()};
  lo -= 0.5;
  hi += 0.5;
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write");
  f << "speed_kmh,angle_rad,rate_rads,torque_Nm\n";
  const int n = 400;
  char b[96];
  for (long s : speeds_dkmh) {
    const double v_kmh = s / 10.0;
    for (int i = 0; i <= n; ++i) {
      const double x = lo + (hi - lo) * i / n;
      const feel::FeelOutput o = feel::EvaluateStaticPoint(sc.feel, x, 0.0, v_kmh / 3.6, sc.dt_s);
      std::snprintf(b, sizeof b, "%.4g,%.8g,0,%.8g\n", v_kmh, x, o.torque_request_Nm);
      f << b;
    }
  }
}

}  // namespace

std::vector<std::pair<std::string, double>> StandardMetrics(const Recording& rec) {
  static const char* kExprs[] = {
      "final(wheel_angle_rad)",        "max_abs(wheel_angle_rad)",
      "max_abs(wheel_rate_rads)",      "max_abs(ref_torque_Nm)",
      "max_abs(driver_torque_Nm)",     "max_abs(estimated_torque_Nm - ref_torque_Nm)",
      "mean(estimated_torque_Nm - ref_torque_Nm)", "max_abs(pinion_ref_rad - pinion_angle_rad)",
      "max_abs(lat_accel_mps2)",       "max_abs(yaw_rate_rads)",
      "max_abs(rack_load_Nm)",
  };
  std::vector<std::pair<std::string, double>> m;
  for (const char* e : kExprs) m.emplace_back(e, EvaluateMetric(rec, e));
  return m;
}

RunResult RunScenario(const Scenario& sc, const std::string& out_root, const RunOptions& opt) {
  RunResult r;
  r.name = sc.name;
  r.duration_s = sc.duration_s;
  r.out_dir = (std::filesystem::path(out_root) / sc.name).string();
  try {
    const double t0 = opt.wall_clock ? opt.wall_clock() : 0.0;
    Simulation sim(sc);
    const std::int64_t every = std::max<std::int64_t>(1, sim.steps_total() / 100);
    while (!sim.Done()) {
      sim.Step();
      if (opt.progress && sim.steps_done() % every == 0) {
        opt.progress(static_cast<double>(sim.steps_done()) / sim.steps_total());
      }
    }
    r.wall_time_s = opt.wall_clock ? opt.wall_clock() - t0 : 0.0;
    sim.FillCurveColumn();
    r.steps = sim.steps_done();
    r.feel_fault = sim.feel_fault_seen();
    const Recording& rec = sim.recording();
    r.passed = !r.feel_fault;
    for (const auto& e : sc.expect) {
      r.expectations.push_back(Check(rec, e));
      r.passed = r.passed && r.expectations.back().passed;
    }
    r.metrics = StandardMetrics(rec);
    if (opt.write_files) {
      std::filesystem::create_directories(r.out_dir);
      rec.WriteCsv(r.out_dir + "/run.csv");
      WriteCurveCsv(sc, rec, r.out_dir + "/curve.csv");
    }
  } catch (const std::exception& e) {
    r.error = e.what();
    r.passed = false;
  }
  if (opt.write_files) {
    try {
      std::filesystem::create_directories(r.out_dir);
      WriteSummaryJson(r.out_dir + "/summary.json", sc, r, opt.provenance);
    } catch (const std::exception& e) {
      if (r.error.empty()) r.error = e.what();
      r.passed = false;
    }
  }
  return r;
}

}  // namespace steerfeel::sim
