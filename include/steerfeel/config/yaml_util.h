#pragma once
// Helpers for reading YAML parameter files into plain structs with errors that name the file,
// the line, the field, its value and the rule. Part of the config layer (yaml-cpp), never feel
// or plant.

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace steerfeel::config {

/// Thrown for any problem in a parameter or scenario file.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The largest YAML file LoadYamlFile reads.
inline constexpr std::uintmax_t kMaxYamlFileBytes = 64ull * 1024 * 1024;

/// Refuses, before anything is opened, a path that is missing, a folder ("is a folder, not a
/// file"), a device, FIFO or socket ("is not a regular file"), or (max_bytes > 0) a file larger
/// than max_bytes ("is N bytes, more than the 64 MiB limit for <kind>"). Symlinks are followed.
/// @throws ConfigError naming the path.
void CheckRegularFile(const std::string& path, std::uintmax_t max_bytes = 0,
                      const std::string& kind = "a file");

/// Refuses a map anywhere under `n` with a repeated key (yaml-cpp keeps both entries and its
/// lookups find the first): "ORIGIN:LINE: PATH.KEY: key 'KEY' given twice, at line L1 and line
/// L2". `path` is the dotted path of `n` itself. @throws ConfigError.
void RejectDuplicateKeys(const std::string& origin, const YAML::Node& n,
                         const std::string& path = "");

/// Loads a YAML file: a regular file of at most kMaxYamlFileBytes; a map with a repeated key is
/// refused ("FILE:LINE: a.b: key 'b' given twice, at line L1 and line L2").
/// @throws ConfigError "FILE: cannot open" / "FILE:LINE: parse error ...".
YAML::Node LoadYamlFile(const std::string& path);

enum class NumberParse { kOk, kNotANumber, kOutOfRange };

/// Parses the whole of `text` as a finite decimal number (an optional sign, digits, a point, an
/// exponent: std::from_chars, no hexadecimal, no "inf"/"nan", no surrounding or trailing text).
/// Sets `value` only on kOk.
NumberParse ParseStrictDouble(std::string_view text, double& value);
/// Parses the whole of `text` as a decimal int (an optional sign and digits only).
NumberParse ParseStrictInt(std::string_view text, int& value);

/// A map node being read: remembers the file and the dotted path for messages, records which
/// keys were read, and Finish() rejects every key that was not (unknown keys are errors).
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string file, std::string path);

  bool Has(const std::string& key) const;
  /// Reads a finite double if present (keeps `value` otherwise).
  void Read(const std::string& key, double& value);
  void Read(const std::string& key, int& value);
  void Read(const std::string& key, bool& value);
  void Read(const std::string& key, std::string& value);
  void Read(const std::string& key, std::vector<double>& value);
  template <std::size_t N>
  void ReadArray(const std::string& key, std::array<double, N>& value) {
    if (!Has(key)) return;
    std::vector<double> v;
    Read(key, v);
    if (v.size() != N) Fail(key, Child(key), "must have " + std::to_string(N) + " elements");
    for (std::size_t i = 0; i < N; ++i) value[i] = v[i];
  }
  /// `n` (a node under `key`, e.g. an element of its list) as a finite number, strictly (see
  /// ParseStrictDouble). @throws ConfigError naming the file, line, field, value and rule.
  double NumberIn(const std::string& key, const YAML::Node& n) const;
  /// Marks a key as read (for keys the caller parses itself).
  void MarkRead(const std::string& key) { read_.push_back(key); }
  /// A nested map (marks the key as read).
  MapReader Sub(const std::string& key);
  /// @throws ConfigError naming every key that was not read.
  void Finish() const;
  /// As Finish(), and the message also names the entries of `known` (the map's valid keys)
  /// closest to the unknown key: "FILE:LINE: column.dampin: unknown key (closest:
  /// column.damping_Nms_per_rad, ...)".
  void Finish(const std::vector<std::string>& known) const;

  [[noreturn]] void Fail(const std::string& key, const YAML::Node& n, const std::string& rule) const;
  const std::string& file() const { return file_; }
  std::string Where(const std::string& key) const;  // "path.key"
  YAML::Node Child(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::vector<std::string> read_;
};

/// "FILE:LINE: " for a node (line is 1-based; omitted when unknown).
std::string Location(const std::string& file, const YAML::Node& n);

}  // namespace steerfeel::config
