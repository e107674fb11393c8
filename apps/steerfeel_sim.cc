// steerfeel-sim: runs scenario files (pure simulation), checks their expectations, writes
// OUT/NAME/{run.csv,curve.csv,summary.json,*.png} and OUT/index.html.
//
//   steerfeel-sim FILE_OR_DIR... -o OUT [--set key=value]... [--jobs N] [--no-plots] [--realtime]
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "app_common.h"
#include "tool_paths.h"
#include "steerfeel/config/yaml_util.h"
#include "realtime_pacer.h"
#include "steerfeel/sim/runner.h"
#include "steerfeel/sim/scenario.h"

namespace fs = std::filesystem;

namespace {

double WallSeconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

using steerfeel::apps::Python;
using steerfeel::apps::ToolsDir;

}  // namespace

int main(int argc, char** argv) {
  using namespace steerfeel;
  apps::App app("steerfeel-sim",
                 "Runs each scenario (a folder: every *.yaml in it, sorted), checks its expect:\n"
                 "block, writes OUT/NAME/run.csv, curve.csv, summary.json and plots, and\n"
                 "OUT/index.html.");
  std::vector<std::string> inputs, overrides;
  std::string out;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool no_plots = false;
  CLI::App& cli = app.cli();
  cli.add_option("FILE_OR_DIR", inputs, "scenario files, or folders of them")->required();
  cli.add_option("-o,--out", out, "output folder (created if missing)")
      ->type_name("OUT")->required();
  cli.add_option("--set", overrides,
                 "override a scenario field (dotted path, value in YAML), e.g.\n"
                 "--set vehicle.speed_kmh=60 --set feel.features=all")
      ->type_name("KEY=VALUE")->allow_extra_args(false)->take_all();
  cli.add_option("-j,--jobs", jobs, "run N scenarios in parallel (default: number of cores)")
      ->type_name("N")->check(CLI::Range(1u, 256u));
  cli.add_flag("--no-plots", no_plots, "skip the PNG plots and index.html (no Python needed)");
  bool realtime = false;
  cli.add_flag("--realtime", realtime,
               "pace each run in real time (clock_nanosleep to absolute deadlines, one per\n"
               "controller period); overruns are faults; summary.json gets the period error");
  cli.footer("Exit status: 0 all expectations hold, 1 an expectation failed or a run failed,\n"
             "2 bad usage or a bad scenario file.");
  if (auto rc = app.Parse(argc, argv)) return *rc;
  const bool plots = !no_plots;

  // Collect files; load (and so validate) every scenario before running any.
  std::vector<std::string> files;
  // Filesystem errors (a symlink loop, an unreadable folder) are messages and exit code 2.
  for (const auto& in : inputs) {
    std::error_code ec;
    const fs::file_status st = fs::status(in, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) {
      app.Error(in + ": cannot read (" + ec.message() + ")");
      return apps::kExitUsage;
    }
    if (fs::is_directory(st)) {
      std::vector<std::string> found;
      fs::directory_iterator it(in, ec);
      for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
        const fs::path& p = it->path();
        if (p.extension() != ".yaml") continue;
        std::error_code entry_ec;
        const bool regular = it->is_regular_file(entry_ec);
        if (entry_ec) {
          app.Error(p.string() + ": cannot read (" + entry_ec.message() + ")");
          return apps::kExitUsage;
        }
        if (regular) found.push_back(p);
      }
      if (ec) {
        app.Error(in + ": cannot read the folder (" + ec.message() + ")");
        return apps::kExitUsage;
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) app.UsageError(in + ": no *.yaml scenario files");
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(st)) {
      files.push_back(in);
    } else {
      app.UsageError(in + ": no such file or folder");
    }
  }
  std::vector<sim::Scenario> scenarios;
  for (const auto& f : files) {
    try {
      scenarios.push_back(sim::LoadScenario(f, overrides));
    } catch (const std::exception& e) {
      app.Error(e.what());
      return apps::kExitUsage;
    }
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (scenarios[i].name == scenarios[j].name) {
        app.Error(scenarios[i].file + ": scenario name '" + scenarios[i].name +
                  "' is also used by " + scenarios[j].file);
        return apps::kExitUsage;
      }
    }
  }
  {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out)) {
      app.Error("-o " + out + ": cannot create the output folder" +
                (ec ? " (" + ec.message() + ")" : std::string(" (a file of that name exists)")));
      return apps::kExitUsage;
    }
  }

  // Where the runs come from, written into every summary.json (the library reads no clock).
  sim::Provenance provenance;
  provenance.command_line = apps::CommandLine(argc, argv);
  provenance.date = apps::UtcNowIso8601();
  provenance.host = apps::HostName();

  // Run, `jobs` at a time. Progress on a terminal; one line per finished run otherwise.
  const bool tty = isatty(STDERR_FILENO);
  std::vector<sim::RunResult> results(scenarios.size());
  std::vector<std::atomic<double>> fraction(scenarios.size());  // written by the workers
  std::atomic<std::size_t> next{0}, finished{0};
  std::mutex mu;
  auto show = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mu);
    if (tty) {
      double total = 0;
      for (const auto& f : fraction) total += f.load();
      std::fprintf(stderr, "\r\033[K[%zu/%zu done, %3.0f%%] %s", finished.load(),
                   scenarios.size(), 100.0 * total / scenarios.size(), line.c_str());
    } else if (!line.empty()) {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  };
  auto worker = [&] {
    for (std::size_t i; (i = next++) < scenarios.size();) {
      sim::RunOptions opt;
      opt.wall_clock = WallSeconds;
      opt.provenance = provenance;
      if (realtime) {
        opt.make_pacer = [](double period_s) -> std::unique_ptr<sim::Pacer> {
          return std::make_unique<apps::RealTimePacer>(period_s);
        };
      }
      opt.progress = [&, i](double f) {
        fraction[i] = f;
        if (tty) show(scenarios[i].name);
      };
      results[i] = sim::RunScenario(scenarios[i], out, opt);
      fraction[i] = 1.0;
      ++finished;
      const auto& r = results[i];
      char buf[256];
      std::snprintf(buf, sizeof buf, "%-40s %s  (%.1f s simulated in %.2f s)", r.name.c_str(),
                    r.error.empty() ? (r.passed ? "PASS" : "FAIL") : "ERROR", r.duration_s,
                    r.wall_time_s);
      show(buf);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < std::min<std::size_t>(jobs, scenarios.size()); ++k) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) t.join();
  if (tty) std::fprintf(stderr, "\n");

  // The table.
  int failed = 0;
  std::printf("%-40s %-6s %10s %10s  %s\n", "scenario", "result", "sim [s]", "RTF", "failed");
  for (const auto& r : results) {
    std::string why;
    for (const auto& x : r.expectations) {
      if (!x.passed) {
        char b[200];
        std::snprintf(b, sizeof b, "%s%s = %.4g", why.empty() ? "" : "; ",
                      x.expectation.name.c_str(), x.value);
        why += b;
      }
    }
    if (!r.error.empty()) why = r.error;
    if (!r.fault.empty()) why += (why.empty() ? "" : "; ") + r.fault;
    if (!r.passed) ++failed;
    std::printf("%-40s %-6s %10.1f %10.0f  %s\n", r.name.c_str(),
                r.error.empty() ? (r.passed ? "PASS" : "FAIL") : "ERROR", r.duration_s,
                r.wall_time_s > 0 ? r.duration_s / r.wall_time_s : 0.0, why.c_str());
  }
  std::printf("%zu passed, %d failed\n", results.size() - failed, failed);
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    app.Error("cannot write the results table to standard output");
    return apps::kExitFailed;
  }

  if (plots) {
    const std::string cmd = "\"" + Python() + "\" \"" + ToolsDir() + "/report.py\" \"" + out +
                            "\" --plots > /dev/null";
    if (std::system(cmd.c_str()) != 0) {
      app.Error("the report failed (" + cmd + ")");
      return apps::kExitFailed;
    }
    std::printf("report: %s/index.html\n", out.c_str());
  }
  return failed ? apps::kExitFailed : apps::kExitOk;
}
