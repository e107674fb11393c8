#include "steerfeel/lcm/logging_link.h"

#include <cmath>
#include <stdexcept>

#include "steerfeel/lcm/messages.h"

namespace steerfeel::lcmio {

LoggingLink::LoggingLink(std::unique_ptr<sim::Link> inner, EventLogWriter* writer)
    : inner_(std::move(inner)), writer_(writer) {
  if (!inner_) throw std::invalid_argument("LoggingLink: inner link is null");
  if (!writer_) throw std::invalid_argument("LoggingLink: event log writer is null");
}

template <class M>
void LoggingLink::Log(const char* channel, double time_s, const M& m) noexcept {
  if (!error_.empty()) return;
  try {
    // Simulated time: the log of a run is the same whatever the wall clock did.
    writer_->WriteMessage(channel, static_cast<std::int64_t>(std::llround(time_s * 1e6)), m);
  } catch (const std::exception& e) {
    error_ = e.what();
  }
}

void LoggingLink::SendFrame(const control::SensorFrame& frame) {
  last_frame_time_s_ = frame.time_s;
  // The vehicle state first, as the plant node publishes them (vehicle_state_t.lcm).
  Log(kVehicleStateChannel, frame.time_s, ToVehicleState(frame));
  Log(kRigStateChannel, frame.time_s, ToRigState(frame, /*lockstep=*/true));
  inner_->SendFrame(frame);
}

std::optional<control::ActuatorCommand> LoggingLink::ReceiveCommand() {
  std::optional<control::ActuatorCommand> cmd = inner_->ReceiveCommand();
  if (cmd) Log(kFeedbackCmdChannel, last_frame_time_s_, ToCommandMessage(*cmd));
  return cmd;
}

std::string LoggingLink::error() const {
  if (std::string why = inner_->error(); !why.empty()) return why;
  return error_;
}

std::vector<std::pair<std::string, double>> LoggingLink::Stats() const {
  std::vector<std::pair<std::string, double>> s = inner_->Stats();
  s.emplace_back("lcm_log_events", static_cast<double>(writer_->events()));
  return s;
}

}  // namespace steerfeel::lcmio
