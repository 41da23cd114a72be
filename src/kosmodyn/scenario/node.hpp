#pragma once
// A checked view of one YAML node: it knows the file it came from, its key path
// ("orbit.altitude", "rotors[1].spin_rate") and its line, and every conversion it offers
// either returns a valid SI value or throws ScenarioError with ONE line:
//
//     FILE:LINE: KEY.PATH: expected <what>, got <what>
//
// Values with a physical dimension accept a bare number (SI), a string with a unit suffix
// ("10 deg", "500 km", "320 kg m^2", "0.1 1/s"), or a mapping {value: 10, unit: deg}; the unit
// must match the dimension (units.hpp). Vectors and matrices are YAML lists whose elements
// may carry units ("[1 deg/s, 0, 0]"), or {value: [..], unit: ..}.
//
// Most code does not call these getters directly: it declares a FieldTable (fields.hpp) for
// its parameter struct, which reads, range-checks and rejects unknown keys, and documents the
// same keys in the generated docs/scenario-reference.md.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "kosmodyn/scenario/units.hpp"

namespace kosmodyn::scenario {

/// Bad scenario input. what() is the whole one-line message, "FILE:LINE: PATH: expected ..".
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(const std::string& message) : std::runtime_error(message) {}
};

/// A closed/open interval check on a scalar (in SI). Default: no bounds.
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;

  static Range positive() { return {0.0, std::nullopt, true, false}; }        ///< > 0
  static Range non_negative() { return {0.0, std::nullopt, false, false}; }   ///< >= 0
  static Range at_least(double v) { return {v, std::nullopt, false, false}; }  ///< >= v
  static Range above(double v) { return {v, std::nullopt, true, false}; }      ///< > v
  static Range closed(double a, double b) { return {a, b, false, false}; }    ///< [a, b]
  static Range half_open(double a, double b) { return {a, b, false, true}; }  ///< [a, b)
  bool contains(double v) const;
  bool unbounded() const { return !lo && !hi; }
  /// "> 0 kg", "in [0, 1]", "" when unbounded. `unit` is appended to one-sided bounds.
  std::string text(const std::string& unit = "") const;
};

/// Distance-based suggestion: the candidate closest to `word` when it is close enough
/// (edit distance, with adjacent transpositions, <= max(1, |word| / 3)), else nullopt.
std::optional<std::string> closest_match(std::string_view word, const std::vector<std::string>& candidates);

class Node {
 public:
  /// Reads and parses a YAML file. Throws ScenarioError for a missing file or a syntax error
  /// ("FILE:LINE: (top level): expected valid YAML, got <parser message>").
  static Node load_file(const std::string& file_path);

  Node(const Node&) = default;
  Node(Node&&) = default;
  /// Rebinds this view (YAML::Node's own operator= would overwrite the referenced node in the
  /// document, so it must never be used on views).
  Node& operator=(const Node& other);
  Node& operator=(Node&& other);
  ~Node() = default;
  /// Parses YAML text; `file_name` is used in messages.
  static Node load_string(const std::string& text, const std::string& file_name);

  const std::string& file() const { return ctx_->file; }
  /// Key path: "" for the top level, "orbit.altitude", "rotors[1].axis".
  const std::string& path() const { return path_; }
  /// Path for messages: "(top level)" for "".
  std::string path_text() const;
  int line() const { return line_; }  ///< 1-based
  const YAML::Node& yaml() const { return node_; }

  bool is_map() const { return node_.IsMap(); }
  bool is_list() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool is_null() const { return !node_.IsDefined() || node_.IsNull(); }

  // ---- structure --------------------------------------------------------------------
  /// Throws unless this node is a mapping ("expected a mapping of <what>, got ...").
  const Node& require_map(const std::string& what = "keys") const;
  bool has(std::string_view key) const;
  /// The child under `key`; throws "expected <what>, got nothing (key missing)" if absent.
  Node child(std::string_view key, const std::string& what = "a value") const;
  std::optional<Node> find(std::string_view key) const;
  /// The keys of a mapping in file order.
  std::vector<std::string> keys() const;
  /// Elements of a list (throws unless a list): paths "key[0]", "key[1]", ...
  std::vector<Node> elements(const std::string& what = "a list") const;
  /// An empty mapping standing for a missing optional section `key` (same line as this node),
  /// so that a section that is left out reads as "all defaults" and a required key inside it
  /// is reported as "section.key: ... got nothing".
  Node missing_section(std::string_view key) const;

  /// Rejects keys of this mapping that are neither in `known` nor in the keys declared known
  /// by with_known_keys(). The message suggests the closest known key:
  ///   "FILE:7: orbit.altitud: expected a known key (did you mean 'altitude'?), got 'altitud'"
  void reject_unknown_keys(const std::vector<std::string>& known) const;
  /// A copy that also accepts `keys` as known at this level (keys read by someone else: the
  /// common keys at the top level while a scenario kind reads its own).
  Node with_known_keys(const std::vector<std::string>& keys) const;

  // ---- scalars (this node) ----------------------------------------------------------
  /// A quantity of dimension `d`, in SI, checked against `range`.
  double as_quantity(const Dimension& d, const Range& range = {}) const;
  double as_number(const Range& range = {}) const { return as_quantity(dim::none, range); }
  long long as_integer(const Range& range = {}) const;
  bool as_bool() const;  ///< true or false (not yes/no/on/off)
  std::string as_string() const;
  /// One of `choices` (exact match); suggests the closest choice otherwise.
  std::string as_choice(const std::vector<std::string>& choices) const;
  Eigen::Vector3d as_vec3(const Dimension& d, const Range& each = {}) const;
  Eigen::Matrix3d as_mat3(const Dimension& d) const;
  std::vector<double> as_quantity_list(const Dimension& d, const Range& each = {}) const;

  // ---- keyed getters (children of this mapping) ----------------------------------------
  double quantity(std::string_view key, const Dimension& d, const Range& range = {}) const;
  double quantity_or(std::string_view key, const Dimension& d, double fallback, const Range& range = {}) const;
  long long integer(std::string_view key, const Range& range = {}) const;
  long long integer_or(std::string_view key, long long fallback, const Range& range = {}) const;
  bool boolean(std::string_view key) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string string(std::string_view key) const;
  std::string string_or(std::string_view key, const std::string& fallback) const;
  std::string choice(std::string_view key, const std::vector<std::string>& choices) const;
  std::string choice_or(std::string_view key, const std::vector<std::string>& choices, const std::string& fallback) const;
  Eigen::Vector3d vec3(std::string_view key, const Dimension& d) const;
  Eigen::Vector3d vec3_or(std::string_view key, const Dimension& d, const Eigen::Vector3d& fallback) const;
  Eigen::Matrix3d mat3(std::string_view key, const Dimension& d) const;

  // ---- errors ---------------------------------------------------------------------------
  /// Throws ScenarioError "FILE:LINE: PATH: expected <expected>, got <got>".
  [[noreturn]] void fail(const std::string& expected, const std::string& got) const;
  /// Same, with "got" describing this node as written (`"abc"`, `a list of 2`, `a mapping`).
  [[noreturn]] void fail(const std::string& expected) const;
  /// How this node reads in a message: the scalar as written in quotes, "a list of N
  /// elements", "a mapping", "nothing".
  std::string describe() const;

 private:
  struct Context {
    std::string file;
  };
  Node(std::shared_ptr<const Context> ctx, YAML::Node node, std::string path, int line);
  Node make_child(const YAML::Node& n, std::string path) const;
  std::string child_path(std::string_view key) const;

  std::shared_ptr<const Context> ctx_;
  YAML::Node node_;
  std::string path_;
  int line_ = 0;
  std::shared_ptr<const std::vector<std::string>> extra_known_;
};

/// The largest scenario text the loader reads. Shipped scenarios are a few kB; a file this
/// large is a mistake (a data file passed by name), and parsing it would take seconds.
inline constexpr std::size_t kMaxScenarioBytes = 4u << 20;  // 4 MiB

/// Reads a scenario file's bytes for the loader. Throws ScenarioError when the file name is not
/// UTF-8 (it is copied into summary.json), the file cannot be opened, or it is larger than
/// kMaxScenarioBytes.
std::string read_scenario_file(const std::string& file_path);

/// True when `s` is well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
/// When it is not and `bad_offset` is given, the offset of the first bad byte is stored there.
bool is_utf8(std::string_view s, std::size_t* bad_offset = nullptr);

/// `s` with every byte that is not part of well-formed UTF-8 written as \xNN (for messages).
std::string escape_non_utf8(std::string_view s);

/// Message helper: "FILE:LINE: PATH: expected <expected>, got <got>".
std::string format_error(const std::string& file, int line, const std::string& path, const std::string& expected,
                         const std::string& got);

}  // namespace kosmodyn::scenario
