#pragma once
// Scenario kinds: the top-level key `kind:` selects one; each kind turns the checked YAML tree
// into a Job (a system, its initial state, run options, and kind-specific results).
//
// Keys every kind shares (read here, documented in docs/scenario-reference.md):
//   name, description, kind, integrator: {method, rtol, atol, fixed_step, max_step},
//   run: {t_final, output_interval}
//
// How to write a kind (example: "damper"), in your own files scenario/damper_scenario.{hpp,cpp}:
//
//   // damper_scenario.hpp
//   #include "kosmodyn/scenario/registry.hpp"
//   namespace kosmodyn::scenario { KindInfo damper_kind(); }
//
//   // damper_scenario.cpp
//   struct DamperScenarioSpec { double mass_kg = 0; Eigen::Vector3d x0{}; };
//   const FieldTable<DamperScenarioSpec>& damper_scenario_table() {
//     static const FieldTable<DamperScenarioSpec> t{"damper", "Top-level keys of kind `damper`.", {
//       quantity(&DamperScenarioSpec::mass_kg, "mass", dim::mass, required, Range::positive(), "Mass"),
//       vec3(&DamperScenarioSpec::x0, "initial_position", dim::length, Eigen::Vector3d::Zero(), "Start"),
//     }};
//     return t;
//   }
//   class DamperJob final : public Job {
//    public:
//     DamperJob(const DamperScenarioSpec& s, const CommonSpec& c)
//         : Job(c), system_(/* model from s */) {}
//     sim::HybridSystem& system() override { return system_; }
//     sim::Vector initial_state() const override { ... }
//     void add_results(const sim::RunResult& r, nlohmann::json& results,
//                      std::vector<std::string>& warnings) const override { results["peak"] = ...; }
//    private:
//     DamperSystem system_;
//   };
//   KindInfo damper_kind() {
//     return {"damper", "A spring-mass damper.", &damper_scenario_table(),
//             [](const Node& root, const CommonSpec& common) -> std::unique_ptr<Job> {
//               // `root` already accepts the common keys; the table rejects everything else.
//               return std::make_unique<DamperJob>(damper_scenario_table().read(root), common);
//             }};
//   }
//
// and add ONE include and ONE line `registry.add(damper_kind());` to register_builtin_kinds() in
// scenario/builtin_kinds.cpp. Errors: throw ScenarioError through node.fail(expected, got)
// (never std::runtime_error for bad input), so the message carries the file, line and key.
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kosmodyn/scenario/fields.hpp"
#include "kosmodyn/scenario/node.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/system.hpp"

namespace kosmodyn::scenario {

struct IntegratorSpec {
  std::string method;
  double rtol = 0, atol = 0, fixed_step_s = 0;
  std::optional<double> max_step_s;
  long long max_steps = 100'000'000;  ///< step budget (sim::IntegratorOptions::max_steps)
};
struct RunSpec {
  double t_final_s = 0;
  double output_interval_s = 0;
};
/// The keys every scenario has.
struct CommonSpec {
  std::string name;
  std::string description;
  std::string kind;
  IntegratorSpec integrator;
  RunSpec run;
};

const FieldTable<IntegratorSpec>& integrator_table();
const FieldTable<RunSpec>& run_table();
/// Top-level common keys (name, description, kind, integrator, run). `kind` is documented
/// here with the registered kinds as its choices.
FieldTable<CommonSpec> common_table(const std::vector<std::string>& kinds);

/// sim::RunOptions from the common keys (t0 = 0).
sim::RunOptions make_run_options(const CommonSpec& common);

/// A loaded scenario, ready to run. Owns its system.
class Job {
 public:
  explicit Job(const CommonSpec& common) : options_(make_run_options(common)) {}
  virtual ~Job() = default;
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  virtual sim::HybridSystem& system() = 0;
  virtual sim::Vector initial_state() const = 0;
  /// Options for simulate(); from the common keys, possibly adjusted by the kind.
  const sim::RunOptions& run_options() const { return options_; }
  /// Observers the kind needs during the run (constraint monitors, audits); not owned by the
  /// caller. Default: none.
  virtual std::vector<sim::Observer*> observers() { return {}; }
  /// After the run (also after a failed one: check result.ok): kind-specific entries into
  /// `results` (summary.json "results") and human-readable warnings.
  virtual void add_results(const sim::RunResult& /*result*/, nlohmann::json& /*results*/,
                           std::vector<std::string>& /*warnings*/) const {}

 protected:
  sim::RunOptions options_;
};

using JobFactory = std::function<std::unique_ptr<Job>(const Node& root, const CommonSpec& common)>;

struct KindInfo {
  std::string name;         ///< the value of `kind:`
  std::string description;  ///< one line, for `kosmodyn schema` and error messages
  const TableDoc* table = nullptr;  ///< the kind's own top-level keys (besides the common ones)
  JobFactory make;
};

class Registry {
 public:
  /// Throws std::invalid_argument for a duplicate or incomplete kind (a programming error).
  void add(KindInfo kind);
  const KindInfo* find(const std::string& name) const;
  std::vector<std::string> names() const;
  /// Every kind, each built (see add_lazy).
  const std::vector<KindInfo>& kinds() const;

  // ---- kinds built on first use (issue 18 §5)
  /// Registers kind `name` without building it: `info` (e.g. rigid_body_kind, which builds the
  /// kind's key tables) is called once, when find(name) or kinds() first needs it; a run loads
  /// one kind, so the others' tables are never built. Throws std::invalid_argument for a
  /// duplicate name, and at that first use if `info` returns another name or an incomplete kind.
  void add_lazy(std::string name, std::function<KindInfo()> info);

 private:
  void build(std::size_t i) const;  // kinds_[i] from pending_[i], if still pending (mutex_ held)
  mutable std::vector<KindInfo> kinds_;
  mutable std::vector<std::function<KindInfo()>> pending_;  // per kind: set while not yet built
  std::shared_ptr<std::mutex> mutex_ = std::make_shared<std::mutex>();  // find() from threads
};

/// Registers every built-in kind (scenario/builtin_kinds.cpp: one explicit line per kind).
void register_builtin_kinds(Registry& registry);
/// A registry with the built-in kinds.
Registry builtin_registry();

/// The result of loading a scenario file.
struct LoadedScenario {
  std::string file;     ///< path as given
  std::string sha256;   ///< hex SHA-256 of the file's bytes
  CommonSpec common;
  std::unique_ptr<Job> job;
};

/// A model constructor refused a value the tables let through (std::invalid_argument or
/// std::domain_error, `model_message`): throws the ScenarioError for it at the key it is about.
/// Model messages name their parameter ("hub.inertia: ...", "satellite_mass (m) must be ...");
/// the key is the first such name that is a key path of the file, directly or inside one of its
/// top-level sections (the longest part of it that is in the file). Only when no name matches
/// is it reported at the top level.
[[noreturn]] void throw_model_error(const Node& root, const std::string& expected, const std::string& model_message);

/// Reads, checks and builds a scenario. Throws ScenarioError (one line) for any bad input.
LoadedScenario load_scenario_text(const std::string& text, const std::string& file_name, const Registry& registry);
LoadedScenario load_scenario_file(const std::string& file_path, const Registry& registry);

/// Hex SHA-256 of bytes (GNU Nettle).
std::string sha256_hex(const std::string& bytes);

}  // namespace kosmodyn::scenario
