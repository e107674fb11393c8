#include "steerfeel/config/yaml_util.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "steerfeel/config/field_yaml.h"

namespace steerfeel::config {

std::string Location(const std::string& file, const YAML::Node& n) {
  std::string s = file;
  if (n.IsDefined() && n.Mark().line >= 0) s += ":" + std::to_string(n.Mark().line + 1);
  return s + ": ";
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ConfigError(path + ": cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  try {
    YAML::Node n = YAML::Load(ss.str());
    if (!n.IsDefined() || n.IsNull()) throw ConfigError(path + ": file is empty");
    return n;
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML parse error: " +
                      e.msg);
  }
}

MapReader::MapReader(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    throw ConfigError(Location(file_, node_) + (path_.empty() ? "document" : path_) +
                      ": must be a map of key: value");
  }
}

std::string MapReader::Where(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

YAML::Node MapReader::Child(const std::string& key) const {
  // The const operator[] does not insert: a missing key gives an undefined (zombie) node.
  const YAML::Node& n = node_;
  return n[key];
}

bool MapReader::Has(const std::string& key) const { return Child(key).IsDefined(); }

void MapReader::Fail(const std::string& key, const YAML::Node& n, const std::string& rule) const {
  std::string value;
  if (n.IsScalar()) value = " = " + n.Scalar();
  throw ConfigError(Location(file_, n.IsDefined() ? n : node_) + Where(key) + value + ": " + rule);
}

void MapReader::Read(const std::string& key, double& value) {
  YAML::Node n = Child(key);
  if (!n.IsDefined()) return;
  read_.push_back(key);
  if (!n.IsScalar()) Fail(key, n, "must be a number");
  double v = 0.0;
  const std::string& s = n.Scalar();
  if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == ".inf" || s == "-.inf" || s == ".Inf" ||
      s == "-.Inf") {
    Fail(key, n, "must be a finite number");
  }
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, n, "must be a number");
  }
  if (!std::isfinite(v)) Fail(key, n, "must be a finite number");
  value = v;
}

void MapReader::Read(const std::string& key, int& value) {
  YAML::Node n = Child(key);
  if (!n.IsDefined()) return;
  read_.push_back(key);
  try {
    value = n.as<int>();
  } catch (const YAML::Exception&) {
    Fail(key, n, "must be an integer");
  }
}

void MapReader::Read(const std::string& key, bool& value) {
  YAML::Node n = Child(key);
  if (!n.IsDefined()) return;
  read_.push_back(key);
  try {
    value = n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, n, "must be true or false");
  }
}

void MapReader::Read(const std::string& key, std::string& value) {
  YAML::Node n = Child(key);
  if (!n.IsDefined()) return;
  read_.push_back(key);
  if (!n.IsScalar()) Fail(key, n, "must be a string");
  value = n.Scalar();
}

void MapReader::Read(const std::string& key, std::vector<double>& value) {
  YAML::Node n = Child(key);
  if (!n.IsDefined()) return;
  read_.push_back(key);
  if (!n.IsSequence()) Fail(key, n, "must be a list of numbers");
  value.clear();
  for (const auto& e : n) {
    double v = 0.0;
    try {
      v = e.as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, e, "must be a list of numbers");
    }
    if (!std::isfinite(v)) Fail(key, e, "must contain finite numbers only");
    value.push_back(v);
  }
}

MapReader MapReader::Sub(const std::string& key) {
  read_.push_back(key);
  const YAML::Node n = Child(key);
  // yaml-cpp: assigning to an undefined node writes through it, so build a fresh empty map.
  if (!n.IsDefined()) return MapReader(YAML::Node(YAML::NodeType::Map), file_, Where(key));
  return MapReader(n, file_, Where(key));
}

void MapReader::Finish() const { Finish({}); }

void MapReader::Finish(const std::vector<std::string>& known) const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(read_.begin(), read_.end(), k) != read_.end()) continue;
    std::string closest;
    for (const auto& c : ClosestFieldPaths(known, k)) {
      closest += (closest.empty() ? " (closest: " : ", ") + Where(c);
    }
    if (!closest.empty()) closest += ")";
    throw ConfigError(Location(file_, kv.first) + Where(k) + ": unknown key" + closest);
  }
}

}  // namespace steerfeel::config
