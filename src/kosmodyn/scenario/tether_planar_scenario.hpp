#pragma once
// Scenario kind `tether_planar`: the planar tethered-constellation deployment of the paper
// (sim/planar_deployment_system.hpp) under its nominal program, and the input of
// `kosmodyn design` (sim/program_designer.hpp). Keys: docs/tether_planar.md and the generated
// docs/scenario-reference.md.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/sim/planar_deployment_system.hpp"
#include "kosmodyn/sim/program_designer.hpp"

namespace kosmodyn::scenario {

/// One free parameter of the `design` section (bounds in SI; empty = defaults).
struct TetherDesignFreeSpec {
  std::string parameter;
  std::optional<double> lower, upper;
};
struct TetherDesignSpec {
  std::vector<TetherDesignFreeSpec> free;
  bool minimize_residual_speed = true;
  long long max_simulations = 400;
};

/// Everything a `tether_planar` file says besides the common keys.
struct TetherPlanarScenarioSpec {
  sim::PlanarDeploymentConfig config;
  std::optional<TetherDesignSpec> design;
};

KindInfo tether_planar_kind();

/// The loaded job; `kosmodyn design` reads its spec.
class TetherPlanarJob final : public Job {
 public:
  TetherPlanarJob(const TetherPlanarScenarioSpec& spec, const CommonSpec& common);
  sim::HybridSystem& system() override { return system_; }
  sim::Vector initial_state() const override { return system_.initial_state(); }
  std::vector<sim::Observer*> observers() override { return {&monitor_}; }
  void add_results(const sim::RunResult& result, nlohmann::json& results, std::vector<std::string>& warnings) const override;

  const TetherPlanarScenarioSpec& spec() const { return spec_; }
  const CommonSpec& common() const { return common_; }

 private:
  TetherPlanarScenarioSpec spec_;
  CommonSpec common_;
  sim::PlanarDeploymentSystem system_;
  sim::PlanarDeploymentMonitor monitor_;
};

/// summary.json "results" of a planar deployment (also used for the design report).
nlohmann::json planar_result_json(const sim::PlanarDeploymentResult& r);

/// The design request a `tether_planar` scenario describes (its `design` section, the run
/// horizon and integrator). Throws ScenarioError-free std::invalid_argument when the file has
/// no `design` section.
sim::DesignRequest design_request(const TetherPlanarJob& job);

/// A runnable `tether_planar` scenario file (YAML text) for a designed program: the same
/// model, initial conditions, targets, run and integrator keys, the designed parameter values,
/// and the design section kept (so the file can be designed again). Numbers are written so
/// that they read back as the same doubles.
std::string designed_scenario_yaml(const TetherPlanarJob& job, const sim::DesignResult& result);

/// The design report (design_report.json): what changed, the verdicts, the impulse.
nlohmann::json design_report_json(const TetherPlanarJob& job, const sim::DesignResult& result);

}  // namespace kosmodyn::scenario
