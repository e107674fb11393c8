#pragma once
// The pacer decides when the next controller tick may run. The library reads no clock: the
// default runs as fast as possible (steerfeel-sim); an app injects a real-time pacer
// (apps/common/realtime_pacer.h: clock_nanosleep with absolute deadlines) for SIL and HIL.

#include <cstdint>

namespace steerfeel::sim {

class Pacer {
 public:
  virtual ~Pacer() = default;
  /// Blocks until controller tick `tick` (0, 1, 2, ...) may start. Returns true if the tick
  /// starts late: its deadline had passed by more than the pacer's tolerance (an overrun).
  virtual bool WaitForTick(std::int64_t tick) = 0;
};

/// No waiting: simulated time only.
class AsFastAsPossiblePacer final : public Pacer {
 public:
  bool WaitForTick(std::int64_t) override { return false; }
};

}  // namespace steerfeel::sim
