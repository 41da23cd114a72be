#include "kosmodyn/sim/summary.hpp"

#include "kosmodyn/sim/atomic_file.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "kosmodyn/sim/recorder.hpp"
#include "kosmodyn/version.hpp"

namespace kosmodyn::sim {

namespace {

nlohmann::json vec3_json(const Eigen::Vector3d& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

bool finite(const Vector& x) { return x.size() == 0 || x.allFinite(); }

// Energy and angular-momentum audit between the initial and the end state.
nlohmann::json invariants_json(const HybridSystem& system, double t0, const Vector& x0, double t1, const Vector& x1) {
  const double e0 = system.energy(t0, x0);
  const double e1 = system.energy(t1, x1);
  const Eigen::Vector3d h0 = system.angular_momentum_I(t0, x0);
  const Eigen::Vector3d h1 = system.angular_momentum_I(t1, x1);
  nlohmann::json j;
  j["energy_initial_J"] = e0;
  j["energy_final_J"] = e1;
  // Relative to |E0| when it is not zero; a zero-energy system reports the absolute change.
  j["energy_drift"] = e0 != 0.0 ? (e1 - e0) / std::abs(e0) : e1 - e0;
  j["energy_drift_is_relative"] = e0 != 0.0;
  j["angular_momentum_initial_I_Nms"] = vec3_json(h0);
  j["angular_momentum_final_I_Nms"] = vec3_json(h1);
  const double n0 = h0.norm();
  j["angular_momentum_drift"] = n0 != 0.0 ? (h1 - h0).norm() / n0 : (h1 - h0).norm();
  j["angular_momentum_drift_is_relative"] = n0 != 0.0;
  return j;
}

}  // namespace

bool all_numbers_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_array() || j.is_object()) {
    for (const auto& e : j)
      if (!all_numbers_finite(e)) return false;
  }
  return true;
}

nlohmann::json make_summary(const SummaryInputs& in) {
  if (!in.system || !in.options || !in.result) throw std::invalid_argument("make_summary: system, options and result are required");
  const HybridSystem& sys = *in.system;
  const RunOptions& opt = *in.options;
  const RunResult& res = *in.result;

  nlohmann::json s;
  s["kosmodyn_version"] = kVersion;
  s["scenario"] = {{"file", in.metadata.scenario_file},
                   {"sha256", in.metadata.scenario_sha256},
                   {"name", in.metadata.scenario_name},
                   {"kind", in.metadata.kind},
                   {"description", in.metadata.description}};
  nlohmann::json integ = {{"method", opt.integrator.method},
                          {"rtol", opt.integrator.rtol},
                          {"atol", opt.integrator.atol},
                          {"fixed_step_s", opt.integrator.fixed_step_s}};
  integ["max_step_s"] = std::isfinite(opt.integrator.max_step_s) ? nlohmann::json(opt.integrator.max_step_s) : nlohmann::json(nullptr);
  s["integrator"] = integ;

  nlohmann::json run;
  run["ok"] = res.ok;
  if (!res.ok) run["failure"] = res.failure;
  run["t0_s"] = opt.t0_s;
  run["t_final_s"] = opt.t_final_s;
  run["t_end_s"] = res.t_end_s;
  run["output_interval_s"] = opt.output_interval_s;
  run["wall_time_s"] = res.wall_time_s;
  run["steps"] = res.stats.steps;
  run["rejected_steps"] = res.stats.rejected_steps;
  run["rhs_evaluations"] = res.stats.rhs_evaluations;
  run["jacobian_evaluations"] = res.stats.jacobian_evaluations;
  run["output_rows"] = in.output_rows;
  s["run"] = run;

  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : res.events) events.push_back({{"t_s", e.t_s}, {"name", e.name}, {"index", e.index}});
  s["events"] = events;

  const bool end_state_ok = static_cast<std::size_t>(res.x_end.size()) == sys.state_size() && finite(res.x_end);
  if (end_state_ok) {
    const auto signals = sys.signals();
    Vector y(static_cast<Eigen::Index>(signals.size()));
    sys.outputs(res.t_end_s, res.x_end, y);
    check_outputs_finite(signals, res.t_end_s, y);
    nlohmann::json fin = nlohmann::json::object();
    for (std::size_t i = 0; i < signals.size(); ++i)
      fin[signals[i].name] = {{"value", y[static_cast<Eigen::Index>(i)]}, {"unit", signals[i].unit}};
    s["final"] = fin;
    if (sys.has_invariants() && in.x0 && finite(*in.x0)) {
      nlohmann::json inv = invariants_json(sys, opt.t0_s, *in.x0, res.t_end_s, res.x_end);
      if (all_numbers_finite(inv)) s["invariants"] = inv;
    }
  }
  s["results"] = in.results.is_null() ? nlohmann::json::object() : in.results;
  s["warnings"] = in.warnings;
  return s;
}

void write_summary(const nlohmann::json& summary, const std::string& path) {
  if (!all_numbers_finite(summary)) throw std::domain_error("summary.json would contain a non-finite number");
  // Through a temporary file: a full disk or an interruption never leaves half a summary.
  write_file_atomically(path, summary.dump(2) + "\n");
}

}  // namespace kosmodyn::sim
