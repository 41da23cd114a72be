#include "kosmodyn/scenario/registry.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <cmath>
#include <limits>
#include <memory>
#include <openssl/evp.h>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/sim/integrator.hpp"

namespace kosmodyn::scenario {

const FieldTable<IntegratorSpec>& integrator_table() {
  // Defaults match sim::IntegratorOptions (sim/integrator.hpp).
  static const FieldTable<IntegratorSpec> table{
      "integrator",
      "Integration method and tolerances. The absolute tolerance is scaled per state component by the system "
      "(e.g. angles vs. lengths).",
      {
          choice(&IntegratorSpec::method, "method", sim::integrator_methods(), "dopri5", "Integration method"),
          quantity(&IntegratorSpec::rtol, "rtol", dim::none, 1e-9, Range::positive(), "Relative tolerance (adaptive methods)"),
          quantity(&IntegratorSpec::atol, "atol", dim::none, 1e-12, Range::positive(),
                   "Absolute tolerance (adaptive methods), times the system's per-component scale"),
          quantity(&IntegratorSpec::fixed_step_s, "fixed_step", dim::time, 1e-2, Range::positive(), "Step of the fixed-step method rk4"),
          optional_quantity(&IntegratorSpec::max_step_s, "max_step", dim::time, Range::positive(),
                            "Largest step of an adaptive method (default: unlimited)"),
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
        if (r.t_final_s / r.output_interval_s > 1e8) {
          node.child("output_interval")
              .fail("at most 1e8 output rows (t_final / output_interval)",
                    std::to_string(std::llround(r.t_final_s / r.output_interval_s)) + " rows");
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
  return o;
}

// ---- Registry ----------------------------------------------------------------------------

void Registry::add(KindInfo kind) {
  if (kind.name.empty() || !kind.make || !kind.table) throw std::invalid_argument("scenario kind '" + kind.name + "' is incomplete");
  if (find(kind.name)) throw std::invalid_argument("scenario kind '" + kind.name + "' registered twice");
  kinds_.push_back(std::move(kind));
}

const KindInfo* Registry::find(const std::string& name) const {
  for (const auto& k : kinds_)
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& k : kinds_) out.push_back(k.name);
  return out;
}

Registry builtin_registry() {
  Registry r;
  register_builtin_kinds(r);
  return r;
}

// ---- loading -----------------------------------------------------------------------------

LoadedScenario load_scenario_text(const std::string& text, const std::string& file_name, const Registry& registry) {
  const Node root = Node::load_string(text, file_name);
  if (!root.is_map()) root.fail("a mapping of scenario keys (name, kind, run, ...)");
  if (registry.kinds().empty()) root.fail("a build of kosmodyn with at least one scenario kind", "none registered");
  const std::string kind = root.choice("kind", registry.names());
  const KindInfo& info = *registry.find(kind);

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
    // line, but without a key path (the kind should check this in its table instead).
    throw ScenarioError(format_error(file_name, root.line(), "", "a consistent " + kind + " scenario", e.what()));
  } catch (const std::domain_error& e) {
    throw ScenarioError(format_error(file_name, root.line(), "", "a consistent " + kind + " scenario", e.what()));
  }
  if (!out.job) throw std::logic_error("scenario kind '" + kind + "' returned no job");
  return out;
}

LoadedScenario load_scenario_file(const std::string& file_path, const Registry& registry) {
  std::ifstream in(file_path, std::ios::binary);
  if (!in) {
    throw ScenarioError(file_path + ": expected a readable scenario file, got an error opening it (" +
                        std::strerror(errno) + ")");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return load_scenario_text(ss.str(), file_path, registry);
}

std::string sha256_hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &len, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed (OpenSSL EVP_Digest)");
  }
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * len);
  for (unsigned int i = 0; i < len; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 0xF];
  }
  return out;
}

}  // namespace kosmodyn::scenario
