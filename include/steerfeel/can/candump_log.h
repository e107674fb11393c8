#pragma once
// candump's log format (can-utils `candump -L` / `candump -l`, read by canplayer and
// `log2asc`), one frame per line:
//   (1436509052.249713) vcan0 123#DEADBEEF          classic, 11-bit id (3 hex digits)
//   (1436509052.249713) vcan0 12345678#00FF          29-bit id (8 hex digits)
//   (1436509052.249713) vcan0 123#R                  remote request (optional DLC digit: #R5)
//   (1436509052.249713) vcan0 123##5DEADBEEF         CAN FD: '##', one flags nibble (1 BRS,
//                                                    2 ESI, 4 FDF: set by Linux >= 5.14 on
//                                                    every FD frame, so always written; older
//                                                    logs without it read the same), the data
//   (1436509052.249713) vcan0 20000040#0000000000000000  error frame (CAN_ERR_FLAG in the id)
// Data bytes as two upper-case hex digits each (the reader also takes lower case and candump's
// optional '.' separators). The writer writes PATH.partial and renames it to PATH in Close()
// only if every write succeeded (a writer destroyed without Close() removes the partial file).

#include <cstdio>
#include <optional>
#include <string>

#include "steerfeel/can/socketcan.h"

namespace steerfeel::can {

/// One line of a candump log.
struct CandumpRecord {
  double time_s = 0.0;
  std::string iface;
  CanFrame frame;
};

/// The frame part of a line ("123#DEADBEEF").
std::string FormatCandumpFrame(const CanFrame& frame);
/// A whole line without the newline ("(1436509052.249713) vcan0 123#DEADBEEF").
std::string FormatCandumpLine(double time_s, const std::string& iface, const CanFrame& frame);
/// Parses one line. False (and *error says which part and why) for a malformed line.
bool ParseCandumpLine(const std::string& line, CandumpRecord* record, std::string* error);

class CandumpLogWriter {
 public:
  /// Opens PATH.partial. @throws std::runtime_error naming the file.
  explicit CandumpLogWriter(std::string path);
  ~CandumpLogWriter();
  CandumpLogWriter(const CandumpLogWriter&) = delete;
  CandumpLogWriter& operator=(const CandumpLogWriter&) = delete;

  /// Appends one line. @throws std::runtime_error on a failed write.
  void Write(double time_s, const std::string& iface, const CanFrame& frame);
  /// Flushes, syncs, renames PATH.partial to PATH. @throws std::runtime_error.
  void Close();
  long long lines() const { return lines_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_, partial_;
  std::FILE* f_ = nullptr;
  long long lines_ = 0;
};

class CandumpLogReader {
 public:
  /// @throws std::runtime_error if the file cannot be opened.
  explicit CandumpLogReader(const std::string& path);
  ~CandumpLogReader();
  CandumpLogReader(const CandumpLogReader&) = delete;
  CandumpLogReader& operator=(const CandumpLogReader&) = delete;

  /// The next record (blank lines skipped), or nothing at the end. @throws std::runtime_error
  /// naming the file, the line number and what is wrong for a malformed line.
  std::optional<CandumpRecord> Next();
  long long line() const { return line_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  long long line_ = 0;
};

}  // namespace steerfeel::can
