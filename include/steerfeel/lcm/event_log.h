#pragma once
// LCM event logs: the file format lcm-logger writes and lcm-logplayer reads (LCM's
// eventlog.c; every integer big-endian):
//   per event: u32 sync 0xEDA1DA01, i64 event number, i64 timestamp [us],
//              i32 channel length, i32 data length, channel bytes, data bytes.
// Written here with checked writes: the log goes to PATH.partial and is renamed to PATH by
// Close() only if every write succeeded; a writer destroyed without Close() removes it.
// Read back with a checked reader (a truncated last event is an error naming the offset).

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace steerfeel::lcmio {

struct LogEvent {
  std::int64_t event_number = 0;
  std::int64_t timestamp_us = 0;  // receive (or, for simulated runs, simulated) time [us]
  std::string channel;
  std::string data;
};

class EventLogWriter {
 public:
  /// Opens PATH.partial for writing. @throws std::runtime_error naming the file.
  explicit EventLogWriter(std::string path);
  ~EventLogWriter();
  EventLogWriter(const EventLogWriter&) = delete;
  EventLogWriter& operator=(const EventLogWriter&) = delete;

  /// Appends one event (numbered 0, 1, ...). @throws std::runtime_error on a failed write.
  void Write(const std::string& channel, std::int64_t timestamp_us, const void* data,
             std::size_t size);
  /// Encodes an LCM message and appends it.
  template <class M>
  void WriteMessage(const std::string& channel, std::int64_t timestamp_us, const M& m) {
    buf_.resize(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(buf_.data(), 0, static_cast<int>(buf_.size()));
    Write(channel, timestamp_us, buf_.data(), buf_.size());
  }
  /// Flushes, syncs and renames PATH.partial to PATH. @throws std::runtime_error.
  void Close();
  std::int64_t events() const { return next_event_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_, partial_;
  std::FILE* f_ = nullptr;
  std::int64_t next_event_ = 0;
  std::string buf_;
};

/// For a link or node whose log must not stop the loop: writes one event to `log` (nothing if
/// null); a failed write is kept in *error if it is empty (the first error wins), not thrown.
void WriteKeepingFirstError(EventLogWriter* log, std::string* error, const std::string& channel,
                            double time_s, const void* data, std::size_t size) noexcept;

class EventLogReader {
 public:
  /// @throws std::runtime_error if the file cannot be opened.
  explicit EventLogReader(const std::string& path);
  ~EventLogReader();
  EventLogReader(const EventLogReader&) = delete;
  EventLogReader& operator=(const EventLogReader&) = delete;

  /// The next event, or nothing at the end of the file. @throws std::runtime_error naming
  /// the file and byte offset for a bad sync word or a truncated event.
  std::optional<LogEvent> Next();
  /// Byte offset of the next event (after Next() returned one: just past it).
  long long offset() const { return offset_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  long long offset_ = 0;
};

}  // namespace steerfeel::lcmio
