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

// What curve.csv needs of a run, gathered row by row: the speeds it spends time at (every
// rows/50-th row, rounded to 0.1 km/h) and the range of pinion references it covers.
class CurveSpan final : public RecordSink {
 public:
  explicit CurveSpan(std::int64_t rows_total)
      : stride_(std::max<std::int64_t>(1, rows_total / 50)) {}
  void Write(const double* row) override {
    if (row_ % stride_ == 0) speeds_dkmh_.insert(std::lround(row[kSpeed] * 36.0));
    lo_ = std::min(lo_, row[kPinionRef]);
    hi_ = std::max(hi_, row[kPinionRef]);
    ++row_;
  }
  // The static map at each distinct speed (at most 6, else the lowest and the highest), over
  // the angle range plus a margin, at rate 0. Written to PATH.partial, renamed into place.
  void WriteCsv(const Scenario& sc, const std::string& path) const {
    std::set<long> speeds = speeds_dkmh_;
    if (speeds.size() > 6) speeds = {*speeds.begin(), *speeds.rbegin()};
    const double lo = lo_ - 0.5, hi = hi_ + 0.5;
    const std::string partial = path + ".partial";
    {
      std::ofstream f(partial);
      if (!f) throw std::runtime_error(partial + ": cannot create");
      f << "speed_kmh,angle_rad,rate_rads,torque_Nm\n";
      const int n = 400;
      char b[96];
      for (long sp : speeds) {
        const double v_kmh = sp / 10.0;
        for (int i = 0; i <= n; ++i) {
          const double x = lo + (hi - lo) * i / n;
          const feel::FeelOutput o =
              feel::EvaluateStaticPoint(sc.feel, x, 0.0, v_kmh / 3.6, sc.dt_s);
          std::snprintf(b, sizeof b, "%.4g,%.8g,0,%.8g\n", v_kmh, x, o.torque_request_Nm);
          f << b;
        }
      }
      f.close();
      if (!f) {
        std::filesystem::remove(partial);
        throw std::runtime_error(path + ": write failed");
      }
    }
    std::filesystem::rename(partial, path);
  }

 private:
  std::int64_t stride_;
  std::int64_t row_ = 0;
  std::set<long> speeds_dkmh_;
  double lo_ = 0.0, hi_ = 0.0;
};

// Feeds every record to the expectations and the standard metrics (single pass, O(1) memory).
class ExpectationSink final : public RecordSink {
 public:
  explicit ExpectationSink(ExpectationSet& set) : set_(set) {}
  void Write(const double* row) override { set_.Add(row); }

 private:
  ExpectationSet& set_;
};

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
    // Memory does not grow with the run: records stream to run.csv and to single-pass
    // metrics; nothing keeps them.
    Simulation::Options so;
    so.record_in_memory = false;
    Simulation sim(sc, so);
    ExpectationSet checks(sc.expect, StandardMetricExpressions());
    ExpectationSink check_sink(checks);
    sim.AddSink(&check_sink);
    CurveSpan span(sim.rows_total());
    sim.AddSink(&span);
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
    r.passed = !health.faulted();
    r.expectations = checks.Results();
    for (const auto& x : r.expectations) r.passed = r.passed && x.passed;
    r.metrics = checks.Metrics();
    if (opt.write_files) span.WriteCsv(sc, r.out_dir + "/curve.csv");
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
