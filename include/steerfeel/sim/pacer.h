#pragma once
// The pacer decides when the next controller tick may run. The library reads no clock: the
// default runs as fast as possible (steerfeel-sim); an app injects a real-time pacer
// (apps/realtime_pacer.h: clock_nanosleep with absolute deadlines) for SIL and HIL.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace steerfeel::sim {

class Pacer {
 public:
  virtual ~Pacer() = default;
  /// Blocks until controller tick `tick` (0, 1, 2, ...) may start. Returns true if the tick
  /// could not start on time: the previous tick's work ended after this tick's deadline (an
  /// overrun, a fault in real time).
  virtual bool WaitForTick(std::int64_t tick) = 0;
  /// Figures for summary.json (e.g. overruns, period error p50/p99/max), name -> value.
  virtual std::vector<std::pair<std::string, double>> Stats() const { return {}; }
};

/// No waiting: simulated time only.
class AsFastAsPossiblePacer final : public Pacer {
 public:
  bool WaitForTick(std::int64_t) override { return false; }
};

}  // namespace steerfeel::sim
