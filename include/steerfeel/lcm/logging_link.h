#pragma once
// A link that records what crosses it into an LCM event log, for lcm-logplayer, lcm-spy,
// tools/lcm_decode.py and steerfeel-replay. It wraps another link (owned) and passes every
// call through unchanged, so a run with the logger is bitwise the run without it.
//
// What is written, in the order the plant side sees it:
//   SendFrame(f)      -> STEERFEEL_VEHICLE_STATE, then STEERFEEL_RIG_STATE (ToVehicleState,
//                        ToRigState with health 0 and PACING_LOCKSTEP)
//   ReceiveCommand()  -> STEERFEEL_FEEDBACK_CMD for each command the plant receives
// Timestamps are simulated time in microseconds, llround(time_s * 1e6): the frame's time_s for
// the states, and the time of the last frame sent (the tick the plant receives it at) for a
// command. Same run, same log, byte for byte.
//
// The writer is not owned: its owner Close()s it after a complete run (which renames the log
// into place) or destroys it unclosed (which leaves no log). A failed write never throws
// through the loop: it stops the logging and becomes error(), which ends the run.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "steerfeel/lcm/event_log.h"
#include "steerfeel/sim/link.h"

namespace steerfeel::lcmio {

class LoggingLink final : public sim::Link {
 public:
  /// @param inner the link that carries the loop (owned; not null).
  /// @param writer the log (not owned; must outlive this link; not null).
  /// @throws std::invalid_argument if either is null.
  LoggingLink(std::unique_ptr<sim::Link> inner, EventLogWriter* writer);

  void SendFrame(const control::SensorFrame& frame) override;
  std::optional<control::ActuatorCommand> ReceiveCommand() override;
  std::optional<control::SensorFrame> ReceiveFrame() override { return inner_->ReceiveFrame(); }
  void SendCommand(const control::ActuatorCommand& cmd) override { inner_->SendCommand(cmd); }

  bool remote_controller() const override { return inner_->remote_controller(); }
  const feel::FeelOutput& remote_feel_output() const override {
    return inner_->remote_feel_output();
  }
  int allowed_lag_periods() const override { return inner_->allowed_lag_periods(); }
  /// The inner link's error, else the log's first failed write.
  std::string error() const override;
  /// The inner link's figures plus lcm_log_events.
  std::vector<std::pair<std::string, double>> Stats() const override;

  const sim::Link& inner() const { return *inner_; }

 private:
  template <class M>
  void Log(const char* channel, double time_s, const M& m) noexcept;

  std::unique_ptr<sim::Link> inner_;
  EventLogWriter* writer_;
  double last_frame_time_s_ = 0.0;
  std::string error_;  // the first failed write; nothing is written after it
};

}  // namespace steerfeel::lcmio
