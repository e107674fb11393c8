// steerfeel-curve: prints the generator's torque map as CSV (and optionally draws it).
//
//   steerfeel-curve [--params FILE] [--features LIST] --speeds-kmh 30,60
//                   --angles-rad START:STOP:STEP [--rate-rads R] [--plot FILE.png]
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

[[noreturn]] void UsageError(const std::string& msg) { app.UsageError(msg); }

double ParseNumber(const std::string& s, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || !std::isfinite(v)) UsageError(what + ": '" + s + "' is not a finite number");
  return v;
}

std::vector<double> ParseList(const std::string& s, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(ParseNumber(item, what));
  if (out.empty()) UsageError(what + ": empty list");
  return out;
}

std::vector<double> ParseRange(const std::string& s) {
  const auto a = s.find(':'), b = s.find(':', a == std::string::npos ? a : a + 1);
  if (a == std::string::npos || b == std::string::npos) {
    UsageError("--angles-rad: expected START:STOP:STEP, got '" + s + "'");
  }
  const double start = ParseNumber(s.substr(0, a), "--angles-rad START");
  const double stop = ParseNumber(s.substr(a + 1, b - a - 1), "--angles-rad STOP");
  const double step = ParseNumber(s.substr(b + 1), "--angles-rad STEP");
  if (!(step > 0)) UsageError("--angles-rad: STEP must be > 0");
  if (stop < start) UsageError("--angles-rad: STOP must be >= START");
  const double n = std::floor((stop - start) / step + 1e-9);
  if (n > 1e6) UsageError("--angles-rad: more than a million points");
  std::vector<double> out;
  for (long i = 0; i <= static_cast<long>(n); ++i) out.push_back(start + i * step);
  return out;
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
  cli.add_option("--speeds-kmh", speeds_arg, "vehicle speeds, comma-separated")
      ->type_name("V1,V2,...")->required();
  cli.add_option("--angles-rad", angles_arg, "pinion angles from START to STOP in steps of STEP")
      ->type_name("START:STOP:STEP")->required();
  cli.add_option("--rate-rads", rate_arg, "pinion rate of every point (default 0)")
      ->type_name("R");
  cli.add_option("--plot", plot, "also draw a Fig. 4.5-style torque map with tools/plot_curve.py")
      ->type_name("FILE.png");
  cli.footer("Exit status: 0 done, 1 a bad parameter file or feature list, or plotting failed,\n"
             "2 bad usage.");
  if (auto rc = app.Parse(argc, argv)) return *rc;
  const double rate = ParseNumber(rate_arg, "--rate-rads");
  const std::vector<double> speeds = ParseList(speeds_arg, "--speeds-kmh");
  const std::vector<double> angles = ParseRange(angles_arg);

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
    for (double x : angles) {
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
    // No shell: the paths reach the plotter as they are, whatever characters they hold.
    const std::vector<std::string> cmd = {
        Python(), ToolsDir() + "/plot_curve.py", tmp, "-o", plot,
        "--title", "Reference torque map (" + params.features.ToString() + ")"};
    std::string why;
    const int rc = apps::RunProgram(cmd, /*quiet_stdout=*/false, &why);
    std::filesystem::remove(tmp);
    if (rc != 0) {
      app.Error("plotting failed (" + (why.empty() ? cmd[1] + " exited with " + std::to_string(rc)
                                                   : why) + ")");
      return apps::kExitFailed;
    }
  }
  return apps::kExitOk;
}
