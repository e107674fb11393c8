#pragma once
// The link between the plant side and the controller: it carries sensor frames one way and
// actuator commands the other, once per controller period. The in-process link here can add
// a transport delay of N controller periods in each direction (`link: {delay_s: ...}`); the
// LCM link of the LCM issue is one more implementation of the same interface.
//
// Delay semantics: a frame sent in controller tick k is received in tick k + N, and so is a
// command; the loop's round trip grows by 2 N periods. Until the first message has crossed,
// Receive*() returns nothing (the link is filling: the plant holds its initial command).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "steerfeel/control/frames.h"
#include "steerfeel/feel/feel_model.h"
#include "steerfeel/sim/external_rig.h"

namespace steerfeel::sim {

class Link {
 public:
  virtual ~Link() = default;
  /// Plant side: send this period's frame; then receive the command that arrives now, if any.
  virtual void SendFrame(const control::SensorFrame& frame) = 0;
  virtual std::optional<control::ActuatorCommand> ReceiveCommand() = 0;
  /// Controller side: receive the frame that arrives now, if any; send its answer.
  virtual std::optional<control::SensorFrame> ReceiveFrame() = 0;
  virtual void SendCommand(const control::ActuatorCommand& cmd) = 0;

  // A link whose controller runs elsewhere (another process over LCM) says so here.
  /// The controller is remote: the loop does not call ReceiveFrame()/SendCommand(); the
  /// generator's output of the command last received comes from remote_feel_output().
  virtual bool remote_controller() const { return false; }
  /// The remote generator's output that came with the last command received.
  virtual const feel::FeelOutput& remote_feel_output() const { return no_feel_output_; }
  /// Commands answering frames this many periods older than the newest frame are on time
  /// (besides the link's own delay): 0 for the in-process link and lockstep, 1 for a remote
  /// controller in real time, whose answer may cross the next controller tick.
  virtual int allowed_lag_periods() const { return 0; }
  /// Set when the link can no longer carry the loop (the peer is gone in lockstep): the run
  /// ends with this error.
  virtual std::string error() const { return {}; }
  /// The link's own figures for summary.json (counters, latency), name -> value.
  virtual std::vector<std::pair<std::string, double>> Stats() const { return {}; }
  /// A link that also carries the rig's samples (HIL: the rig is outside, external_rig.h)
  /// returns them here; the loop then runs the vehicle alone. nullptr: the rig is simulated.
  virtual ExternalRig* external_rig() { return nullptr; }

 private:
  feel::FeelOutput no_feel_output_;
};

/// A fixed delay of `periods` sends: what is pushed in the k-th Push() comes out of the
/// (k + periods)-th Pop() call (each Push is followed by one Pop). No allocation after
/// construction.
template <class T>
class DelayLine {
 public:
  explicit DelayLine(int periods) : ring_(static_cast<std::size_t>(periods) + 1) {}
  void Push(const T& x) {
    ring_[head_] = x;
    head_ = (head_ + 1) % ring_.size();
    if (filled_ < ring_.size()) ++filled_;
    has_new_ = true;
  }
  /// The item due now, or nothing while the line is still filling (or nothing was pushed).
  std::optional<T> Pop() {
    if (!has_new_ || filled_ < ring_.size()) {
      has_new_ = false;
      return std::nullopt;
    }
    has_new_ = false;
    return ring_[head_];  // the oldest: pushed ring_.size() - 1 pushes ago
  }
  int periods() const { return static_cast<int>(ring_.size()) - 1; }

 private:
  std::vector<T> ring_;
  std::size_t head_ = 0;
  std::size_t filled_ = 0;
  bool has_new_ = false;
};

/// Frames and commands passed within one process, with an optional delay.
class InProcessLink final : public Link {
 public:
  /// @param delay_periods N >= 0 controller periods in each direction.
  explicit InProcessLink(int delay_periods = 0) : frames_(delay_periods), commands_(delay_periods) {}
  void SendFrame(const control::SensorFrame& f) override { frames_.Push(f); }
  std::optional<control::ActuatorCommand> ReceiveCommand() override { return commands_.Pop(); }
  std::optional<control::SensorFrame> ReceiveFrame() override { return frames_.Pop(); }
  void SendCommand(const control::ActuatorCommand& c) override { commands_.Push(c); }
  int delay_periods() const { return frames_.periods(); }

 private:
  DelayLine<control::SensorFrame> frames_;
  DelayLine<control::ActuatorCommand> commands_;
};

}  // namespace steerfeel::sim
