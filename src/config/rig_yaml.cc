#include "steerfeel/config/rig_yaml.h"

#include <stdexcept>

#include "steerfeel/config/field_yaml.h"

namespace steerfeel::config {

void ApplyRigYaml(MapReader& reader, plant::RigParams& params) {
  ReadFields(reader, params);
  reader.Finish(FieldKeys(params));
  ValidateAt(reader, params);
}

plant::RigParams LoadRigParams(const std::string& file) {
  const YAML::Node root = LoadYamlFile(file);
  MapReader reader(root, file, "");
  plant::RigParams p;
  ApplyRigYaml(reader, p);
  return p;
}

void ValidateAt(const MapReader& reader, const plant::RigParams& params) {
  try {
    params.Validate();
  } catch (const std::invalid_argument& e) {  // plant::ParamError, "column.stiction_Nm = ..."
    ThrowAtField(reader, params, e.what());
  }
}

YAML::Node ToYaml(const plant::RigParams& params) { return WriteFields(params); }

std::vector<std::string> FieldPaths(const plant::RigParams& params) {
  return ListFieldPaths(params);
}

}  // namespace steerfeel::config
