#pragma once
// Key paths into a parsed scenario: "spacecraft.moments_of_inertia", "rotors[0].speed",
// "actuators[rw2].friction.coulomb" (the list element whose `name` is rw2), "sensors[*].bias"
// (every element of the list). ONE walker for the three places that address a key by its
// path: kosmodyn.Scenario.set/get in the Python bindings (python/src/yaml_edit.cpp), the
// Monte Carlo campaign of every kind (scenario/campaign.cpp) and its messages.
//
// A walk never creates anything; a path through something that is not a mapping or a list,
// past the end of a list, or to a list element by a name that no element has throws
// ScenarioError "FILE:LINE: PATH: expected ..., got ..." at the node where it went wrong.
#include <cstddef>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace kosmodyn::scenario {

/// One step of a key path.
struct KeyStep {
  enum class Kind { key, index, name, all };
  Kind kind = Kind::key;
  std::string key;        ///< the mapping key (key) or the element's name (name)
  std::size_t index = 0;  ///< the list index (index)
  bool is_key() const { return kind == Kind::key; }
  static KeyStep of_key(std::string k) { return {Kind::key, std::move(k), 0}; }
  static KeyStep of_index(std::size_t i) { return {Kind::index, {}, i}; }
};

/// Splits "a.b[2].c[rw1].d[*]" into its steps: [digits] is an index, [*] every element, any
/// other [text] the element whose `name` is text. Throws std::invalid_argument ("key path
/// 'P': expected ...") for an empty path, an empty key, an unclosed or empty [] or an index
/// of more than 9 digits.
std::vector<KeyStep> parse_key_path(const std::string& path);

/// "a.b[2].c" again from the first `count` steps (for messages).
std::string key_path_text(const std::vector<KeyStep>& steps, std::size_t count);
inline std::string key_path_text(const std::vector<KeyStep>& steps) { return key_path_text(steps, steps.size()); }

/// 1-based line of a node (1 when it has no mark: a node made by the program).
int yaml_line(const YAML::Node& n);
/// How a node reads in a message: "\"abc\"", "a list of 2 elements", "a mapping", "nothing".
std::string yaml_describe(const YAML::Node& n);

/// Where a walk along a path ended.
struct KeyWalk {
  std::vector<YAML::Node> chain;  ///< chain[i]: the node reached after i steps (chain[0] = root)
  std::size_t found = 0;          ///< steps that exist (== steps.size(): the target exists)
  /// The steps that exist with every name step replaced by the index it names (what a YAML
  /// node can be indexed with).
  std::vector<KeyStep> resolved;
};

/// Walks `steps` in `root` as far as they exist: a missing mapping key ends the walk (found <
/// size). Throws ScenarioError for a step into a non-mapping or non-list, an index past the
/// end, an unknown element name, or a [*] step (use resolve_key_path for those).
KeyWalk walk_key_path(const YAML::Node& root, const std::vector<KeyStep>& steps, const std::string& file);

/// One place a path names (a [*] path names one per element).
struct KeyTarget {
  std::string path;          ///< concrete: "sensors[gyro].bias" (by name where the element has one), else "[2]"
  std::vector<KeyStep> steps;  ///< concrete steps, indices only
  bool exists = false;       ///< the key is written in the file
  YAML::Node value;          ///< the value (exists) 
  YAML::Node parent;         ///< the mapping that holds (or would hold) the last key
  int line = 1;              ///< of the value, or of the deepest node that exists
};

/// Every place `path` names, [*] expanded in list order. A missing last key (or missing
/// sections on the way, after the last list step) is allowed: exists = false and the parent is
/// the deepest mapping that exists. Throws ScenarioError (file:line: path: ...) otherwise, and
/// for a [*] over an empty list.
std::vector<KeyTarget> resolve_key_path(const YAML::Node& root, const std::string& path, const std::string& file);

/// Sets the value at a concrete path (indices and keys only), creating missing mappings on the
/// way. The document's other nodes keep their marks (lines).
void set_key_path(YAML::Node root, const std::vector<KeyStep>& steps, const YAML::Node& value);

}  // namespace kosmodyn::scenario
