#include "steerfeel/config/vehicle_yaml.h"

#include <stdexcept>

#include "steerfeel/config/field_yaml.h"

namespace steerfeel::config {

void ApplyVehicleYaml(MapReader& r, plant::VehicleParams& p) { ReadFields(r, p); }

plant::VehicleParams LoadVehicleParams(const std::string& file) {
  const YAML::Node root = LoadYamlFile(file);
  MapReader r(root, file, "");
  plant::VehicleParams p;
  ApplyVehicleYaml(r, p);
  r.Finish(FieldKeys(p));
  ValidateAt(r, p);
  return p;
}

void ValidateAt(const MapReader& reader, const plant::VehicleParams& params) {
  try {
    params.Validate();
  } catch (const std::invalid_argument& e) {  // "VehicleParams.front_tire.peak_factor_D = ..."
    ThrowAtField(reader, params, e.what(), "VehicleParams.");
  }
}

YAML::Node ToYaml(const plant::VehicleParams& params) { return WriteFields(params); }

std::vector<std::string> FieldPaths(const plant::VehicleParams& params) {
  return ListFieldPaths(params);
}

void ApplyVehicleYaml(MapReader& r, plant::OdeVehicleParams& p) { ReadFields(r, p); }

plant::OdeVehicleParams LoadOdeVehicleParams(const std::string& file) {
  const YAML::Node root = LoadYamlFile(file);
  MapReader r(root, file, "");
  plant::OdeVehicleParams p;
  ApplyVehicleYaml(r, p);
  r.Finish(FieldKeys(p));
  ValidateAt(r, p);
  return p;
}

void ValidateAt(const MapReader& reader, const plant::OdeVehicleParams& params) {
  try {
    params.Validate();
  } catch (const std::invalid_argument& e) {  // "OdeVehicleParams.front_tire.peak_factor_D = ..."
    ThrowAtField(reader, params, e.what(), "OdeVehicleParams.");
  }
}

YAML::Node ToYaml(const plant::OdeVehicleParams& params) { return WriteFields(params); }

std::vector<std::string> FieldPaths(const plant::OdeVehicleParams& params) {
  return ListFieldPaths(params);
}

}  // namespace steerfeel::config
