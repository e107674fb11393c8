#pragma once
// YAML <-> feel::FeelParams, through its field list (fields.h). One file per parameter set
// (config/feel/thesis.yaml holds the thesis's values). Every key carries its unit suffix; unknown
// keys are errors.

#include <string>
#include <vector>

#include "steerfeel/config/yaml_util.h"
#include "steerfeel/feel/feel_params.h"

namespace steerfeel::config {

/// Reads a feel parameter file over the built-in defaults and validates the result.
/// @throws ConfigError naming the file, line, field, value and rule.
feel::FeelParams LoadFeelParams(const std::string& file);

/// Applies the keys of `r` (a map shaped like the file) onto `p`, for overrides in scenario
/// files; does not validate. @throws ConfigError.
void ApplyFeelYaml(MapReader& r, feel::FeelParams& p);

/// Validates `p`, turning feel::Validate's message into a ConfigError prefixed by `origin`.
void ValidateFeelParams(const feel::FeelParams& p, const std::string& origin);

/// Every field of `params` as a YAML map laid out like the parameter file (doubles in shortest
/// round-trip form): loading YAML::Dump(ToYaml(p)) gives back p bitwise. For resolved scenarios.
YAML::Node ToYaml(const feel::FeelParams& params);

/// Every valid dotted field path, in field-list order ("features", "base.x2_rad", ...). The
/// argument only picks the struct: the paths do not depend on its values.
std::vector<std::string> FieldPaths(const feel::FeelParams& params);

/// Validates `params`; a broken rule becomes ConfigError "FILE:LINE: PATH.FIELD = VALUE: RULE"
/// with the line of FIELD's key in `reader`'s map (the nearest enclosing map's if not there).
void ValidateAt(const MapReader& reader, const feel::FeelParams& params);

}  // namespace steerfeel::config
