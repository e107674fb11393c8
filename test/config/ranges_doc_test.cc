// docs/ranges.md documents every parameter field: each dotted path of FieldPaths() has a row
// ("| `path` | ...") in its struct's table under "## Parameter fields", so the doc cannot fall
// behind a new field.

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "steerfeel/config/feel_yaml.h"
#include "steerfeel/config/rig_yaml.h"
#include "steerfeel/config/vehicle_yaml.h"

namespace steerfeel::config {
namespace {

std::string ReadDoc() {
  std::ifstream in(STEERFEEL_SOURCE_DIR "/docs/ranges.md");
  EXPECT_TRUE(in) << "cannot open " STEERFEEL_SOURCE_DIR "/docs/ranges.md";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The text from the line `heading` up to the next heading of the same or a higher level
// ("## " for a "## " heading; "## " or "### " for a "### " heading), or "" if absent.
std::string Section(const std::string& text, const std::string& heading) {
  const std::string start = "\n" + heading + "\n";
  const auto begin = text.find(start);
  if (begin == std::string::npos) return "";
  const bool sub = heading.rfind("### ", 0) == 0;
  auto end = text.find("\n## ", begin + start.size());
  if (sub) end = std::min(end, text.find("\n### ", begin + start.size()));
  return text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

void ExpectRows(const std::string& heading, const std::vector<std::string>& paths) {
  const std::string doc = ReadDoc();
  const std::string params = Section(doc, "## Parameter fields");
  ASSERT_FALSE(params.empty()) << "docs/ranges.md has no \"## Parameter fields\" section";
  const std::string table = Section(params, heading);
  ASSERT_FALSE(table.empty()) << "docs/ranges.md has no \"" << heading
                              << "\" under \"## Parameter fields\"";
  ASSERT_FALSE(paths.empty());
  for (const auto& path : paths) {
    EXPECT_NE(table.find("\n| `" + path + "` |"), std::string::npos)
        << "docs/ranges.md, " << heading << ": no row \"| `" << path << "` | ...\"";
  }
}

TEST(RangesDoc, EveryFeelFieldHasARow) {
  ExpectRows("### Feel (`feel::FeelParams`, config/feel/thesis.yaml)",
             FieldPaths(feel::FeelParams{}));
}

TEST(RangesDoc, EveryRigFieldHasARow) {
  ExpectRows("### Rig (`plant::RigParams`, config/rig/thesis_rig.yaml)",
             FieldPaths(plant::RigParams{}));
}

TEST(RangesDoc, EveryVehicleFieldHasARow) {
  ExpectRows("### Vehicle (`plant::VehicleParams`, config/vehicle/volvo_v60.yaml)",
             FieldPaths(plant::VehicleParams{}));
}

TEST(RangesDoc, EveryOdeVehicleFieldHasARow) {
  ExpectRows(
      "### Full vehicle on ODE (`plant::OdeVehicleParams`, config/vehicle/v60_ode.yaml)",
      FieldPaths(plant::OdeVehicleParams{}));
}

}  // namespace
}  // namespace steerfeel::config
