#pragma once
// One per-tick record of the closed loop, its column table, and the sinks records go to:
//   Recording   in memory (tests, metrics on a whole run, a run.csv read back)
//   CsvSink     streamed to run.csv with bounded memory, whatever the run's duration
// (the LCM log of the LCM issue is one more sink). ReadRecordCsv turns a run.csv, or a
// measurement CSV with a subset of the columns, back into a Recording.

#include <array>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "steerfeel/feel/features.h"

namespace steerfeel::sim {

/// Columns of a record, in run.csv order. SI units, named in ColumnNames().
enum Column : std::size_t {
  kTime = 0,
  kSpeed,
  kWheelAngle,
  kWheelRate,
  kPinionRef,
  kPinionAngle,
  kRoadWheelAngle,
  kDriverTorque,
  kRefTorque,
  kActuatorTorque,
  kCoggingTorque,
  kYawRate,
  kLatAccel,
  kRackLoad,
  kFeelFirst,  // then one per feel feature
  kEstimatedTorque = kFeelFirst + feel::kFeatureCount,
  kCurveTorque,
  kEncoderRate,
  kPinionRate,
  kSideslip,
  kSlipFront,
  kX,
  kY,
  kHeading,
  kAligningTorque,
  kZeroTorqueShift,
  kStationaryCentre,
  kFeelStatus,
  kDriverPhase,
  kHealth,  // the health word of the tick (health.h), latched faults included
  kColumnCount
};

/// Column names (run.csv header), indexed by Column.
const std::array<std::string, kColumnCount>& ColumnNames();
/// Index of a column name; -1 if unknown.
int ColumnIndex(std::string_view name);

/// Where records go. Write() is called once per recorded tick with kColumnCount values;
/// it never throws (a sink that fails remembers it and reports it from Close()).
class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void Write(const double* row) = 0;
  /// Ends the stream. @throws std::runtime_error if anything was lost.
  virtual void Close() {}
};

/// A recorded run in memory: rows of kColumnCount doubles.
class Recording final : public RecordSink {
 public:
  void Reserve(std::size_t rows) { data_.reserve(rows * kColumnCount); }
  double* AppendRow() {
    data_.resize(data_.size() + kColumnCount);
    return data_.data() + data_.size() - kColumnCount;
  }
  void Write(const double* row) override { data_.insert(data_.end(), row, row + kColumnCount); }
  std::size_t rows() const { return data_.size() / kColumnCount; }
  double at(std::size_t row, std::size_t col) const { return data_[row * kColumnCount + col]; }
  void set(std::size_t row, std::size_t col, double v) { data_[row * kColumnCount + col] = v; }
  const double* row(std::size_t r) const { return data_.data() + r * kColumnCount; }
  /// Writes CSV (as CsvSink does). @throws std::runtime_error on I/O failure.
  void WriteCsv(const std::string& path) const;

 private:
  std::vector<double> data_;
};

/// Streams records to a CSV file with the header of ColumnNames(): written to PATH.partial and
/// renamed to PATH by Close() only when every byte was written, so a PATH that exists is
/// complete. A sink destroyed without Close() removes the partial.
///
/// In the background mode (the default) Write() only copies the row into one of two chunks of
/// kChunkRows rows; a writer thread formats and writes the other, so number formatting (the
/// bulk of a row's cost) leaves the simulation's thread. Memory is the two chunks and one text
/// buffer, whatever the run's length. The file's bytes are the same in both modes.
class CsvSink final : public RecordSink {
 public:
  static constexpr std::size_t kChunkRows = 4096;
  /// @throws std::runtime_error naming the path if it cannot be created.
  explicit CsvSink(std::string path, bool background = true);
  ~CsvSink() override;
  CsvSink(const CsvSink&) = delete;
  CsvSink& operator=(const CsvSink&) = delete;
  void Write(const double* row) override;
  /// @throws std::runtime_error naming the path and the failed call.
  void Close() override;
  std::size_t rows_written() const { return rows_; }

 private:
  void FormatRow(const double* row);  // into buf_, flushing it when full (writer side)
  void Flush();
  void Handoff();                     // simulation side: give the filled chunk to the writer
  void WriterLoop();
  void StopWriter();

  std::string path_, partial_;
  std::FILE* f_ = nullptr;
  std::vector<char> buf_;
  std::size_t used_ = 0;
  std::size_t rows_ = 0;
  bool failed_ = false;
  int errno_ = 0;
  // Background mode.
  bool background_ = false;
  std::vector<double> chunk_[2];
  int fill_ = 0;               // the chunk Write() fills
  std::size_t fill_rows_ = 0;
  std::mutex mu_;
  std::condition_variable cv_;
  int pending_ = -1;           // chunk handed to the writer, -1 when it is idle
  std::size_t pending_rows_ = 0;
  bool stop_ = false;
  std::thread writer_;
};

/// Writes `text` to PATH.partial, checks every write and the close, and renames it to PATH, so
/// a PATH that exists is complete (summary.json, curve.csv, scenario.resolved.yaml, runs.json).
/// @throws std::runtime_error "PATH: cannot write (...)"; nothing is left behind.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Appends one number as run.csv writes it (shortest text that reads back to the same
/// double). Returns the characters written; `out` needs room for 32.
std::size_t FormatNumber(double v, char* out);

/// Reads a CSV with a header (a run.csv, or a measurement with a subset of the columns, in
/// any order). Columns are matched by name; unknown columns are ignored, missing ones are NaN.
/// @throws std::runtime_error "FILE:LINE: column NAME: 'TEXT' is not a number", for a row with
/// the wrong number of fields, or for a file without any known column.
Recording ReadRecordCsv(const std::string& path);

}  // namespace steerfeel::sim
