// bench_lcm_roundtrip: the round trip of one tick over LCM, from publishing the vehicle and rig
// states (PACING_LOCKSTEP, as LcmPlantLink does in lockstep) to receiving the feel node's
// STEERFEEL_FEEDBACK_CMD whose answers_sequence is that state's. Not a test: run it by hand
// (README "Performance", "LCM round trip").
//
//   (a) memq://  one process: one lcm::LCM with a FeelNode on it and the publisher;
//   (b) tcpq://  LCM's Java TCP hub with the TCP_NODELAY shim (LD_PRELOAD), steerfeel-feel-node
//                as a separate process, the publisher here; warm-up round trips first;
//   (c) tcpq://  the same hub without the shim, a few hundred messages (why the shim exists);
//   (d) lockstep steerfeel-plant-node --lockstep --no-plots on a scenario against a feel node
//                over the shimmed hub: its summary.json's real_time_factor and link latency.
//
//   bench_lcm_roundtrip [--messages N] [--warmup N] [--no-shim-messages N] [--skip-memq]
//       [--skip-tcpq] [--skip-no-shim] [--skip-lockstep] [--params FILE] [--scenario FILE]
//       [--keep]
//
// Prints a table (transport, n, p50_us, p99_us, max_us) and the lockstep line to stdout; exit 0
// if every run asked for succeeded, 1 otherwise, 2 bad usage. The hubs and nodes it starts are
// stopped on every exit path (and get SIGTERM from the kernel should this process die).
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "steerfeel/config/feel_yaml.h"
#include "steerfeel/lcm/feel_node.h"
#include "steerfeel/lcm/messages.h"
#include "steerfeel/lcm/socket.h"

extern char** environ;

namespace {

namespace lcmio = steerfeel::lcmio;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void OnStop(int) { g_stop = 1; }

double NowSeconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

void SleepSeconds(double s) {
  timespec ts{static_cast<time_t>(s), static_cast<long>((s - std::floor(s)) * 1e9)};
  while (nanosleep(&ts, &ts) != 0) {
    if (errno != EINTR) throw Failure(Errno("nanosleep"));
    if (g_stop) return;
  }
}

std::string DescribeStatus(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
  return "status " + std::to_string(status);
}

/// The last max_bytes of a file (for a child's log after a failure); "" if it cannot be read.
std::string Tail(const std::string& path, std::size_t max_bytes = 4000) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "";
  std::stringstream ss;
  ss << f.rdbuf();
  std::string s = ss.str();
  return s.size() > max_bytes ? "..." + s.substr(s.size() - max_bytes) : s;
}

/// A program on PATH (or a path as given), resolved before fork so the child only execs.
std::string FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::string p = (d.empty() ? std::string(".") : d) + "/" + name;
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  throw Failure(name + ": not found on PATH");
}

// --- child processes ---------------------------------------------------------------------------

/// One child process (fork + execve), stopped (SIGTERM, then SIGKILL) and reaped when destroyed.
class Child {
 public:
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    try {
      Stop();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_lcm_roundtrip: stopping %s: %s\n", name_.c_str(), e.what());
    }
  }

  /// Starts argv (argv[0] a path or a name on PATH) with the environment changed by `env`
  /// (KEY -> value, or nullopt to remove KEY); stdout and stderr go to log_path (appended).
  void Start(std::string name, const std::vector<std::string>& argv,
             const std::vector<std::pair<std::string, std::optional<std::string>>>& env,
             const std::string& log_path) {
    if (pid_ > 0) throw Failure(name + ": already started");
    name_ = std::move(name);
    log_path_ = log_path;
    const std::string program = FindProgram(argv.at(0));
    std::vector<std::string> envs;
    for (char** e = environ; *e; ++e) {
      const std::string kv = *e;
      const std::string key = kv.substr(0, kv.find('='));
      if (std::none_of(env.begin(), env.end(), [&](const auto& x) { return x.first == key; })) {
        envs.push_back(kv);
      }
    }
    for (const auto& [k, v] : env) {
      if (v) envs.push_back(k + "=" + *v);
    }
    std::vector<char*> cargv, cenv;
    for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    for (const std::string& e : envs) cenv.push_back(const_cast<char*>(e.c_str()));
    cenv.push_back(nullptr);
    const int log_fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) throw Failure(Errno("open " + log_path));
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid == 0) {
      // The child: async-signal-safe calls only until execve.
      if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);
      if (signal(SIGPIPE, SIG_DFL) == SIG_ERR) _exit(127);  // the bench ignores it
      if (dup2(log_fd, STDOUT_FILENO) < 0 || dup2(log_fd, STDERR_FILENO) < 0) _exit(127);
      if (close_range(3, ~0U, 0) != 0) _exit(127);  // no LCM socket of ours in the child
      execve(program.c_str(), cargv.data(), cenv.data());
      static const char msg[] = "bench_lcm_roundtrip: execve failed\n";
      if (write(STDERR_FILENO, msg, sizeof msg - 1) < 0) {
      }
      _exit(127);
    }
    const int fork_errno = errno;
    if (close(log_fd) != 0) {
      if (pid > 0) pid_ = pid;  // stopped by the destructor
      throw Failure(Errno("close " + log_path));
    }
    if (pid < 0) {
      errno = fork_errno;
      throw Failure(Errno("fork for " + name_));
    }
    pid_ = pid;
  }

  bool started() const { return pid_ > 0; }
  const std::string& name() const { return name_; }
  const std::string& log_path() const { return log_path_; }

  /// True once the child has exited (reaped; status()).
  bool Exited() {
    if (pid_ <= 0 || reaped_) return reaped_;
    int st = 0;
    const pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r < 0) throw Failure(Errno("waitpid " + name_));
    if (r == pid_) {
      reaped_ = true;
      status_ = st;
    }
    return reaped_;
  }
  int status() const { return status_; }

  /// Waits up to timeout_s for the child to exit (false: still running, or interrupted).
  /// Gives up early when `keep_waiting` returns false.
  bool WaitFor(double timeout_s, const std::function<bool()>& keep_waiting = nullptr) {
    const double deadline = NowSeconds() + timeout_s;
    while (!Exited()) {
      if (g_stop || NowSeconds() > deadline) return false;
      if (keep_waiting && !keep_waiting()) return false;
      SleepSeconds(0.01);
    }
    return true;
  }

  /// SIGTERM, up to grace_s for it to exit, then SIGKILL; reaped. No-op if never started or
  /// already reaped.
  void Stop(double grace_s = 5.0) {
    if (pid_ <= 0 || Exited()) return;
    if (kill(pid_, SIGTERM) != 0 && errno != ESRCH) throw Failure(Errno("kill " + name_));
    const double deadline = NowSeconds() + grace_s;
    while (!Exited() && NowSeconds() < deadline) {
      timespec ts{0, 10'000'000};
      if (nanosleep(&ts, nullptr) != 0 && errno != EINTR) throw Failure(Errno("nanosleep"));
    }
    if (reaped_) return;
    if (kill(pid_, SIGKILL) != 0 && errno != ESRCH) throw Failure(Errno("kill -9 " + name_));
    int st = 0;
    pid_t r;
    while ((r = waitpid(pid_, &st, 0)) < 0 && errno == EINTR) {
    }
    if (r < 0) throw Failure(Errno("waitpid " + name_));
    reaped_ = true;
    status_ = st;
  }

 private:
  std::string name_, log_path_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

// --- LCM's Java TCP hub --------------------------------------------------------------------------

/// A free TCP port of 127.0.0.1 (bound, read back, released).
int FreePort() {
  const int s = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s < 0) throw Failure(Errno("socket"));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  const bool ok = bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  const int saved = errno;
  if (close(s) != 0) throw Failure(Errno("close"));
  if (!ok) {
    errno = saved;
    throw Failure(Errno("bind/getsockname 127.0.0.1:0"));
  }
  return ntohs(a.sin_port);
}

/// True if something accepts TCP connections on 127.0.0.1:port.
bool Accepts(int port) {
  const int s = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (s < 0) throw Failure(Errno("socket"));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  const int saved = errno;
  if (close(s) != 0) throw Failure(Errno("close"));
  if (!ok && saved != ECONNREFUSED && saved != EINTR) {
    errno = saved;
    throw Failure(Errno("connect 127.0.0.1:" + std::to_string(port)));
  }
  return ok;
}

struct Paths {
  std::string java = "java";
  std::string lcm_jar = "/usr/share/java/lcm.jar";
  std::string shim = STEERFEEL_TCP_NODELAY_SO;
  std::string feel_node = STEERFEEL_FEEL_NODE;
  std::string plant_node = STEERFEEL_PLANT_NODE;
  std::string params = STEERFEEL_SOURCE_DIR "/config/feel/thesis.yaml";
  std::string scenario = STEERFEEL_SOURCE_DIR "/scenarios/thesis/ramp_steer_60kmh.yaml";
  std::string work_dir;  // temporary: logs, the lockstep run's output
};

/// `java -cp lcm.jar lcm.lcm.TCPService PORT` on a free port, with LD_PRELOAD=shim (or without
/// any LD_PRELOAD if shim is ""); started once it accepts connections.
class Hub {
 public:
  Hub(const Paths& p, const std::string& shim, const std::string& tag) {
    if (access(p.lcm_jar.c_str(), R_OK) != 0) {
      throw Failure(Errno(p.lcm_jar + " (apt-get install liblcm-java)"));
    }
    if (!shim.empty() && access(shim.c_str(), R_OK) != 0) throw Failure(Errno(shim));
    const std::string log = p.work_dir + "/hub-" + tag + ".log";
    // A port taken between FreePort() and the hub's bind makes the hub exit: try again.
    for (int attempt = 0; attempt < 5; ++attempt) {
      port_ = FreePort();
      child_ = std::make_unique<Child>();
      std::optional<std::string> preload;
      if (!shim.empty()) preload = shim;
      child_->Start("LCM hub (" + tag + ")",
                    {p.java, "-cp", p.lcm_jar, "lcm.lcm.TCPService", std::to_string(port_)},
                    {{"LD_PRELOAD", preload}}, log);
      const double deadline = NowSeconds() + 30.0;
      while (!child_->Exited() && NowSeconds() < deadline && !g_stop) {
        if (Accepts(port_)) return;
        SleepSeconds(0.05);
      }
      if (g_stop) throw Failure("interrupted");
      if (!child_->Exited()) {
        throw Failure("LCM hub did not accept on port " + std::to_string(port_) +
                      " within 30 s; its log " + log + ":\n" + Tail(log));
      }
    }
    throw Failure("LCM hub exited at start 5 times (" + DescribeStatus(child_->status()) +
                  "); its log " + log + ":\n" + Tail(log));
  }
  std::string url() const { return "tcpq://127.0.0.1:" + std::to_string(port_); }
  Child& child() { return *child_; }

 private:
  int port_ = 0;
  std::unique_ptr<Child> child_;
};

void StartFeelNode(Child& node, const Paths& p, const std::string& url,
                   const std::vector<std::string>& how, const std::string& tag) {
  std::vector<std::string> argv = {p.feel_node, "--lcm-url", url};
  argv.insert(argv.end(), how.begin(), how.end());
  node.Start("steerfeel-feel-node (" + tag + ")", argv, {},
             p.work_dir + "/feel-node-" + tag + ".log");
}

std::string ChildFailure(Child& c, const std::string& what) {
  std::string s = what;
  if (c.started() && c.Exited()) {
    s += "; " + c.name() + " ended (" + DescribeStatus(c.status()) + ")";
  }
  if (c.started()) s += "; its log " + c.log_path() + ":\n" + Tail(c.log_path());
  return s;
}

// --- the publisher: one tick's states out, its command back -------------------------------------

class Publisher {
 public:
  /// peers_alive: asked while an answer is overdue; false ends the wait (a node or hub died).
  Publisher(::lcm::LCM& lcm, std::function<bool()> peers_alive)
      : lcm_(lcm), peers_alive_(std::move(peers_alive)) {
    if (!lcm_.good()) throw Failure("LCM is not usable");
    subs_.push_back(lcm_.subscribe(lcmio::kFeedbackCmdChannel, &Publisher::OnCommand, this));
    subs_.push_back(lcm_.subscribe(lcmio::kFeelDebugChannel, &Publisher::OnDebug, this));
    fd_ = lcmio::TuneLcmSocket(lcm_);
  }
  ~Publisher() {
    for (::lcm::Subscription* s : subs_) lcm_.unsubscribe(s);
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Publishes the vehicle and rig states of tick `sequence` and waits for the command that
  /// answers it: the seconds from just before the first publish to its arrival. Resends the
  /// states every resend_period_s (0: never). @throws Failure after timeout_s or if LCM fails.
  double RoundTrip(std::int64_t sequence, double timeout_s, double resend_period_s) {
    constexpr double kPeriod_s = 0.001;
    const double t_s = static_cast<double>(sequence) * kPeriod_s;
    const double w_rads = 2.0 * std::numbers::pi * 0.2;  // a 0.2 Hz weave of 0.5 rad
    steerfeel::vehicle_state_t v{};
    v.time_s = t_s;
    v.sequence = sequence;
    v.speed_mps = 60.0 / 3.6;
    v.friction_estimate = 1.0;
    steerfeel::rig_state_t r{};
    r.time_s = t_s;
    r.sequence = sequence;
    r.encoder_angle_rad = r.pinion_angle_rad = 0.5 * std::sin(w_rads * t_s);
    r.encoder_rate_rads = r.pinion_rate_rads = 0.5 * w_rads * std::cos(w_rads * t_s);
    r.pacing = steerfeel::rig_state_t::PACING_LOCKSTEP;
    lcmio::Encode(v, &vehicle_bytes_);
    lcmio::Encode(r, &rig_bytes_);
    waiting_for_ = sequence;
    answered_at_s_ = -1.0;

    const double t0 = NowSeconds();
    Publish();
    double next_resend = resend_period_s > 0 ? t0 + resend_period_s
                                             : std::numeric_limits<double>::infinity();
    while (answered_at_s_ < 0) {
      if (g_stop) throw Failure("interrupted");
      const double now = NowSeconds();
      if (now - t0 > timeout_s) {
        throw Failure("no command answering state " + std::to_string(sequence) + " within " +
                      std::to_string(timeout_s) + " s");
      }
      if (now >= next_resend) {
        Publish();
        ++resends_;
        next_resend = now + resend_period_s;
      }
      if (lcm_.getFileno() != fd_) fd_ = lcmio::TuneLcmSocket(lcm_);  // reconnected
      if (fd_ < 0) throw Failure("LCM: not connected (is the hub running?)");
      const double wait_s = std::max(0.0, std::min(next_resend, t0 + timeout_s) - now);
      pollfd p{fd_, POLLIN, 0};
      const int r_poll = poll(&p, 1, static_cast<int>(std::ceil(std::min(wait_s, 1.0) * 1e3)));
      if (r_poll < 0) {
        if (errno == EINTR) continue;
        throw Failure(Errno("poll"));
      }
      if (r_poll == 0) {
        if (peers_alive_ && !peers_alive_()) throw Failure("a process of the run ended");
        continue;
      }
      if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) throw Failure("LCM: the connection failed");
      if (lcm_.handle() != 0) throw Failure("LCM: handle() failed");
    }
    return answered_at_s_ - t0;
  }

  std::int64_t resends() const { return resends_; }
  std::int64_t bad_commands() const { return bad_; }

 private:
  void Publish() {
    if (lcm_.publish(lcmio::kVehicleStateChannel, vehicle_bytes_.data(),
                     static_cast<unsigned int>(vehicle_bytes_.size())) != 0 ||
        lcm_.publish(lcmio::kRigStateChannel, rig_bytes_.data(),
                     static_cast<unsigned int>(rig_bytes_.size())) != 0) {
      throw Failure("LCM: publish failed");
    }
  }
  void OnCommand(const ::lcm::ReceiveBuffer* rbuf, const std::string&) {
    const double now = NowSeconds();
    steerfeel::feedback_cmd_t m;
    if (lcmio::Decode(rbuf->data, rbuf->data_size, &m) != lcmio::DecodeResult::kOk ||
        !lcmio::AllFinite(m)) {
      ++bad_;
      return;
    }
    if (m.answers_sequence == waiting_for_ && answered_at_s_ < 0) answered_at_s_ = now;
  }
  void OnDebug(const ::lcm::ReceiveBuffer* rbuf, const std::string&) {
    steerfeel::feel_debug_t m;  // decoded as the plant link does, for the same work per tick
    if (lcmio::Decode(rbuf->data, rbuf->data_size, &m) != lcmio::DecodeResult::kOk) ++bad_;
  }

  ::lcm::LCM& lcm_;
  std::function<bool()> peers_alive_;
  std::vector<::lcm::Subscription*> subs_;
  int fd_ = -1;
  std::string vehicle_bytes_, rig_bytes_;
  std::int64_t waiting_for_ = 0;
  double answered_at_s_ = -1.0;
  std::int64_t resends_ = 0, bad_ = 0;
};

struct Row {
  std::string transport;
  std::vector<double> round_trips_s;
  std::int64_t resends = 0;  // while measuring (warm-up resends are expected over tcpq)
  std::string error;         // "" = ran
};

/// warmup round trips (resending; the first may wait for the node's start), then n measured
/// ones (no resends: each must come back within answer_timeout_s).
void Measure(::lcm::LCM& lcm, int warmup, int n, double startup_timeout_s,
             const std::function<bool()>& peers_alive, Row* row) {
  Publisher pub(lcm, peers_alive);
  std::int64_t seq = 0;
  for (int k = 0; k < warmup; ++k) {
    ++seq;
    pub.RoundTrip(seq, seq == 1 ? startup_timeout_s : 5.0, 0.25);
  }
  const std::int64_t resends_before = pub.resends();
  row->round_trips_s.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) row->round_trips_s.push_back(pub.RoundTrip(++seq, 5.0, 0.0));
  row->resends = pub.resends() - resends_before;
  if (pub.bad_commands() != 0) {
    throw Failure(std::to_string(pub.bad_commands()) + " answers did not decode");
  }
}

void RunMemq(int warmup, int n, const Paths& p, Row* row) {
  ::lcm::LCM lcm("memq://");
  if (!lcm.good()) throw Failure("memq:// did not start");
  steerfeel::control::ControllerParams cp;
  cp.feel = steerfeel::config::LoadFeelParams(p.params);
  cp.steering_ratio = 1.0;
  lcmio::FeelNodeCore core(cp, lcmio::FeelNodeOptions{});
  lcmio::FeelNode node(lcm, core, NowSeconds);  // answers inside the publisher's handle()
  Measure(lcm, warmup, n, 5.0, nullptr, row);
  if (core.counters().answered != warmup + n) {
    throw Failure("the feel node answered " + std::to_string(core.counters().answered) +
                  " states, not " + std::to_string(warmup + n));
  }
}

void RunTcpq(int warmup, int n, const Paths& p, const std::string& shim, const std::string& tag,
             Row* row) {
  Hub hub(p, shim, tag);
  Child node;
  StartFeelNode(node, p, hub.url(), {"--params", p.params}, tag);
  try {
    ::lcm::LCM lcm(hub.url());
    if (!lcm.good()) throw Failure(hub.url() + ": LCM did not start");
    Measure(lcm, warmup, n, 30.0, [&] { return !node.Exited() && !hub.child().Exited(); }, row);
  } catch (const Failure& e) {
    std::string why = ChildFailure(node, e.what());
    if (hub.child().Exited()) why = ChildFailure(hub.child(), why);
    throw Failure(why);
  }
  if (node.Exited()) throw Failure(ChildFailure(node, "the feel node ended during the run"));
  node.Stop();
}

struct Lockstep {
  bool ran = false;
  std::string error;
  std::string name;
  double duration_s = 0, wall_time_s = 0, real_time_factor = 0;
  double p50_s = 0, p99_s = 0, max_s = 0, resends = 0;
  bool passed = false;
};

double JsonNumber(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j.at(key).is_number()) {
    throw Failure(std::string("summary.json: no number ") + key);
  }
  return j.at(key).get<double>();
}

void RunLockstep(const Paths& p, Lockstep* out) {
  Hub hub(p, p.shim, "lockstep");
  Child node, plant;
  StartFeelNode(node, p, hub.url(), {"--scenario", p.scenario}, "lockstep");
  const std::string dir = p.work_dir + "/lockstep";
  plant.Start("steerfeel-plant-node",
              {p.plant_node, p.scenario, "-o", dir, "--lcm-url", hub.url(), "--lockstep",
               "--no-plots"},
              {}, p.work_dir + "/plant-node.log");
  if (!plant.WaitFor(600.0, [&] { return !node.Exited() && !hub.child().Exited(); })) {
    if (node.Exited()) throw Failure(ChildFailure(node, "the feel node ended during the run"));
    if (hub.child().Exited()) {
      throw Failure(ChildFailure(hub.child(), "the hub ended during the run"));
    }
    throw Failure(ChildFailure(plant, g_stop ? "interrupted" : "the plant node ran over 600 s"));
  }
  const int st = plant.status();
  std::ifstream runs(dir + "/runs.json");
  if (!runs) {
    throw Failure(ChildFailure(plant, "no " + dir + "/runs.json (" + DescribeStatus(st) + ")"));
  }
  const nlohmann::json rj = nlohmann::json::parse(runs);
  out->name = rj.at("runs").at(0).get<std::string>();
  std::ifstream sf(dir + "/" + out->name + "/summary.json");
  if (!sf) throw Failure("no " + dir + "/" + out->name + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(sf);
  out->duration_s = JsonNumber(s, "duration_s");
  out->wall_time_s = JsonNumber(s, "wall_time_s");
  out->real_time_factor = JsonNumber(s, "real_time_factor");
  out->passed = s.at("passed").get<bool>();
  const nlohmann::json& link = s.at("link");
  out->p50_s = JsonNumber(link, "latency_p50_s");
  out->p99_s = JsonNumber(link, "latency_p99_s");
  out->max_s = JsonNumber(link, "latency_max_s");
  out->resends = JsonNumber(link, "resends");
  out->ran = true;
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    out->error = ChildFailure(plant, "steerfeel-plant-node: " + DescribeStatus(st));
  } else if (node.Exited()) {
    out->error = ChildFailure(node, "the feel node ended during the run");
  }
  node.Stop();
}

double Percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size()))) - 1;
  return sorted[std::min(k, sorted.size() - 1)];
}

/// Removes the temporary folder unless kept.
struct WorkDir {
  std::string path;
  bool keep = false;
  ~WorkDir() {
    if (path.empty()) return;
    if (keep) {
      std::fprintf(stderr, "bench_lcm_roundtrip: logs and the lockstep run kept in %s\n",
                   path.c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
    if (ec) {
      std::fprintf(stderr, "bench_lcm_roundtrip: remove %s: %s\n", path.c_str(),
                   ec.message().c_str());
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("Round trip rig state -> feedback command through the feel node over LCM\n"
               "(memq:// in one process; tcpq:// through LCM's Java hub with and without the\n"
               "TCP_NODELAY shim) and the real-time factor of a lockstep plant-node run.",
               "bench_lcm_roundtrip");
  int messages = 20000, warmup = 500, no_shim_messages = 300;
  bool skip_memq = false, skip_tcpq = false, skip_no_shim = false, skip_lockstep = false;
  Paths paths;
  if (const char* j = std::getenv("STEERFEEL_JAVA")) paths.java = j;
  if (const char* j = std::getenv("LCM_JAR")) paths.lcm_jar = j;
  WorkDir work;
  cli.add_option("--messages", messages, "measured round trips per run (default 20000)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--warmup", warmup, "round trips before measuring (default 500)")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--no-shim-messages", no_shim_messages,
                 "measured round trips through the hub without the shim (default 300; 0 skips)")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("--skip-memq", skip_memq, "skip (a) memq:// in one process");
  cli.add_flag("--skip-tcpq", skip_tcpq, "skip (b) tcpq:// through the hub with the shim");
  cli.add_flag("--skip-no-shim", skip_no_shim, "skip (c) tcpq:// through the hub without it");
  cli.add_flag("--skip-lockstep", skip_lockstep, "skip (d) the lockstep plant-node run");
  cli.add_option("--params", paths.params,
                 "feel parameters of (a)-(c) (default config/feel/thesis.yaml)")
      ->check(CLI::ExistingFile);
  cli.add_option("--scenario", paths.scenario,
                 "scenario of (d) (default scenarios/thesis/ramp_steer_60kmh.yaml)")
      ->check(CLI::ExistingFile);
  cli.add_flag("--keep", work.keep, "keep the temporary folder (logs, the lockstep run)");
  cli.footer("Environment: STEERFEEL_JAVA (default java), LCM_JAR (default\n"
             "/usr/share/java/lcm.jar).\n"
             "Exit status: 0 every run succeeded, 1 one failed, 2 bad usage.");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  if (no_shim_messages == 0) skip_no_shim = true;

  struct sigaction sa {};
  sa.sa_handler = OnStop;
  if (sigemptyset(&sa.sa_mask) != 0 || sigaction(SIGINT, &sa, nullptr) != 0 ||
      sigaction(SIGTERM, &sa, nullptr) != 0 || signal(SIGPIPE, SIG_IGN) == SIG_ERR) {
    std::perror("bench_lcm_roundtrip: sigaction");
    return 1;
  }
  char tmpl[] = "/tmp/steerfeel-lcm-bench-XXXXXX";
  if (!mkdtemp(tmpl)) {
    std::perror("bench_lcm_roundtrip: mkdtemp");
    return 1;
  }
  work.path = paths.work_dir = tmpl;

  std::vector<Row> rows;
  auto run = [&](const std::string& transport, const std::function<void(Row*)>& f) {
    Row row;
    row.transport = transport;
    std::fprintf(stderr, "bench_lcm_roundtrip: %s ...\n", transport.c_str());
    try {
      if (g_stop) throw Failure("interrupted");
      f(&row);
    } catch (const std::exception& e) {
      row.error = e.what();
      std::fprintf(stderr, "bench_lcm_roundtrip: %s FAILED: %s\n", transport.c_str(), e.what());
    }
    rows.push_back(std::move(row));
  };
  if (!skip_memq) {
    run("memq:// one process", [&](Row* r) { RunMemq(warmup, messages, paths, r); });
  }
  if (!skip_tcpq) {
    run("tcpq:// hub + TCP_NODELAY shim", [&](Row* r) {
      RunTcpq(warmup, messages, paths, paths.shim, "shim", r);
    });
  }
  if (!skip_no_shim) {
    run("tcpq:// hub without the shim", [&](Row* r) {
      RunTcpq(std::min(warmup, 20), no_shim_messages, paths, "", "no-shim", r);
    });
  }
  Lockstep ls;
  if (!skip_lockstep && !g_stop) {
    std::fprintf(stderr, "bench_lcm_roundtrip: lockstep plant node ...\n");
    try {
      RunLockstep(paths, &ls);
    } catch (const std::exception& e) {
      ls.error = e.what();
    }
    if (!ls.error.empty()) {
      std::fprintf(stderr, "bench_lcm_roundtrip: lockstep FAILED: %s\n", ls.error.c_str());
    }
  }

  bool ok = true;
  std::printf("%-32s %7s %10s %10s %10s\n", "transport", "n", "p50_us", "p99_us", "max_us");
  for (Row& r : rows) {
    if (!r.error.empty()) {
      ok = false;
      std::printf("%-32s FAILED (see stderr)\n", r.transport.c_str());
      continue;
    }
    std::sort(r.round_trips_s.begin(), r.round_trips_s.end());
    std::printf("%-32s %7zu %10.1f %10.1f %10.1f", r.transport.c_str(), r.round_trips_s.size(),
                1e6 * Percentile(r.round_trips_s, 0.50), 1e6 * Percentile(r.round_trips_s, 0.99),
                1e6 * r.round_trips_s.back());
    if (r.resends != 0) std::printf("  (%lld resends)", static_cast<long long>(r.resends));
    std::printf("\n");
  }
  if (!skip_lockstep) {
    if (ls.ran) {
      std::printf("lockstep %s over tcpq:// hub + shim: %.1f s simulated in %.2f s wall, "
                  "real_time_factor %.2f, link latency p50 %.1f us p99 %.1f us max %.1f us, "
                  "resends %.0f, %s\n",
                  ls.name.c_str(), ls.duration_s, ls.wall_time_s, ls.real_time_factor,
                  1e6 * ls.p50_s, 1e6 * ls.p99_s, 1e6 * ls.max_s, ls.resends,
                  ls.passed ? "expectations passed" : "expectations FAILED");
    }
    if (!ls.error.empty()) {
      ok = false;
      std::printf("lockstep FAILED (see stderr)\n");
    }
  }
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) return 1;
  if (g_stop) return 1;
  return ok ? 0 : 1;
}
