// steerfeel-sim: runs scenario files (pure simulation), checks their expectations, writes
// OUT/NAME/{run.csv,curve.csv,summary.json,*.png} and OUT/index.html.
//
//   steerfeel-sim FILE_OR_DIR... -o OUT [--set key=value]... [--jobs N] [--no-plots]
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "tool_paths.h"
#include "steerfeel/config/yaml_util.h"
#include "steerfeel/sim/runner.h"
#include "steerfeel/sim/scenario.h"

namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage =
    "usage: steerfeel-sim FILE_OR_DIR... -o OUT [--set key=value]... [--jobs N] [--no-plots]\n"
    "  Runs each scenario (a folder: every *.yaml in it, sorted), checks its expect: block,\n"
    "  writes OUT/NAME/run.csv, curve.csv, summary.json and plots, and OUT/index.html.\n"
    "  --set key=value  override a scenario field (dotted path, value in YAML), e.g.\n"
    "                   --set vehicle.speed_kmh=60 --set feel.features=all\n"
    "  --jobs N         run N scenarios in parallel (default: number of cores)\n"
    "  --no-plots       skip the PNG plots and index.html (no Python needed)\n"
    "  Exit status: 0 all expectations hold, 1 an expectation failed or a run failed,\n"
    "  2 bad usage or a bad scenario file.\n";

[[noreturn]] void UsageError(const std::string& msg) {
  std::cerr << "steerfeel-sim: " << msg << "\n" << kUsage;
  std::exit(2);
}

double WallSeconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

using steerfeel::apps::Python;
using steerfeel::apps::ToolsDir;

}  // namespace

int main(int argc, char** argv) {
  using namespace steerfeel;
  std::vector<std::string> inputs, overrides;
  std::string out;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool plots = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "-o" || a == "--out") out = value();
    else if (a == "--set") overrides.push_back(value());
    else if (a == "--jobs" || a == "-j") {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (*end || n < 1 || n > 256) UsageError("--jobs: '" + v + "' is not a number in 1..256");
      jobs = static_cast<unsigned>(n);
    } else if (a == "--no-plots") plots = false;
    else if (a == "-h" || a == "--help") { std::cout << kUsage; return 0; }
    else if (!a.empty() && a[0] == '-') UsageError("unknown option '" + a + "'");
    else inputs.push_back(a);
  }
  if (inputs.empty()) UsageError("no scenario file or folder given");
  if (out.empty()) UsageError("-o OUT is required");

  // Collect files; load (and so validate) every scenario before running any.
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    if (fs::is_directory(in)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in)) {
        if (e.is_regular_file() && e.path().extension() == ".yaml") found.push_back(e.path());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) UsageError(in + ": no *.yaml scenario files");
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(in)) {
      files.push_back(in);
    } else {
      UsageError(in + ": no such file or folder");
    }
  }
  std::vector<sim::Scenario> scenarios;
  for (const auto& f : files) {
    try {
      scenarios.push_back(sim::LoadScenario(f, overrides));
    } catch (const std::exception& e) {
      std::cerr << "steerfeel-sim: " << e.what() << "\n";
      return 2;
    }
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (scenarios[i].name == scenarios[j].name) {
        std::cerr << "steerfeel-sim: " << scenarios[i].file << ": scenario name '"
                  << scenarios[i].name << "' is also used by " << scenarios[j].file << "\n";
        return 2;
      }
    }
  }
  {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out)) {
      std::cerr << "steerfeel-sim: -o " << out << ": cannot create the output folder"
                << (ec ? " (" + ec.message() + ")" : std::string(" (a file of that name exists)"))
                << "\n";
      return 2;
    }
  }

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

  if (plots) {
    const std::string cmd = "\"" + Python() + "\" \"" + ToolsDir() + "/report.py\" \"" + out +
                            "\" --plots > /dev/null";
    if (std::system(cmd.c_str()) != 0) {
      std::cerr << "steerfeel-sim: the report failed (" << cmd << ")\n";
      return 1;
    }
    std::printf("report: %s/index.html\n", out.c_str());
  }
  return failed ? 1 : 0;
}
