#pragma once
// SocketCAN transport: one raw PF_CAN socket bound to one interface (can0, vcan0, ...).
//
// - classic and CAN FD frames (FD needs Options::fd and an FD-capable interface: vcan is);
// - kernel receive filters (CAN_RAW_FILTER, id/mask as candump's `id:mask`);
// - kernel receive timestamps (SO_TIMESTAMPNS, CLOCK_REALTIME, as candump shows them);
// - non-blocking I/O: Send and Receive wait at most their timeout (poll), never block;
// - error frames (CAN_ERR_FLAG) are received, classified and counted, never returned as data:
//   bus-off, restarted, controller problems, protocol violations, transceiver, no ACK, lost
//   arbitration, bus error;
// - when the interface goes down (ENETDOWN) or disappears (ENODEV) the socket is closed and
//   reopened by itself, at most every Options::reconnect_interval_s, once the interface exists
//   and is up again; Stats() counts the reconnects. No frame is sent while it is down (Send
//   says kDown), so the caller can hold its state and the safety stage can time out.
//
// Not thread-safe; one owner. Time is read from the kernel's timestamps only; the timeouts use
// poll's own clock (they are waits, not model time).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace steerfeel::can {

/// One CAN frame as the transport and the logs see it.
struct CanFrame {
  std::uint32_t id = 0;          // 11-bit (standard) or 29-bit (extended) identifier, no flags
  bool extended = false;         // 29-bit identifier
  bool fd = false;               // CAN FD frame (len up to 64)
  bool brs = false;              // FD: bit-rate switch
  bool esi = false;              // FD: error-state indicator
  bool rtr = false;              // classic remote-transmission request (no data)
  bool error = false;            // error frame (id = CAN_ERR_* class bits, data = details)
  std::uint8_t len = 0;          // data length in bytes (0..8 classic, 0..64 FD)
  std::uint8_t data[64] = {};
  double time_s = 0.0;           // receive timestamp (kernel, CLOCK_REALTIME) or log time
};

/// Error-frame and I/O counters of one transport (reported in STATUS by the gateway).
struct CanStats {
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_frames = 0;              // data frames returned by Receive
  std::uint64_t tx_timeouts = 0;            // Send found no room within its timeout
  std::uint64_t tx_errors = 0;              // Send failed otherwise (ENOBUFS, EIO, ...)
  std::uint64_t rx_errors = 0;              // recvmsg failed (other than down)
  std::uint64_t error_frames = 0;           // every error frame received
  std::uint64_t bus_off = 0;                // CAN_ERR_BUSOFF
  std::uint64_t restarted = 0;              // CAN_ERR_RESTARTED
  std::uint64_t controller_problems = 0;    // CAN_ERR_CRTL
  std::uint64_t protocol_violations = 0;    // CAN_ERR_PROT
  std::uint64_t transceiver_errors = 0;     // CAN_ERR_TRX
  std::uint64_t no_ack = 0;                 // CAN_ERR_ACK
  std::uint64_t lost_arbitration = 0;       // CAN_ERR_LOSTARB
  std::uint64_t bus_errors = 0;             // CAN_ERR_BUSERROR
  std::uint64_t rx_dropped = 0;             // frames the kernel dropped for a full receive
                                            // queue (SO_RXQ_OVFL): lost before we read them;
                                            // known with the next frame that is queued
  std::uint64_t interface_down = 0;         // times the interface was found down or gone
  std::uint64_t reconnects = 0;             // successful reopen after a down
};

/// One receive filter: a frame passes when (frame_id & mask) == (id & mask), as candump's
/// `id:mask`. `extended` selects 29-bit matching (the EFF flag is part of the match).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
};

class SocketCan {
 public:
  struct Options {
    std::string iface;                 // e.g. "can0", "vcan0"
    bool fd = false;                   // enable CAN FD frames (CAN_RAW_FD_FRAMES)
    std::vector<CanFilter> filters;    // empty = receive every data frame
    bool receive_own = false;          // see our own sent frames (CAN_RAW_RECV_OWN_MSGS)
    double reconnect_interval_s = 0.1; // while down: how often to try to reopen
    int receive_buffer_bytes = 1 << 20; // SO_RCVBUF(FORCE): room for bursts after a late turn
  };

  enum class Result { kOk, kTimeout, kDown, kError };

  /// Opens and binds the socket. @throws std::runtime_error naming the interface and the
  /// system error (no such interface, no CAN support in this kernel, ...).
  explicit SocketCan(Options options);
  ~SocketCan();
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;

  /// Writes one frame, waiting at most timeout_s for room in the socket's queue.
  /// kDown: the interface is down or gone (nothing sent; reconnect is attempted).
  /// kError: the frame is invalid (len > 8 classic / > 64 FD, FD without Options::fd, id out
  /// of range) or the write failed; last_error() says why.
  Result Send(const CanFrame& frame, double timeout_s);

  /// Waits at most timeout_s for the next data frame (error frames are counted and skipped
  /// within the same wait). kDown while the interface is down (reconnect attempted).
  Result Receive(CanFrame* frame, double timeout_s);

  /// The socket's file descriptor for the caller's own poll (-1 while down).
  int fd() const { return fd_; }
  bool up() const { return fd_ >= 0; }
  /// Attempts a reopen now if down (rate-limited by reconnect_interval_s). True when up.
  bool EnsureOpen();

  const CanStats& stats() const { return stats_; }
  const std::string& last_error() const { return last_error_; }
  const Options& options() const { return options_; }

 private:
  bool Open(std::string* error);
  void Close();
  void MarkDown(int err);
  void CountErrorFrame(const CanFrame& f);

  Options options_;
  int fd_ = -1;
  CanStats stats_;
  std::string last_error_;
  double last_attempt_s_ = -1e300;  // monotonic time of the last reopen attempt
  std::uint64_t dropped_base_ = 0;  // rx_dropped of the sockets before this one
};

/// Decodes an error frame's class bits into a short text ("bus-off", "controller problem
/// (rx overflow)", ...), for logs and the monitor.
std::string DescribeErrorFrame(const CanFrame& frame);

}  // namespace steerfeel::can
