#include "kosmodyn/scenario/key_path.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "kosmodyn/scenario/node.hpp"

namespace kosmodyn::scenario {

std::vector<KeyStep> parse_key_path(const std::string& path) {
  std::vector<KeyStep> out;
  std::size_t i = 0;
  const auto bad = [&](const std::string& why) { throw std::invalid_argument("key path '" + path + "': " + why); };
  if (path.empty()) bad("expected a key path such as run.t_final, got an empty string");
  const auto after_step = [&]() {
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) bad("expected a key after the last '.'");
    }
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) bad("expected ']' after '['");
      const std::string inner = path.substr(i + 1, close - i - 1);
      if (inner.empty()) bad("expected a list index, a name or * in [], got '[]'");
      if (inner == "*") {
        out.push_back({KeyStep::Kind::all, {}, 0});
      } else if (inner.find_first_not_of("0123456789") == std::string::npos) {
        // More digits than any list can have: refused here (std::stoull would throw out_of_range).
        if (inner.size() > 9) bad("expected a list index below 1000000000, got '" + inner + "'");
        out.push_back(KeyStep::of_index(static_cast<std::size_t>(std::stoull(inner))));
      } else {
        if (inner.find_first_of(".[") != std::string::npos) bad("expected an element name without '.' or '[', got '" + inner + "'");
        out.push_back({KeyStep::Kind::name, inner, 0});
      }
      i = close + 1;
      after_step();
      continue;
    }
    std::size_t end = path.find_first_of(".[", i);
    if (end == std::string::npos) end = path.size();
    const std::string key = path.substr(i, end - i);
    if (key.empty()) bad("expected a key between separators");
    if (key.find(']') != std::string::npos) bad("expected '[' before ']'");
    out.push_back(KeyStep::of_key(key));
    i = end;
    after_step();
  }
  return out;
}

std::string key_path_text(const std::vector<KeyStep>& steps, std::size_t count) {
  std::string s;
  for (std::size_t i = 0; i < count && i < steps.size(); ++i) {
    const KeyStep& st = steps[i];
    if (st.is_key()) {
      if (!s.empty()) s += '.';
      s += st.key;
      continue;
    }
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
    s += '[';
    if (st.kind == KeyStep::Kind::index) s += std::to_string(st.index);
    else if (st.kind == KeyStep::Kind::name) s += st.key;
    else s += '*';
    s += ']';
  }
  return s;
}

int yaml_line(const YAML::Node& n) { return n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 1; }

std::string yaml_describe(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  switch (n.Type()) {
    case YAML::NodeType::Null: return "an empty value";
    case YAML::NodeType::Scalar: return "\"" + n.Scalar() + "\"";
    case YAML::NodeType::Sequence: return "a list of " + std::to_string(n.size()) + (n.size() == 1 ? " element" : " elements");
    case YAML::NodeType::Map: return "a mapping";
    default: return "nothing";
  }
}

namespace {

// The child under `key` of a mapping, found without creating it.
std::optional<YAML::Node> find_key(const YAML::Node& map, const std::string& key) {
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  return std::nullopt;
}

// The `name` of a list element (a mapping with a scalar `name`), or "".
std::string element_name(const YAML::Node& e) {
  if (!e.IsMap()) return "";
  const auto n = find_key(e, "name");
  return n && n->IsScalar() ? n->Scalar() : "";
}

// One step from `cur` (a list step: index or name). Returns the index.
std::size_t list_index(const YAML::Node& cur, const std::vector<KeyStep>& steps, std::size_t i, const std::string& file) {
  const KeyStep& st = steps[i];
  const std::string where = key_path_text(steps, i);
  const std::string shown = key_path_text({st}, 1);
  if (!cur.IsSequence())
    throw ScenarioError(format_error(file, yaml_line(cur), where, "a list to index with " + shown, yaml_describe(cur)));
  if (st.kind == KeyStep::Kind::index) {
    if (st.index >= cur.size())
      throw ScenarioError(format_error(file, yaml_line(cur), key_path_text(steps, i + 1),
                                       "an index below " + std::to_string(cur.size()) + " (the list's length)",
                                       std::to_string(st.index)));
    return st.index;
  }
  std::vector<std::string> names;
  for (std::size_t k = 0; k < cur.size(); ++k) {
    const std::string n = element_name(cur[k]);
    if (n == st.key) return k;
    if (!n.empty()) names.push_back(n);
  }
  std::string expected = "the name of an element of the list";
  if (names.empty()) {
    expected += " (its elements have no `name`)";
  } else {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    expected += " (" + list + ")";
    if (const auto close = closest_match(st.key, names)) expected += "; did you mean '" + *close + "'?";
  }
  throw ScenarioError(format_error(file, yaml_line(cur), key_path_text(steps, i + 1), expected, "'" + st.key + "'"));
}

}  // namespace

KeyWalk walk_key_path(const YAML::Node& root, const std::vector<KeyStep>& steps, const std::string& file) {
  KeyWalk w;
  w.chain.push_back(root);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const YAML::Node cur = w.chain.back();
    const KeyStep& st = steps[i];
    if (st.is_key()) {
      if (!cur.IsMap())
        throw ScenarioError(format_error(file, yaml_line(cur), key_path_text(steps, i),
                                         "a mapping that can hold the key '" + st.key + "'", yaml_describe(cur)));
      const auto f = find_key(cur, st.key);
      if (!f) return w;
      w.chain.push_back(*f);
      w.resolved.push_back(st);
    } else if (st.kind == KeyStep::Kind::all) {
      throw ScenarioError(format_error(file, yaml_line(cur), key_path_text(steps, i + 1),
                                       "one list element ([index] or [name]; [*] is for Monte Carlo dispersions)", "[*]"));
    } else {
      const std::size_t k = list_index(cur, steps, i, file);
      w.chain.push_back(cur[k]);
      w.resolved.push_back(KeyStep::of_index(k));
    }
    ++w.found;
  }
  return w;
}

std::vector<KeyTarget> resolve_key_path(const YAML::Node& root, const std::string& path, const std::string& file) {
  std::vector<KeyStep> steps;
  try {
    steps = parse_key_path(path);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(file + ": " + e.what());
  }
  // Expand [*] (and names) depth first, keeping list order.
  struct Partial {
    YAML::Node node;
    std::vector<KeyStep> concrete;
    std::string text;
  };
  std::vector<KeyTarget> out;
  std::vector<Partial> frontier{{root, {}, ""}};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const KeyStep& st = steps[i];
    std::vector<Partial> next;
    for (const Partial& p : frontier) {
      const YAML::Node cur = p.node;
      if (st.is_key()) {
        if (!cur.IsMap())
          throw ScenarioError(format_error(file, yaml_line(cur), p.text.empty() ? "(top level)" : p.text,
                                           "a mapping that can hold the key '" + st.key + "'", yaml_describe(cur)));
        auto c = p.concrete;
        c.push_back(st);
        const std::string text = p.text.empty() ? st.key : p.text + "." + st.key;
        const auto f = find_key(cur, st.key);
        if (!f) {
          // Missing: allowed only when no list step follows (a key can be added, an element cannot).
          for (std::size_t j = i + 1; j < steps.size(); ++j)
            if (!steps[j].is_key())
              throw ScenarioError(format_error(file, yaml_line(cur), text, "a list that exists (to index into it)",
                                               "nothing (key missing)"));
          KeyTarget t;
          for (std::size_t j = i + 1; j < steps.size(); ++j) c.push_back(steps[j]);
          t.steps = c;
          std::string full = text;
          for (std::size_t j = i + 1; j < steps.size(); ++j) full += "." + steps[j].key;
          t.path = full;
          t.exists = false;
          t.parent = cur;
          t.line = yaml_line(cur);
          out.push_back(t);
          continue;
        }
        next.push_back({*f, c, text});
        continue;
      }
      std::vector<std::size_t> idx;
      if (st.kind == KeyStep::Kind::all) {
        if (!cur.IsSequence())
          throw ScenarioError(format_error(file, yaml_line(cur), p.text, "a list to draw over with [*]", yaml_describe(cur)));
        if (cur.size() == 0)
          throw ScenarioError(format_error(file, yaml_line(cur), p.text + "[*]", "a list with at least one element", "an empty list"));
        for (std::size_t k = 0; k < cur.size(); ++k) idx.push_back(k);
      } else {
        std::vector<KeyStep> local = p.concrete;
        local.push_back(st);
        idx.push_back(list_index(cur, local, local.size() - 1, file));
      }
      for (std::size_t k : idx) {
        auto c = p.concrete;
        c.push_back(KeyStep::of_index(k));
        const std::string name = element_name(cur[k]);
        const std::string text = p.text + "[" + (name.empty() ? std::to_string(k) : name) + "]";
        next.push_back({cur[k], c, text});
      }
    }
    frontier = std::move(next);
  }
  for (const Partial& p : frontier) {
    KeyTarget t;
    t.path = p.text;
    t.steps = p.concrete;
    t.exists = true;
    t.value = p.node;
    t.line = yaml_line(p.node);
    out.push_back(t);
  }
  // Targets that are missing were pushed as found; keep the declaration (list) order stable by
  // path order of discovery: missing ones come from the same depth-first pass, so sort by the
  // concrete index sequence.
  std::stable_sort(out.begin(), out.end(), [](const KeyTarget& a, const KeyTarget& b) {
    const std::size_t n = std::min(a.steps.size(), b.steps.size());
    for (std::size_t i = 0; i < n; ++i)
      if (a.steps[i].kind == KeyStep::Kind::index && b.steps[i].kind == KeyStep::Kind::index && a.steps[i].index != b.steps[i].index)
        return a.steps[i].index < b.steps[i].index;
    return false;
  });
  for (auto& t : out)
    if (!t.exists) t.parent.reset();  // re-found by set_key_path; a view into the document is not needed
  return out;
}

void set_key_path(YAML::Node root, const std::vector<KeyStep>& steps, const YAML::Node& value) {
  if (steps.empty()) throw std::invalid_argument("set_key_path: empty path");
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i + 1 < steps.size(); ++i) {
    const KeyStep& st = steps[i];
    YAML::Node next;
    if (st.is_key()) {
      if (const auto f = find_key(cur, st.key)) {
        next.reset(*f);
      } else {
        cur[st.key] = YAML::Node(YAML::NodeType::Map);
        next.reset(cur[st.key]);
      }
    } else if (st.kind == KeyStep::Kind::index) {
      next.reset(cur[st.index]);
    } else {
      throw std::invalid_argument("set_key_path: expected a concrete path (keys and indices)");
    }
    cur.reset(next);
  }
  const KeyStep& last = steps.back();
  if (last.is_key()) cur[last.key] = value;
  else if (last.kind == KeyStep::Kind::index) cur[last.index] = value;
  else throw std::invalid_argument("set_key_path: expected a concrete path (keys and indices)");
}

}  // namespace kosmodyn::scenario
