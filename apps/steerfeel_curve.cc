// steerfeel-curve: prints the generator's torque map as CSV (and optionally draws it).
//
//   steerfeel-curve [--params FILE] [--features LIST] --speeds-kmh 30,60
//                   --angles-rad START:STOP:STEP [--rate-rads R] [--plot FILE.png]
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "tool_paths.h"
#include "steerfeel/config/feel_yaml.h"
#include "steerfeel/feel/curve.h"

namespace {

steerfeel::apps::App app("steerfeel-curve",
                         "Prints the generator's static torque map as CSV:\n"
                         "speed_kmh,angle_rad,rate_rads,torque_Nm,<feature>_Nm...");

constexpr double kMaxPoints = 1e8;                      // rows (speeds x angles)
constexpr double kMinSpeedKmh = -50, kMaxSpeedKmh = 400;

[[noreturn]] void UsageError(const std::string& msg) { app.UsageError(msg); }

/// True with *v set when the whole of s is a finite number (no leading or trailing text).
bool ToFinite(const std::string& s, double* v) {
  if (s.empty() || std::isspace(static_cast<unsigned char>(s.front()))) return false;
  std::size_t used = 0;
  try {
    *v = std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size() && std::isfinite(*v);
}

double ParseNumber(const std::string& s, const std::string& option) {
  double v = 0;
  if (!ToFinite(s, &v)) UsageError(option + ": '" + s + "' is not a finite number");
  return v;
}

std::vector<double> ParseSpeeds(const std::string& s) {
  const std::string opt = "--speeds-kmh";
  if (s.empty()) UsageError(opt + ": '' is an empty list");
  std::vector<double> out;
  std::size_t from = 0;
  while (true) {  // every comma separates two items: "30," and "30,,60" hold an empty one
    const std::size_t comma = s.find(',', from);
    const std::string item = s.substr(from, comma == std::string::npos ? comma : comma - from);
    double v = 0;
    if (!ToFinite(item, &v)) {
      UsageError(opt + ": '" + item + "' in '" + s + "' is not a finite number");
    }
    if (v < kMinSpeedKmh || v > kMaxSpeedKmh) {
      UsageError(opt + ": '" + item + "' is outside [-50, 400] km/h (not a road-vehicle speed; "
                 "the value is in km/h)");
    }
    out.push_back(v);
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return out;
}

struct Range {
  double start = 0, step = 1;
  long count = 0;  // number of angles: start + i * step for i in [0, count)
  double At(long i) const { return start + static_cast<double>(i) * step; }
};

Range ParseRange(const std::string& s, std::size_t n_speeds) {
  const std::string opt = "--angles-rad";
  const auto a = s.find(':');
  const auto b = a == std::string::npos ? a : s.find(':', a + 1);
  if (a == std::string::npos || b == std::string::npos || s.find(':', b + 1) != std::string::npos) {
    UsageError(opt + ": expected START:STOP:STEP, got '" + s + "'");
  }
  const std::string parts[3] = {s.substr(0, a), s.substr(a + 1, b - a - 1), s.substr(b + 1)};
  const char* names[3] = {"START", "STOP", "STEP"};
  double v[3];
  for (int i = 0; i < 3; ++i) {
    if (!ToFinite(parts[i], &v[i])) {
      UsageError(opt + ": " + names[i] + " '" + parts[i] + "' in '" + s +
                 "' is not a finite number");
    }
  }
  const double start = v[0], stop = v[1], step = v[2];
  if (!(step > 0)) UsageError(opt + ": STEP must be > 0, got '" + s + "'");
  if (stop < start) UsageError(opt + ": STOP must be >= START, got '" + s + "'");
  const double n = std::floor((stop - start) / step + 1e-9);  // intervals; inf on overflow
  const double rows = (n + 1) * static_cast<double>(n_speeds);
  if (!(rows <= kMaxPoints)) {
    std::ostringstream m;
    m.precision(3);
    m << opt << ": '" << s << "' with " << n_speeds << " speed(s) gives " << rows
      << " points, more than the limit of 1e8";
    UsageError(m.str());
  }
  return {start, step, static_cast<long>(n) + 1};
}

using steerfeel::apps::Python;
using steerfeel::apps::ToolsDir;

}  // namespace

int main(int argc, char** argv) {
  using namespace steerfeel;
  std::string params_file, features, plot, speeds_arg, angles_arg, rate_arg = "0";
  CLI::App& cli = app.cli();
  cli.add_option("--params", params_file, "feel parameter YAML (default: built-in thesis values)")
      ->type_name("FILE");
  cli.add_option("--features", features,
                 "comma-separated feature names, 'all' or 'default' (default: the file's)")
      ->type_name("LIST");
  cli.add_option("--speeds-kmh", speeds_arg, "vehicle speeds in [-50, 400] km/h, comma-separated")
      ->type_name("V1,V2,...")->required();
  cli.add_option("--angles-rad", angles_arg,
                 "pinion angles from START to STOP in steps of STEP > 0 (at most 1e8 points "
                 "with all speeds)")
      ->type_name("START:STOP:STEP")->required();
  cli.add_option("--rate-rads", rate_arg, "pinion rate of every point (default 0)")
      ->type_name("R");
  cli.add_option("--plot", plot, "also draw a Fig. 4.5-style torque map with tools/plot_curve.py")
      ->type_name("FILE.png");
  cli.footer("Exit status: 0 done, 1 a bad parameter file or feature list, or plotting failed,\n"
             "2 bad usage.");
  if (auto rc = app.Parse(argc, argv)) return *rc;
  const double rate = ParseNumber(rate_arg, "--rate-rads");
  const std::vector<double> speeds = ParseSpeeds(speeds_arg);
  const Range angles = ParseRange(angles_arg, speeds.size());

  feel::FeelParams params;
  try {
    if (!params_file.empty()) params = config::LoadFeelParams(params_file);
    if (!features.empty()) params.features = feel::FeatureSet::Parse(features);
    feel::Validate(params);
  } catch (const std::exception& e) {
    app.Error(e.what());
    return apps::kExitFailed;
  }

  std::ostringstream csv;
  csv << "speed_kmh,angle_rad,rate_rads,torque_Nm";
  for (auto name : feel::kFeatureNames) csv << ',' << name << "_Nm";
  csv << '\n';
  char buf[64];
  auto num = [&buf](double v) {
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return std::string(buf);
  };
  for (double v_kmh : speeds) {
    for (long i = 0; i < angles.count; ++i) {
      const double x = angles.At(i);
      const feel::FeelOutput o = feel::EvaluateStaticPoint(params, x, rate, v_kmh / 3.6);
      csv << num(v_kmh) << ',' << num(x) << ',' << num(rate) << ',' << num(o.torque_request_Nm);
      for (double c : o.contribution_Nm) csv << ',' << num(c);
      csv << '\n';
    }
  }
  std::cout << csv.str();
  if (!std::cout.flush()) {
    app.Error("cannot write the CSV to standard output");
    return apps::kExitFailed;
  }

  if (!plot.empty()) {
    const std::string tmp = plot + ".csv";
    {
      std::ofstream f(tmp);
      f << csv.str();
      f.close();
      if (!f) {
        app.Error(tmp + ": cannot write the plot's input CSV");
        std::filesystem::remove(tmp);
        return apps::kExitFailed;
      }
    }
    const std::string cmd = "\"" + Python() + "\" \"" + ToolsDir() + "/plot_curve.py\" \"" + tmp +
                            "\" -o \"" + plot + "\" --title \"Reference torque map (" + params.features.ToString() + ")\"";
    const int rc = std::system(cmd.c_str());
    std::filesystem::remove(tmp);
    if (rc != 0) {
      app.Error("plotting failed (" + cmd + ")");
      return apps::kExitFailed;
    }
  }
  return apps::kExitOk;
}
