// can_transport_peer: the SocketCAN transport facing can-utils (test/can/transport_peer_test.py).
//   can_transport_peer send IFACE FRAME...        sends each candump frame string ("123#00FF")
//   can_transport_peer recv IFACE N TIMEOUT_S     prints "ready", then the next N data frames as
//                                                 candump frame strings, then one "stats ..." line
// Exit 0 on success; 1 with a message on stderr otherwise.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "steerfeel/can/candump_log.h"
#include "steerfeel/can/socketcan.h"

using steerfeel::can::CandumpRecord;
using steerfeel::can::SocketCan;

int main(int argc, char** argv) {
  try {
    if (argc < 3) {
      std::fprintf(stderr, "usage: %s send IFACE FRAME... | recv IFACE N TIMEOUT_S\n", argv[0]);
      return 2;
    }
    const std::string mode = argv[1];
    SocketCan::Options o;
    o.iface = argv[2];
    o.fd = true;
    SocketCan s(o);
    if (mode == "send") {
      for (int i = 3; i < argc; ++i) {
        CandumpRecord r;
        std::string error;
        if (!steerfeel::can::ParseCandumpLine(std::string("(0.0) x ") + argv[i], &r, &error)) {
          std::fprintf(stderr, "bad frame '%s': %s\n", argv[i], error.c_str());
          return 1;
        }
        if (s.Send(r.frame, 1.0) != SocketCan::Result::kOk) {
          std::fprintf(stderr, "send '%s' failed: %s\n", argv[i], s.last_error().c_str());
          return 1;
        }
      }
      return 0;
    }
    if (mode == "recv" && argc == 5) {
      const int n = std::atoi(argv[3]);
      const double timeout_s = std::atof(argv[4]);
      std::printf("ready\n");
      std::fflush(stdout);
      for (int i = 0; i < n; ++i) {
        steerfeel::can::CanFrame f;
        const SocketCan::Result r = s.Receive(&f, timeout_s);
        if (r != SocketCan::Result::kOk) {
          std::fprintf(stderr, "frame %d of %d: not received (%s)\n", i + 1, n,
                       s.last_error().c_str());
          return 1;
        }
        std::printf("%s\n", steerfeel::can::FormatCandumpFrame(f).c_str());
      }
      const auto& st = s.stats();
      std::printf("stats rx_frames=%llu error_frames=%llu bus_off=%llu controller_problems=%llu\n",
                  static_cast<unsigned long long>(st.rx_frames),
                  static_cast<unsigned long long>(st.error_frames),
                  static_cast<unsigned long long>(st.bus_off),
                  static_cast<unsigned long long>(st.controller_problems));
      return 0;
    }
    std::fprintf(stderr, "%s: unknown mode '%s'\n", argv[0], mode.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_transport_peer: %s\n", e.what());
    return 1;
  }
}
