#include "steerfeel/sim/runner.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "steerfeel/feel/curve.h"
#include "steerfeel/sim/engine.h"
#include "steerfeel/sim/health.h"
#include "steerfeel/sim/record.h"

namespace steerfeel::sim {
namespace {

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

std::string JsonNumber(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no inf/NaN: null means "not reached"
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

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
  ExpectationSet set({}, StandardMetricExpressions());
  set.AddRows(rec);
  return set.Metrics();
}

std::string SummaryJson(const Scenario& sc, const RunResult& r) {
  std::ostringstream j;
  j << "{\n  \"scenario\": " << JsonString(r.name) << ",\n";
  j << "  \"description\": " << JsonString(sc.description) << ",\n";
  j << "  \"file\": " << JsonString(sc.file) << ",\n";
  j << "  \"duration_s\": " << JsonNumber(r.duration_s) << ",\n";
  j << "  \"steps\": " << r.steps << ",\n";
  j << "  \"wall_time_s\": " << JsonNumber(r.wall_time_s) << ",\n";
  j << "  \"real_time_factor\": "
    << JsonNumber(r.wall_time_s > 0 ? r.duration_s / r.wall_time_s : 0.0) << ",\n";
  j << "  \"passed\": " << (r.passed ? "true" : "false") << ",\n";
  j << "  \"feel_fault\": " << (r.feel_fault ? "true" : "false") << ",\n";
  if (!r.fault.empty()) j << "  \"fault\": " << JsonString(r.fault) << ",\n";
  j << "  \"health\": {";
  for (std::size_t i = 0; i < r.health_counts.size(); ++i) {
    j << (i ? ", " : "") << JsonString(r.health_counts[i].first) << ": " << r.health_counts[i].second;
  }
  j << "},\n";
  if (!r.error.empty()) j << "  \"error\": " << JsonString(r.error) << ",\n";
  j << "  \"features\": " << JsonString(sc.feel.features.ToString()) << ",\n";
  j << "  \"expectations\": [";
  for (std::size_t i = 0; i < r.expectations.size(); ++i) {
    const auto& x = r.expectations[i];
    const auto& e = x.expectation;
    std::string limit;
    if (e.op == "between") limit = "[" + JsonNumber(e.value) + ", " + JsonNumber(e.value2) + "]";
    else if (e.op == "near") limit = JsonString(JsonNumber(e.value) + " ± " + JsonNumber(e.value2));
    else limit = JsonNumber(e.value);
    j << (i ? "," : "") << "\n    {\"name\": " << JsonString(e.name)
      << ", \"metric\": " << JsonString(e.metric) << ", \"op\": " << JsonString(e.op)
      << ", \"limit\": " << limit << ", \"value\": " << JsonNumber(x.value)
      << ", \"passed\": " << (x.passed ? "true" : "false");
    if (e.from_s) j << ", \"from_s\": " << JsonNumber(*e.from_s);
    if (e.to_s) j << ", \"to_s\": " << JsonNumber(*e.to_s);
    if (!e.why.empty()) j << ", \"why\": " << JsonString(e.why);
    if (!x.error.empty()) j << ", \"error\": " << JsonString(x.error);
    j << "}";
  }
  j << "\n  ],\n  \"metrics\": {";
  for (std::size_t i = 0; i < r.metrics.size(); ++i) {
    j << (i ? "," : "") << "\n    " << JsonString(r.metrics[i].first) << ": "
      << JsonNumber(r.metrics[i].second);
  }
  j << "\n  },\n  \"notes\": " << JsonString(sc.notes) << "\n}\n";
  return j.str();
}

RunResult RunScenario(const Scenario& sc, const std::string& out_root, const RunOptions& opt) {
  RunResult r;
  r.name = sc.name;
  r.duration_s = sc.duration_s;
  r.out_dir = (std::filesystem::path(out_root) / sc.name).string();
  try {
    const double t0 = opt.wall_clock ? opt.wall_clock() : 0.0;
    Simulation sim(sc);
    std::unique_ptr<CsvSink> csv;
    if (opt.write_files) {
      std::filesystem::create_directories(r.out_dir);
      csv = std::make_unique<CsvSink>(r.out_dir + "/run.csv");
      sim.AddSink(csv.get());
    }
    const std::int64_t every = std::max<std::int64_t>(1, sim.steps_total() / 100);
    while (!sim.Done()) {
      sim.Step();
      if (opt.progress && sim.steps_done() % every == 0) {
        opt.progress(static_cast<double>(sim.steps_done()) / sim.steps_total());
      }
    }
    if (csv) csv->Close();
    r.wall_time_s = opt.wall_clock ? opt.wall_clock() - t0 : 0.0;
    r.steps = sim.steps_done();
    r.feel_fault = sim.feel_fault_seen();
    const HealthMonitor& health = sim.health();
    for (std::size_t i = 0; i < kHealthBits.size(); ++i) {
      r.health_counts.emplace_back(std::string(kHealthBits[i].name), health.count(i));
    }
    if (health.faulted()) {
      std::string bits;
      for (const auto& b : kHealthBits) {
        if (health.first_fault_bits() & b.bit) bits += (bits.empty() ? "" : ", ") + std::string(b.name);
      }
      r.fault = "fault at t = " + std::to_string(health.first_fault_tick() * sc.dt_s) + " s: " + bits;
    }
    const Recording& rec = sim.recording();
    r.passed = !health.faulted();
    for (const auto& e : sc.expect) {
      r.expectations.push_back(Check(rec, e));
      r.passed = r.passed && r.expectations.back().passed;
    }
    r.metrics = StandardMetrics(rec);
    if (opt.write_files) {
      WriteCurveCsv(sc, rec, r.out_dir + "/curve.csv");
    }
  } catch (const std::exception& e) {
    r.error = e.what();
    r.passed = false;
  }
  if (opt.write_files) {
    try {
      std::filesystem::create_directories(r.out_dir);
      std::ofstream(r.out_dir + "/summary.json") << SummaryJson(sc, r);
    } catch (const std::exception& e) {
      if (r.error.empty()) r.error = e.what();
      r.passed = false;
    }
  }
  return r;
}

}  // namespace steerfeel::sim
