#include "steerfeel/config/feel_yaml.h"

#include <stdexcept>

#include "steerfeel/config/field_yaml.h"

namespace steerfeel::config {

void ApplyFeelYaml(MapReader& r, feel::FeelParams& p) { ReadFields(r, p); }

void ValidateFeelParams(const feel::FeelParams& p, const std::string& origin) {
  try {
    feel::Validate(p);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(origin + ": " + e.what());
  }
}

feel::FeelParams LoadFeelParams(const std::string& file) {
  const YAML::Node root = LoadYamlFile(file);
  MapReader r(root, file, "");
  feel::FeelParams p;
  ApplyFeelYaml(r, p);
  r.Finish(FieldKeys(p));
  ValidateAt(r, p);
  return p;
}

void ValidateAt(const MapReader& reader, const feel::FeelParams& params) {
  try {
    feel::Validate(params);
  } catch (const std::invalid_argument& e) {  // "end_stop.x_max_rad = 8.5: must be ..."
    ThrowAtField(reader, params, e.what());
  }
}

YAML::Node ToYaml(const feel::FeelParams& params) { return WriteFields(params); }

std::vector<std::string> FieldPaths(const feel::FeelParams& params) {
  return ListFieldPaths(params);
}

}  // namespace steerfeel::config
