#include "yaml_edit.hpp"

#include <cctype>
#include <optional>
#include <stdexcept>

#include "kosmodyn/scenario/node.hpp"

namespace kosmodyn::python {

using scenario::ScenarioError;
using scenario::format_error;

std::string flow_text(const YAML::Node& value) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << value;
  return e.c_str();
}

namespace {

std::string dump(const YAML::Node& n) { return flow_text(n); }

int line_of(const YAML::Node& n) { return scenario::yaml_line(n); }

using Walk = scenario::KeyWalk;
Walk walk(const YAML::Node& root, const std::vector<PathStep>& steps, const std::string& file) {
  return scenario::walk_key_path(root, steps, file);
}

bool is_flow(const YAML::Node& n) { return n.Style() == YAML::EmitterStyle::Flow; }

// End (one past) of the value text starting at `pos`, or nullopt when it cannot be delimited
// here (block scalars, anchors, aliases, tags, block collections).
std::optional<std::size_t> value_end(const std::string& s, std::size_t pos, bool in_flow) {
  if (pos >= s.size()) return std::nullopt;
  const char c = s[pos];
  if (c == '"') {
    for (std::size_t i = pos + 1; i < s.size(); ++i) {
      if (s[i] == '\\') ++i;
      else if (s[i] == '"') return i + 1;
    }
    return std::nullopt;
  }
  if (c == '\'') {
    for (std::size_t i = pos + 1; i < s.size(); ++i) {
      if (s[i] == '\'') {
        if (i + 1 < s.size() && s[i + 1] == '\'') ++i;
        else return i + 1;
      }
    }
    return std::nullopt;
  }
  if (c == '[' || c == '{') {
    int depth = 0;
    for (std::size_t i = pos; i < s.size(); ++i) {
      const char d = s[i];
      if (d == '"' || d == '\'') {
        const auto e = value_end(s, i, true);
        if (!e) return std::nullopt;
        i = *e - 1;
      } else if (d == '#' && i > 0 && std::isspace(static_cast<unsigned char>(s[i - 1]))) {
        const std::size_t nl = s.find('\n', i);
        if (nl == std::string::npos) return std::nullopt;
        i = nl;
      } else if (d == '[' || d == '{') {
        ++depth;
      } else if (d == ']' || d == '}') {
        if (--depth == 0) return i + 1;
      }
    }
    return std::nullopt;
  }
  if (c == '|' || c == '>' || c == '&' || c == '*' || c == '!' || (c == '-' && pos + 1 < s.size() && s[pos + 1] == ' '))
    return std::nullopt;
  // A plain scalar: to the end of the line or a comment (" #"), in flow context also to the
  // next ',', ']' or '}'. Trailing blanks are not part of it.
  std::size_t i = pos;
  for (; i < s.size(); ++i) {
    const char d = s[i];
    if (d == '\n' || d == '\r') break;
    if (d == '#' && i > pos && std::isspace(static_cast<unsigned char>(s[i - 1]))) break;
    if (in_flow && (d == ',' || d == ']' || d == '}')) break;
  }
  while (i > pos && std::isspace(static_cast<unsigned char>(s[i - 1]))) --i;
  return i;
}

// The node built for the part of the path that does not exist yet: {k1: {k2: value}}.
YAML::Node nested(const std::vector<PathStep>& steps, std::size_t from, const YAML::Node& value,
                  const std::string& file, int line) {
  YAML::Node v = value;
  for (std::size_t j = steps.size(); j-- > from;) {
    const std::string* key = steps[j].is_key() ? &steps[j].key : nullptr;
    if (!key) {
      throw ScenarioError(format_error(file, line, key_path_text(steps, j + 1),
                                       "a list element that exists (set the whole list instead)", "nothing"));
    }
    if (j == from) break;
    YAML::Node m(YAML::NodeType::Map);
    m[*key] = v;
    v.reset(m);  // rebind; `v = m` would overwrite the node v refers to (the caller's value)
  }
  return v;
}

// True when `text` parses and holds `value` at `steps`.
bool holds(const std::string& text, const std::vector<PathStep>& steps, const YAML::Node& value, const std::string& file) {
  try {
    const YAML::Node root = YAML::Load(text);
    const Walk w = walk(root, steps, file);
    return w.found == steps.size() && dump(w.chain.back()) == dump(value);
  } catch (const std::exception&) {
    return false;
  }
}

std::optional<std::string> edit_in_place(const std::string& text, const YAML::Node& root, const std::vector<PathStep>& steps,
                                         const Walk& w, const YAML::Node& value, const std::string& file) {
  const std::string flow = flow_text(value);
  if (flow.find('\n') != std::string::npos) return std::nullopt;
  if (w.found == steps.size()) {
    // Replace the existing value where it is written.
    const YAML::Node target = w.chain.back();
    const YAML::Node parent = w.chain[w.chain.size() - 2];
    if (!target.IsDefined() || target.IsNull() || target.Mark().pos < 0) return std::nullopt;
    if ((target.IsMap() || target.IsSequence()) && !is_flow(target)) return std::nullopt;
    const auto pos = static_cast<std::size_t>(target.Mark().pos);
    const auto end = value_end(text, pos, is_flow(parent));
    if (!end) return std::nullopt;
    // The cut must be exactly the old value (guards against marks that point elsewhere).
    try {
      if (dump(YAML::Load(text.substr(pos, *end - pos))) != dump(target)) return std::nullopt;
    } catch (const std::exception&) {
      return std::nullopt;
    }
    return text.substr(0, pos) + flow + text.substr(*end);
  }
  // Add the missing key (and any missing sections below it) to the mapping reached so far.
  const YAML::Node map = w.chain.back();
  const std::string* key = steps[w.found].is_key() ? &steps[w.found].key : nullptr;
  if (!key || !map.IsMap()) return std::nullopt;
  const YAML::Node v = nested(steps, w.found, value, file, line_of(map));
  const std::string entry = flow_text(YAML::Node(*key)) + ": " + flow_text(v);
  if (entry.find('\n') != std::string::npos) return std::nullopt;
  if (is_flow(map)) {
    // {a: 1, b: 2} -> {a: 1, b: 2, key: value}: before the closing brace.
    if (map.Mark().pos < 0) return std::nullopt;
    const auto pos = static_cast<std::size_t>(map.Mark().pos);
    if (pos >= text.size() || text[pos] != '{') return std::nullopt;
    const auto end = value_end(text, pos, true);
    if (!end) return std::nullopt;
    const std::size_t close = *end - 1;
    return text.substr(0, close) + (map.size() > 0 ? ", " : "") + entry + text.substr(close);
  }
  if (w.found == 0) {
    (void)root;
    std::string out = text;
    if (!out.empty() && out.back() != '\n') out += '\n';
    return out + entry + "\n";
  }
  // Before the first key of the block mapping that starts its own line (indented only).
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Mark m = it->first.Mark();
    if (m.pos < 0 || m.column < 0 || m.pos < m.column) continue;
    const auto line_start = static_cast<std::size_t>(m.pos - m.column);
    const std::string prefix = text.substr(line_start, static_cast<std::size_t>(m.column));
    if (prefix.find_first_not_of(' ') != std::string::npos) continue;
    return text.substr(0, line_start) + prefix + entry + "\n" + text.substr(line_start);
  }
  return std::nullopt;
}

std::string re_emit(const std::string& text, const std::vector<PathStep>& steps, const YAML::Node& value,
                    const std::string& file) {
  YAML::Node root = YAML::Load(text);
  const Walk w = walk(root, steps, file);
  YAML::Node parent = w.chain[w.found == steps.size() ? w.chain.size() - 2 : w.chain.size() - 1];
  const std::size_t at = w.found == steps.size() ? steps.size() - 1 : w.found;
  const YAML::Node v = at + 1 == steps.size() ? value : nested(steps, at, value, file, line_of(parent));
  // A name step that exists is set through the index it names.
  const PathStep& step = at < w.resolved.size() ? w.resolved[at] : steps[at];
  if (step.is_key()) {
    parent[step.key] = v;
  } else {
    parent[step.index] = v;
  }
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

/// A key path parsed and walked in the parsed document: what set_value and get_value share.
struct PathInDocument {
  std::vector<PathStep> steps;
  YAML::Node root;
  Walk walk;
};

PathInDocument locate(const std::string& text, const std::string& file_name, const std::string& path) {
  PathInDocument d;
  try {
    d.steps = parse_key_path(path);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(file_name + ": " + e.what());
  }
  // Same parse (and parse error message) as the loader.
  d.root = scenario::Node::load_string(text, file_name).yaml();
  d.walk = walk(d.root, d.steps, file_name);
  return d;
}

}  // namespace

EditResult set_value(const std::string& text, const std::string& file_name, const std::string& path,
                     const YAML::Node& value) {
  const PathInDocument d = locate(text, file_name, path);
  const auto& [steps, root, w] = d;
  if (auto edited = edit_in_place(text, root, steps, w, value, file_name); edited && holds(*edited, steps, value, file_name))
    return {*edited, true};
  std::string out = re_emit(text, steps, value, file_name);
  if (!holds(out, steps, value, file_name))
    throw std::logic_error("kosmodyn.Scenario.set: could not write '" + path + "' into the YAML document");
  return {out, false};
}

YAML::Node get_value(const std::string& text, const std::string& file_name, const std::string& path) {
  const PathInDocument d = locate(text, file_name, path);
  const auto& [steps, root, w] = d;
  if (w.found != steps.size()) return YAML::Node(YAML::NodeType::Undefined);
  return w.chain.back();
}

}  // namespace kosmodyn::python
