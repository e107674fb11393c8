#include "steerfeel/lcm/event_log.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace steerfeel::lcmio {
namespace {

constexpr std::uint32_t kSync = 0xEDA1DA01u;
// Bounds a reader accepts (LCM's own reader refuses channels longer than 1000 bytes).
constexpr std::int32_t kMaxChannel = 1000;
constexpr std::int32_t kMaxData = 256 * 1024 * 1024;

void PutBE(std::uint64_t v, int bytes, unsigned char* p) {
  for (int i = bytes - 1; i >= 0; --i) {
    p[i] = static_cast<unsigned char>(v & 0xffu);
    v >>= 8;
  }
}

std::uint64_t GetBE(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

std::string Why() { return std::strerror(errno); }

}  // namespace

EventLogWriter::EventLogWriter(std::string path) : path_(std::move(path)), partial_(path_ + ".partial") {
  f_ = std::fopen(partial_.c_str(), "wb");
  if (!f_) throw std::runtime_error(partial_ + ": cannot create the LCM log (" + Why() + ")");
}

EventLogWriter::~EventLogWriter() {
  if (f_) {
    std::fclose(f_);
    std::remove(partial_.c_str());  // not closed: an unfinished log is not kept
  }
}

void EventLogWriter::Write(const std::string& channel, std::int64_t timestamp_us, const void* data,
                           std::size_t size) {
  if (!f_) throw std::runtime_error(path_ + ": LCM log already closed");
  if (channel.empty() || channel.size() > static_cast<std::size_t>(kMaxChannel) ||
      size > static_cast<std::size_t>(kMaxData)) {
    throw std::runtime_error(path_ + ": LCM log event on '" + channel + "' out of bounds");
  }
  unsigned char h[28];
  PutBE(kSync, 4, h);
  PutBE(static_cast<std::uint64_t>(next_event_), 8, h + 4);
  PutBE(static_cast<std::uint64_t>(timestamp_us), 8, h + 12);
  PutBE(channel.size(), 4, h + 20);
  PutBE(size, 4, h + 24);
  if (std::fwrite(h, 1, sizeof h, f_) != sizeof h ||
      std::fwrite(channel.data(), 1, channel.size(), f_) != channel.size() ||
      (size && std::fwrite(data, 1, size, f_) != size)) {
    throw std::runtime_error(partial_ + ": cannot write the LCM log (" + Why() + ")");
  }
  ++next_event_;
}

void EventLogWriter::Close() {
  if (!f_) return;
  std::FILE* f = f_;
  f_ = nullptr;
  const bool ok = std::fflush(f) == 0 && !std::ferror(f) && fsync(fileno(f)) == 0;
  const int e = errno;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(partial_.c_str());
    throw std::runtime_error(partial_ + ": cannot write the LCM log (" +
                             std::strerror(ok ? errno : e) + ")");
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const std::string why = Why();
    std::remove(partial_.c_str());
    throw std::runtime_error(path_ + ": cannot rename the LCM log into place (" + why + ")");
  }
}

EventLogReader::EventLogReader(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "rb");
  if (!f_) throw std::runtime_error(path + ": cannot open the LCM log (" + Why() + ")");
}

EventLogReader::~EventLogReader() {
  if (f_) std::fclose(f_);
}

std::optional<LogEvent> EventLogReader::Next() {
  unsigned char h[28];
  const std::size_t got = std::fread(h, 1, sizeof h, f_);
  if (got == 0 && std::feof(f_)) return std::nullopt;
  auto bad = [&](const std::string& what) {
    return std::runtime_error(path_ + ": byte " + std::to_string(offset_) + ": " + what);
  };
  if (got != sizeof h) {
    if (std::ferror(f_)) throw bad("cannot read (" + Why() + ")");
    throw bad("truncated event header (" + std::to_string(got) + " of 28 bytes)");
  }
  if (GetBE(h, 4) != kSync) throw bad("not an LCM log event (bad sync word)");
  LogEvent ev;
  ev.event_number = static_cast<std::int64_t>(GetBE(h + 4, 8));
  ev.timestamp_us = static_cast<std::int64_t>(GetBE(h + 12, 8));
  const auto clen = static_cast<std::int32_t>(GetBE(h + 20, 4));
  const auto dlen = static_cast<std::int32_t>(GetBE(h + 24, 4));
  if (clen <= 0 || clen > kMaxChannel) throw bad("channel length " + std::to_string(clen));
  if (dlen < 0 || dlen > kMaxData) throw bad("data length " + std::to_string(dlen));
  ev.channel.resize(static_cast<std::size_t>(clen));
  ev.data.resize(static_cast<std::size_t>(dlen));
  if (std::fread(ev.channel.data(), 1, ev.channel.size(), f_) != ev.channel.size() ||
      (dlen && std::fread(ev.data.data(), 1, ev.data.size(), f_) != ev.data.size())) {
    throw bad("truncated event (channel " + std::to_string(clen) + " + data " +
              std::to_string(dlen) + " bytes announced)");
  }
  offset_ += 28 + clen + dlen;
  return ev;
}

void WriteKeepingFirstError(EventLogWriter* log, std::string* error, const std::string& channel,
                            double time_s, const void* data, std::size_t size) noexcept {
  if (!log) return;
  try {
    log->Write(channel, std::llround(time_s * 1e6), data, size);
  } catch (const std::exception& e) {
    if (error->empty()) *error = e.what();
  }
}

}  // namespace steerfeel::lcmio
