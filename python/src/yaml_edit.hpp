#pragma once
// Changing one value of a scenario's YAML text by key path ("run.t_final",
// "satellites[1].mass"), for kosmodyn.Scenario.set in the Python bindings.
//
// The change is made in the TEXT, not by re-emitting the document: the replaced value is cut
// out at its position (yaml-cpp marks) and the new value written there on one line in flow
// style, so every other line, comment and key keeps its place, and the loader's messages
// ("FILE:LINE: KEY.PATH: expected ...") still point at the user's own lines. A key that is
// not there yet is added: at the end of the text for a top-level key, else on a new line
// before the first key of its block mapping (lines below it move down by one). Only when the
// text cannot be edited in place (block scalars, anchors, flow mappings that lack the key, an
// empty section) is the document re-emitted from the edited tree (comments are lost and the
// line numbers are those of the new text, which Scenario.yaml shows).
#include <string>
#include <variant>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "kosmodyn/scenario/key_path.hpp"

namespace kosmodyn::python {

/// Key paths are parsed and walked by the scenario layer's one walker (scenario/key_path.hpp):
/// the same steps, names ("actuators[rw2]") and messages as the Monte Carlo campaign.
using PathStep = scenario::KeyStep;
using scenario::key_path_text;
using scenario::parse_key_path;

struct EditResult {
  std::string text;
  bool in_place = true;  ///< false: the document was re-emitted (lines renumbered)
};

/// Returns `text` with the value at `path` replaced by (or, for a missing key, set to)
/// `value`. Throws kosmodyn::scenario::ScenarioError ("FILE:LINE: PATH: expected ..., got ...")
/// when the path runs through something that is not a mapping or list, or past the end of a
/// list, or when the text is not valid YAML.
EditResult set_value(const std::string& text, const std::string& file_name, const std::string& path,
                     const YAML::Node& value);

/// The value at `path`, or an undefined node when absent. Throws ScenarioError like set_value.
YAML::Node get_value(const std::string& text, const std::string& file_name, const std::string& path);

/// One-line flow text of a node ("100 s", "[1, 0, 0]", "{value: 10, unit: deg}").
std::string flow_text(const YAML::Node& value);

}  // namespace kosmodyn::python
