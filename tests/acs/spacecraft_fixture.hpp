#pragma once
// Helpers for the spacecraft-assembly tests: a scenario text with the common keys and a free body
// in a high inertial-reference orbit (no disturbance), and a run that keeps every output row.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kosmodyn/scenario/registry.hpp"
#include "kosmodyn/scenario/spacecraft_scenario.hpp"
#include "kosmodyn/sim/simulate.hpp"
#include "kosmodyn/sim/spacecraft/spacecraft_system.hpp"

namespace kosmodyn::testing {

/// The head of a spacecraft scenario: a body with inertia `moments` and no disturbance torque,
/// attitude and rate relative to the inertial frame. Append actuators/sensors/flight_software.
inline std::string spacecraft_head(const std::string& integrator, double t_final, double output, const std::string& moments,
                                   const std::string& angles = "[0, 0, 0]", const std::string& rate = "[0, 0, 0]",
                                   double base_period = 0.1) {
  return "name: t\nkind: spacecraft\nintegrator: " + integrator + "\nrun: {t_final: " + std::to_string(t_final) +
         ", output_interval: " + std::to_string(output) +
         "}\nconstants: modern\norbit: {altitude: 20000 km, inclination: 30 deg, j2: false}\n"
         "spacecraft: {mass: 100 kg, moments_of_inertia: " +
         moments + "}\nattitude: {reference: inertial, angles: " + angles + ", rate: " + rate +
         "}\ndisturbances: {gravity_gradient: false}\nclock: {base_period: " + std::to_string(base_period) + "}\n";
}

/// Every output row (time and state), and the outputs by signal name.
class RowKeeper final : public sim::Observer {
 public:
  explicit RowKeeper(const sim::HybridSystem& sys) : sys_(sys), decls_(sys.signals()) { y_.resize(static_cast<Eigen::Index>(decls_.size())); }
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    if (reason == sim::OutputReason::Sample || reason == sim::OutputReason::EventBefore) return;
    t_.push_back(t);
    x_.push_back(x);
    sys_.outputs(t, x, y_);
    rows_.push_back(y_);
  }
  std::size_t signal(const std::string& name) const {
    for (std::size_t i = 0; i < decls_.size(); ++i)
      if (decls_[i].name == name) return i;
    ADD_FAILURE() << "no signal " << name;
    return 0;
  }
  std::vector<double> series(const std::string& name) const {
    const std::size_t k = signal(name);
    std::vector<double> out;
    for (const auto& r : rows_) out.push_back(r[static_cast<Eigen::Index>(k)]);
    return out;
  }
  const std::vector<double>& t() const { return t_; }
  const std::vector<sim::Vector>& x() const { return x_; }

 private:
  const sim::HybridSystem& sys_;
  std::vector<sim::SignalDecl> decls_;
  sim::Vector y_;
  std::vector<double> t_;
  std::vector<sim::Vector> x_;
  std::vector<sim::Vector> rows_;
};

struct LoadedRun {
  scenario::LoadedScenario loaded;
  sim::spacecraft::SpacecraftSystem* system = nullptr;
};
inline LoadedRun load(const std::string& text) {
  LoadedRun r{scenario::load_scenario_text(text, "test.yaml", scenario::builtin_registry()), nullptr};
  r.system = dynamic_cast<sim::spacecraft::SpacecraftSystem*>(&r.loaded.job->system());
  return r;
}

/// Runs a loaded scenario with its job's own observers (the recorder of the run's results) and
/// `obs`; the run must complete.
inline sim::RunResult run(LoadedRun& r, std::vector<sim::Observer*> obs = {}) {
  for (sim::Observer* o : r.loaded.job->observers()) obs.push_back(o);
  sim::RunResult res = sim::simulate(*r.system, r.loaded.job->initial_state(), r.loaded.job->run_options(), obs);
  EXPECT_TRUE(res.ok) << res.failure;
  return res;
}

/// The text of a shipped scenario, scenarios/acs/NAME.
inline std::string scenario_text(const std::string& name) {
  std::ifstream in(std::string(KOSMODYN_SOURCE_DIR) + "/scenarios/acs/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace kosmodyn::testing
