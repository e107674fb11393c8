#pragma once
// Vehicle parameter files (config/vehicle/*.yaml) <-> plant::VehicleParams, through its field
// list (fields.h).
// Keys are the struct's field names; `front_tire`, `rear_tire` and `standstill` are nested
// maps of TireParams / StandstillParams fields. Unknown keys are errors.

#include <string>
#include <vector>

#include "steerfeel/config/yaml_util.h"
#include "steerfeel/plant/ode_vehicle.h"
#include "steerfeel/plant/vehicle.h"

namespace steerfeel::config {

/// Reads a whole vehicle file on top of the defaults and validates the result.
/// @throws ConfigError naming the file, the line, the field, its value and the rule broken
/// (unknown key, wrong type, or a VehicleParams::Validate rule).
plant::VehicleParams LoadVehicleParams(const std::string& file);

/// Overrides the fields present in `reader` (e.g. a scenario's `vehicle:` map). Nested maps
/// are finished (unknown keys rejected) here; the caller calls reader.Finish() once it has read
/// its own keys, and validates (SingleTrackVehicle's constructor does).
/// @throws ConfigError on a wrong type or an unknown key in a nested map.
void ApplyVehicleYaml(MapReader& reader, plant::VehicleParams& params);

/// Every field of `params` as a YAML map laid out like the parameter file (doubles in shortest
/// round-trip form): loading YAML::Dump(ToYaml(p)) gives back p bitwise. For resolved scenarios.
YAML::Node ToYaml(const plant::VehicleParams& params);

/// Every valid dotted field path, in field-list order ("mass_kg", "front_tire.peak_factor_D", ...).
/// The argument only picks the struct: the paths do not depend on its values.
std::vector<std::string> FieldPaths(const plant::VehicleParams& params);

/// Validates `params`; a broken rule becomes ConfigError "FILE:LINE: PATH.FIELD = VALUE: RULE"
/// with the line of FIELD's key in `reader`'s map (the nearest enclosing map's if not there).
void ValidateAt(const MapReader& reader, const plant::VehicleParams& params);

// The same for the full vehicle on ODE (plant::OdeVehicleParams, config/vehicle/v60_ode.yaml).
plant::OdeVehicleParams LoadOdeVehicleParams(const std::string& file);
void ApplyVehicleYaml(MapReader& reader, plant::OdeVehicleParams& params);
YAML::Node ToYaml(const plant::OdeVehicleParams& params);
std::vector<std::string> FieldPaths(const plant::OdeVehicleParams& params);
void ValidateAt(const MapReader& reader, const plant::OdeVehicleParams& params);

}  // namespace steerfeel::config
