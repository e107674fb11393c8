#pragma once
// YAML <-> plant::RigParams through its field list (fields.h); config/rig/thesis_rig.yaml is the
// reference file. Keys mirror the struct fields: top-level steering_ratio and the maps column,
// gearbox, ffb, cogging, encoder, rack. The cogging harmonics are three parallel lists:
// harmonic_orders, harmonic_amplitudes_Nm, harmonic_phases_rad. Every key is optional (the struct's
// value is kept); unknown keys are errors.

#include <string>
#include <vector>

#include "steerfeel/config/yaml_util.h"
#include "steerfeel/plant/rig.h"

namespace steerfeel::config {

/// Loads a rig parameter file over the defaults.
/// @throws ConfigError "FILE:LINE: FIELD = VALUE: RULE" for an unreadable file, an unknown key,
/// a wrong type or a value RigParams::Validate rejects.
plant::RigParams LoadRigParams(const std::string& file);

/// Overrides the fields of `params` present in the map `reader` (a scenario's `rig:` map or a
/// whole rig file), then calls Finish() on it and its sub-maps and validates the result.
/// @throws ConfigError as above.
void ApplyRigYaml(MapReader& reader, plant::RigParams& params);

/// Every field of `params` as a YAML map laid out like the parameter file (doubles in shortest
/// round-trip form): loading YAML::Dump(ToYaml(p)) gives back p bitwise. For resolved scenarios.
YAML::Node ToYaml(const plant::RigParams& params);

/// Every valid dotted field path, in field-list order ("steering_ratio",
/// "column.damping_Nms_per_rad", "cogging.harmonic_orders", ...). The argument only picks the
/// struct: the paths do not depend on its values.
std::vector<std::string> FieldPaths(const plant::RigParams& params);

/// Validates `params`; a broken rule becomes ConfigError "FILE:LINE: PATH.FIELD = VALUE: RULE"
/// with the line of FIELD's key in `reader`'s map (the nearest enclosing map's if not there).
void ValidateAt(const MapReader& reader, const plant::RigParams& params);

}  // namespace steerfeel::config
