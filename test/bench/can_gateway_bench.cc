// bench_can_gateway: the gateway's latency from an LCM command to the CAN frame written
// (README "Performance", "CAN gateway"). Needs a CAN interface: run it through tools/vcan-vm,
//   tools/vcan-vm -- build-rel/test/bench/bench_can_gateway --gateway build-rel/apps/steerfeel-can-gateway
//
// It starts the gateway on IFACE with LCM udpm on the loopback, plays both actuators (FFB_Status
// every 1 ms, RACK_Status every 2 ms, made with the codec), and publishes one FEEDBACK_CMD per
// millisecond whose torque is unique (a triangle in 0.004 N m steps, inside the slew limit).
// Latency = the kernel's receive time of the first FFB_TorqueCmd carrying that torque (a raw
// socket on the same bus; CLOCK_REALTIME) - the time just before the publish (CLOCK_REALTIME).
// It includes the wait for the gateway's next 1 ms send slot (0..1 ms, uniform), which a
// cyclic protocol always has. A command overtaken by the next one inside the same slot is never
// sent: counted as "superseded". Prints p50/p99/max in microseconds.
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "steerfeel/can/codec.h"
#include "steerfeel/can/e2e.h"
#include "steerfeel/can/socketcan.h"
#include "steerfeel/lcm/messages.h"

extern char** environ;

namespace {

using namespace steerfeel;

double Realtime() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

can::CanFrame Make(const can::FrameSpec& s, const std::uint8_t* d) {
  can::CanFrame f;
  f.id = s.frame_id;
  f.len = s.dlc;
  std::copy(d, d + s.dlc, f.data);
  return f;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("Gateway latency: LCM command -> CAN frame (run inside tools/vcan-vm)");
  std::string gateway, iface = "vbench0", url = "udpm://239.255.76.67:7667?ttl=0";
  int samples = 5000;
  cli.add_option("--gateway", gateway, "steerfeel-can-gateway")->required();
  cli.add_option("--iface", iface, "vcan interface to create and use (vbench0)");
  cli.add_option("--lcm-url", url, "LCM URL");
  cli.add_option("--samples", samples, "commands to time (5000)");
  CLI11_PARSE(cli, argc, argv);

  std::system(("ip link del dev " + iface + " 2>/dev/null; ip link add dev " + iface +
               " type vcan && ip link set up " + iface +
               " && ip link set lo multicast on && (ip route add 224.0.0.0/4 dev lo 2>/dev/null;"
               " true)").c_str());
  std::vector<std::string> args = {gateway, "--iface", iface, "--lcm-url", url};
  std::vector<char*> av;
  for (auto& a : args) av.push_back(a.data());
  av.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, av[0], nullptr, nullptr, av.data(), environ) != 0) {
    std::fprintf(stderr, "cannot start %s\n", gateway.c_str());
    return 1;
  }
  int rc = 0;
  {
    ::lcm::LCM lcm(url);
    can::SocketCan::Options o;
    o.iface = iface;
    o.filters = {{can::FfbTorqueCmd::kSpec.frame_id, 0x7FF, false}};
    can::SocketCan rx(o);
    can::SocketCan::Options ot;
    ot.iface = iface;
    can::SocketCan tx(ot);
    std::map<long, double> sent;  // torque in 0.001 N m -> publish time
    std::vector<double> lat_us;
    long superseded = 0, published = 0;
    std::uint8_t buf[8];
    can::AliveCounter cf, cr;
    const double t0 = Realtime();
    std::string enc;
    for (long k = 0; lat_us.size() < static_cast<std::size_t>(samples); ++k) {
      const double now = Realtime();
      if (now - t0 > 600.0) break;
      can::FfbStatus fs;
      if (can::Encode(fs, cf.Next(), buf).ok()) tx.Send(Make(can::FfbStatus::kSpec, buf), 0.001);
      if (k % 2 == 0) {
        can::RackStatus rs;
        if (can::Encode(rs, cr.Next(), buf).ok())
          tx.Send(Make(can::RackStatus::kSpec, buf), 0.001);
      }
      // Triangle 0 -> 2 -> -2 -> 0 N m in 0.004 N m steps: unique within 1000 commands.
      const long phase = k % 2000;
      const long milli = phase < 500 ? phase * 4 : (phase < 1500 ? (1000 - phase) * 4
                                                                : (phase - 2000) * 4);
      steerfeel::feedback_cmd_t m{};
      m.sequence = k + 1;
      m.answers_sequence = k + 1;
      m.torque_ref_Nm = static_cast<double>(milli) * 1e-3;
      lcmio::Encode(m, &enc);
      const double pub = Realtime();
      lcm.publish(lcmio::kFeedbackCmdChannel, enc.data(), static_cast<unsigned>(enc.size()));
      // Warm-up 1 s (the gateway's fade-in after start), then time every command.
      if (pub - t0 > 1.0) {
        auto it = sent.find(milli);
        if (it != sent.end()) ++superseded;  // its last use never came back
        sent[milli] = pub;
        ++published;
      }
      // Drain the bus until the next millisecond.
      const double next = t0 + static_cast<double>(k + 1) * 1e-3;
      can::CanFrame f;
      while (Realtime() < next) {
        if (rx.Receive(&f, std::max(0.0, next - Realtime())) != can::SocketCan::Result::kOk)
          continue;
        can::FfbTorqueCmd c;
        if (!can::Decode(f.data, f.len, &c).ok() || !c.enable) continue;
        const long key = std::lround(c.torque_setpoint_Nm * 1e3);
        auto it = sent.find(key);
        if (it == sent.end()) continue;
        lat_us.push_back((f.time_s - it->second) * 1e6);
        sent.erase(it);
      }
    }
    superseded += static_cast<long>(sent.size());
    if (lat_us.empty()) {
      std::fprintf(stderr, "no command came back as a frame\n");
      rc = 1;
    } else {
      std::printf("gateway latency LCM command -> FFB_TorqueCmd on the bus: %zu samples, "
                  "p50 %.0f us, p99 %.0f us, max %.0f us (%ld of %ld commands superseded "
                  "within a send slot)\n",
                  lat_us.size(), Quantile(lat_us, 0.5), Quantile(lat_us, 0.99),
                  *std::max_element(lat_us.begin(), lat_us.end()), superseded, published);
    }
  }
  kill(pid, SIGTERM);
  int st = 0;
  waitpid(pid, &st, 0);
  std::system(("ip link del dev " + iface).c_str());
  return rc;
}
