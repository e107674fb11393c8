// Reads an LCM log with LCM's own C library (lcm::LogFile, what lcm-logplayer uses) and prints
// "events N" and the count per channel; exit 1 if the file cannot be opened. For
// log_decode_test.py: a log steerfeel wrote must be one LCM's tools read to the end.
#include <cstdio>
#include <map>
#include <string>

#include <lcm/lcm-cpp.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lcm_logfile_count LOG\n");
    return 2;
  }
  lcm::LogFile log(argv[1], "r");
  if (!log.good()) {
    std::fprintf(stderr, "lcm_logfile_count: %s: cannot open\n", argv[1]);
    return 1;
  }
  long long n = 0;
  std::map<std::string, long long> per_channel;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    ++n;
    ++per_channel[e->channel];
  }
  std::printf("events %lld\n", n);
  for (const auto& [channel, count] : per_channel) std::printf("%s %lld\n", channel.c_str(), count);
  return std::fflush(stdout) == 0 ? 0 : 1;
}
