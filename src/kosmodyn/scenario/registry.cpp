#include "kosmodyn/scenario/registry.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <cctype>
#include <cmath>
#include <optional>
#include <limits>
#include <memory>
#include <cstdint>
#include <nettle/sha2.h>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/sim/integrator.hpp"

namespace kosmodyn::scenario {

namespace {
constexpr double kMinStep_s = 1e-9;  // the smallest fixed_step / max_step (1 ns)

// A count that may exceed every integer type (t_final / output_interval): whole below 1e15,
// else as a double ("1e+301"), never an overflowed integer.
std::string count_text(double v) {
  if (std::isfinite(v) && v < 1e15) return std::to_string(std::llround(v));
  return format_number(v);
}
}  // namespace

const FieldTable<IntegratorSpec>& integrator_table() {
  // Defaults match sim::IntegratorOptions (sim/integrator.hpp).
  static const FieldTable<IntegratorSpec> table{
      "integrator",
      "Integration method and tolerances. The absolute tolerance is scaled per state component by the system "
      "(e.g. angles vs. lengths).",
      {
          choice(&IntegratorSpec::method, "method", sim::integrator_methods(), "dopri5", "Integration method"),
          // The ranges keep every setting one that the run can honour: a relative tolerance
          // below ~100 eps cannot be met in double precision (the step shrinks without end), one
          // above 0.1 or an absolute tolerance above 1 lets the state leave the unit sphere of
          // the quaternions between renormalisations; steps below 1 ns do not advance t.
          quantity(&IntegratorSpec::rtol, "rtol", dim::none, 1e-9, Range::closed(1e-14, 0.1),
                   "Relative tolerance (adaptive methods)"),
          quantity(&IntegratorSpec::atol, "atol", dim::none, 1e-12, Range::closed(1e-20, 1.0),
                   "Absolute tolerance (adaptive methods), times the system's per-component scale"),
          quantity(&IntegratorSpec::fixed_step_s, "fixed_step", dim::time, 1e-2, Range::at_least(kMinStep_s),
                   "Step of the fixed-step method rk4"),
          optional_quantity(&IntegratorSpec::max_step_s, "max_step", dim::time, Range::at_least(kMinStep_s),
                            "Largest step of an adaptive method (default: unlimited)"),
          integer(&IntegratorSpec::max_steps, "max_steps", 100'000'000, Range::closed(1, 1e10),
                  "Step budget of the run: a run that needs more steps fails (rk4: refused at load when "
                  "t_final / fixed_step exceeds it)"),
      }};
  return table;
}

const FieldTable<RunSpec>& run_table() {
  static const FieldTable<RunSpec> table{
      "run",
      "Length of the run and the output grid. Output is also written at every event, before and after it.",
      {
          quantity(&RunSpec::t_final_s, "t_final", dim::time, required, Range::positive(), "End time of the run (start is t = 0)"),
          quantity(&RunSpec::output_interval_s, "output_interval", dim::time, required, Range::positive(),
                   "Spacing of the output grid t = k * output_interval"),
      },
      [](const Node& node, RunSpec& r) {
        // Integer grid counts: more than 1e8 rows is a mistake in the file, not a wish.
        // (The count is formatted as a double: t_final / output_interval may exceed any integer.)
        if (r.t_final_s / r.output_interval_s > 1e8) {
          node.child("output_interval")
              .fail("at most 1e8 output rows (t_final / output_interval)",
                    count_text(r.t_final_s / r.output_interval_s) + " rows");
        }
      }};
  return table;
}

FieldTable<CommonSpec> common_table(const std::vector<std::string>& kinds) {
  return FieldTable<CommonSpec>{
      "scenario",
      "Keys every scenario file has, whatever its kind.",
      {
          text(&CommonSpec::name, "name", required,
               "Scenario name (letters, digits, '_', '-', '.'); the default output directory is results/NAME"),
          text(&CommonSpec::description, "description", "", "Free text, copied into summary.json"),
          choice(&CommonSpec::kind, "kind", kinds, required, "Scenario kind: selects the remaining top-level keys"),
          section(&CommonSpec::integrator, "integrator", integrator_table(), "Integrator settings"),
          section(&CommonSpec::run, "run", run_table(), "Run length and output grid"),
      },
      [](const Node& node, CommonSpec& c) {
        // The name becomes a directory name: keep it portable and free of path separators.
        const bool ok = !c.name.empty() && c.name != "." && c.name != ".." &&
                        c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") ==
                            std::string::npos;
        if (!ok) node.child("name").fail("a name of letters, digits, '_', '-' and '.'");
        // The step budget: refuse here a run that could only fail for too many steps.
        const IntegratorSpec& in = c.integrator;
        const double budget = static_cast<double>(in.max_steps);
        const Node integ = node.find("integrator") ? node.child("integrator") : node.missing_section("integrator");
        auto over_budget = [&](const std::string& key, double step_s) {
          const std::string where = integ.find(key) ? "" : " (the default)";
          const Node at = integ.find(key) ? integ.child(key) : integ;
          at.fail("a step of at least t_final / max_steps = " + format_number(c.run.t_final_s / budget) +
                      " s (integrator.max_steps = " + count_text(budget) + ")",
                  format_number(step_s) + " s" + where + ", " + count_text(c.run.t_final_s / step_s) +
                      " steps for t_final " + format_number(c.run.t_final_s) + " s");
        };
        if (in.method == "rk4" && c.run.t_final_s / in.fixed_step_s > budget) over_budget("fixed_step", in.fixed_step_s);
        if (in.method != "rk4" && in.max_step_s && c.run.t_final_s / *in.max_step_s > budget)
          over_budget("max_step", *in.max_step_s);
      }};
}

sim::RunOptions make_run_options(const CommonSpec& common) {
  sim::RunOptions o;
  o.t0_s = 0.0;
  o.t_final_s = common.run.t_final_s;
  o.output_interval_s = common.run.output_interval_s;
  o.integrator.method = common.integrator.method;
  o.integrator.rtol = common.integrator.rtol;
  o.integrator.atol = common.integrator.atol;
  o.integrator.fixed_step_s = common.integrator.fixed_step_s;
  o.integrator.max_step_s = common.integrator.max_step_s.value_or(std::numeric_limits<double>::infinity());
  o.integrator.max_steps = static_cast<long>(common.integrator.max_steps);
  return o;
}

// ---- Registry ----------------------------------------------------------------------------

void Registry::add(KindInfo kind) {
  if (kind.name.empty() || !kind.make || !kind.table) throw std::invalid_argument("scenario kind '" + kind.name + "' is incomplete");
  const std::vector<std::string> known = names();
  if (std::find(known.begin(), known.end(), kind.name) != known.end())
    throw std::invalid_argument("scenario kind '" + kind.name + "' registered twice");
  kinds_.push_back(std::move(kind));
  pending_.emplace_back();
}

// ---- kinds built on first use (issue 18 §5)
void Registry::add_lazy(std::string name, std::function<KindInfo()> info) {
  if (name.empty() || !info) throw std::invalid_argument("scenario kind '" + name + "' is incomplete");
  const std::vector<std::string> known = names();
  if (std::find(known.begin(), known.end(), name) != known.end())
    throw std::invalid_argument("scenario kind '" + name + "' registered twice");
  // The entry holds only the name until find() or kinds() first needs the kind; build(i) then
  // replaces it with what `info` makes (and checks that it is complete and has this name).
  KindInfo unbuilt;
  unbuilt.name = std::move(name);
  kinds_.push_back(std::move(unbuilt));
  pending_.push_back(std::move(info));
}

void Registry::build(std::size_t i) const {
  if (!pending_[i]) return;
  KindInfo k = pending_[i]();
  if (k.name != kinds_[i].name)
    throw std::invalid_argument("scenario kind '" + kinds_[i].name + "' was registered, but its KindInfo is named '" + k.name + "'");
  if (!k.make || !k.table) throw std::invalid_argument("scenario kind '" + k.name + "' is incomplete");
  kinds_[i] = std::move(k);
  pending_[i] = nullptr;
}

const KindInfo* Registry::find(const std::string& name) const {
  // The whole search under the lock: build() of another kind moves into its entry.
  const std::lock_guard<std::mutex> lock(*mutex_);
  for (std::size_t i = 0; i < kinds_.size(); ++i)
    if (kinds_[i].name == name) {
      build(i);
      return &kinds_[i];
    }
  return nullptr;
}

const std::vector<KindInfo>& Registry::kinds() const {
  const std::lock_guard<std::mutex> lock(*mutex_);
  for (std::size_t i = 0; i < kinds_.size(); ++i) build(i);
  return kinds_;
}

std::vector<std::string> Registry::names() const {
  const std::lock_guard<std::mutex> lock(*mutex_);
  std::vector<std::string> out;
  for (const auto& k : kinds_) out.push_back(k.name);
  return out;
}

Registry builtin_registry() {
  Registry r;
  register_builtin_kinds(r);
  return r;
}

// ---- model errors at their key ------------------------------------------------------------

namespace {

bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The names in a model's message that may be key paths: "hub.inertia", "satellites[0].mass",
// "satellite_mass". A plain word counts only as the message's first word ("hub: ...").
std::vector<std::vector<std::string>> candidate_paths(const std::string& m) {
  std::vector<std::vector<std::string>> out;
  std::size_t i = 0;
  bool first = true;
  while (i < m.size()) {
    if (!(std::isalpha(static_cast<unsigned char>(m[i])) || m[i] == '_') || (i > 0 && name_char(m[i - 1]))) {
      ++i;
      continue;
    }
    std::vector<std::string> parts;
    bool structured = false;
    std::size_t j = i;
    while (true) {
      std::size_t k = j;
      while (k < m.size() && name_char(m[k])) ++k;
      std::string part = m.substr(j, k - j);
      if (part.find('_') != std::string::npos) structured = true;
      while (k + 2 < m.size() && m[k] == '[' && std::isdigit(static_cast<unsigned char>(m[k + 1]))) {
        std::size_t e = k + 1;
        while (e < m.size() && std::isdigit(static_cast<unsigned char>(m[e]))) ++e;
        if (e >= m.size() || m[e] != ']') break;
        part += m.substr(k, e + 1 - k);
        structured = true;
        k = e + 1;
      }
      parts.push_back(part);
      j = k;
      if (j + 1 < m.size() && m[j] == '.' && (std::isalpha(static_cast<unsigned char>(m[j + 1])) || m[j + 1] == '_')) {
        structured = true;
        ++j;
        continue;
      }
      break;
    }
    if (structured || first) out.push_back(parts);
    first = false;
    i = j;
  }
  return out;
}

// The node at `parts` (each "key" or "key[3]") below `from`; nullopt when any part is missing.
std::optional<Node> node_at(const Node& from, const std::vector<std::string>& parts, std::size_t count) {
  std::optional<Node> n = from;
  for (std::size_t p = 0; p < count && n; ++p) {
    std::string part = parts[p];
    std::vector<std::size_t> indices;
    while (!part.empty() && part.back() == ']') {
      const std::size_t open = part.rfind('[');
      indices.insert(indices.begin(), std::stoul(part.substr(open + 1, part.size() - open - 2)));
      part.resize(open);
    }
    n = n->is_map() ? n->find(part) : std::nullopt;
    for (std::size_t idx : indices) {
      if (!n || !n->is_list() || idx >= n->yaml().size()) return std::nullopt;
      n = n->elements()[idx];
    }
  }
  return n;
}

}  // namespace

void throw_model_error(const Node& root, const std::string& expected, const std::string& model_message) {
  std::optional<Node> best;
  std::size_t best_score = 0;
  auto consider = [&](const Node& base, const std::vector<std::string>& parts, std::size_t bonus) {
    // The longest leading part of the path that is in the file.
    for (std::size_t count = parts.size(); count > 0; --count) {
      if (auto n = node_at(base, parts, count)) {
        if (count + bonus > best_score) {
          best_score = count + bonus;
          best = n;
        }
        return;
      }
    }
  };
  for (const auto& parts : candidate_paths(model_message)) {
    consider(root, parts, 0);
    // The model's own numbering ("satellites[0]") may not be the file's: try without indices.
    std::vector<std::string> plain = parts;
    for (auto& p : plain) p = p.substr(0, p.find('['));
    if (plain != parts) consider(root, plain, 0);
    // The same name inside a top-level section ("satellite_mass" is model.satellite_mass).
    for (const std::string& section : root.keys())
      if (auto s = root.find(section); s && s->is_map()) {
        std::vector<std::string> nested{section};
        nested.insert(nested.end(), parts.begin(), parts.end());
        if (node_at(root, nested, 2)) consider(root, nested, 0);
      }
    if (best_score > 0) break;  // the first name the file has wins
  }
  // A component named in quotes ("reaction wheel 'wheel_y': axis must be ..."): the list
  // element of the file with that name, and the key after the quote when it has one.
  for (std::size_t q = model_message.find('\''); !best && q != std::string::npos; q = model_message.find('\'', q + 1)) {
    const std::size_t e = model_message.find('\'', q + 1);
    if (e == std::string::npos) break;
    const std::string name = model_message.substr(q + 1, e - q - 1);
    std::vector<Node> todo{root};
    std::size_t visited = 0;
    while (!todo.empty() && !best && ++visited < 10000) {
      const Node n = todo.back();
      todo.pop_back();
      if (n.is_map()) {
        if (const auto nm = n.find("name"); nm && nm->is_scalar() && nm->yaml().Scalar() == name && !n.path().empty()) {
          best = n;
          // The word after "'name': " may be one of its keys.
          std::size_t w = e + 1;
          while (w < model_message.size() && (model_message[w] == ':' || model_message[w] == ' ')) ++w;
          std::size_t we = w;
          while (we < model_message.size() && name_char(model_message[we])) ++we;
          if (const auto k = n.find(model_message.substr(w, we - w))) best = k;
          break;
        }
        for (const std::string& k : n.keys())
          if (auto c = n.find(k)) todo.push_back(*c);
      } else if (n.is_list()) {
        for (const Node& c : n.elements()) todo.push_back(c);
      }
    }
    q = e;
  }
  const Node& at = best ? *best : root;
  throw ScenarioError(format_error(root.file(), at.line(), at.path(), expected, model_message));
}

// ---- loading -----------------------------------------------------------------------------

LoadedScenario load_scenario_text(const std::string& text, const std::string& file_name, const Registry& registry) {
  const Node root = Node::load_string(text, file_name);
  if (!root.is_map()) root.fail("a mapping of scenario keys (name, kind, run, ...)");
  if (registry.names().empty()) root.fail("a build of kosmodyn with at least one scenario kind", "none registered");
  const std::string kind = root.choice("kind", registry.names());
  const KindInfo& info = *registry.find(kind);

  // `montecarlo` is read by `kosmodyn montecarlo` (scenario/campaign.hpp), not by a run: dropped
  // here for a kind whose own table does not read it (tether_spatial's does).
  if (root.has("montecarlo")) {
    const auto own = info.table->keys();
    if (std::find(own.begin(), own.end(), "montecarlo") == own.end()) {
      YAML::Node doc = root.yaml();  // a handle on the parsed document
      doc.remove("montecarlo");
    }
  }

  LoadedScenario out;
  out.file = file_name;
  out.sha256 = sha256_hex(text);
  const FieldTable<CommonSpec> common = common_table(registry.names());
  out.common = common.read(root.with_known_keys(info.table->keys()));
  try {
    out.job = info.make(root.with_known_keys(common.keys()), out.common);
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    // A model constructor refused a value the tables let through: still bad input, still one
    // line, at the key the model's message names.
    throw_model_error(root, "a consistent " + kind + " scenario", e.what());
  } catch (const std::domain_error& e) {
    throw_model_error(root, "a consistent " + kind + " scenario", e.what());
  }
  if (!out.job) throw std::logic_error("scenario kind '" + kind + "' returned no job");
  return out;
}

LoadedScenario load_scenario_file(const std::string& file_path, const Registry& registry) {
  return load_scenario_text(read_scenario_file(file_path), file_path, registry);
}

std::string sha256_hex(const std::string& bytes) {
  // GNU Nettle: no provider initialisation on the first digest of a process, which was OpenSSL
  // 3's ~1.3-2 ms of every `kosmodyn run` (docs/benchmarks.md, issue 18 §5). The same digests
  // (FIPS 180-4), checked against the NIST vectors and sha256sum on every shipped scenario.
  sha256_ctx ctx;
  sha256_init(&ctx);
  sha256_update(&ctx, bytes.size(), reinterpret_cast<const std::uint8_t*>(bytes.data()));
  std::uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * SHA256_DIGEST_SIZE);
  for (const std::uint8_t b : digest) {
    out += hex[b >> 4];
    out += hex[b & 0xF];
  }
  return out;
}

}  // namespace kosmodyn::scenario
