#include "kosmodyn/scenario/tether_planar_scenario.hpp"

#include <cmath>
#include <sstream>

#include "kosmodyn/scenario/fields.hpp"

namespace kosmodyn::scenario {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct ModelSpecY {
  long long satellites = 3;
  double hub_inertia_kgm2 = 0, hub_radius_m = 0, satellite_mass_kg = 0;
};

struct TopSpec {
  ModelSpecY model;
  control::DeploymentProgram program;
  sim::PlanarDeploymentInitial initial;
  sim::PlanarDeploymentTargets targets;
  bool stop_at_t_end = false;
  std::optional<TetherDesignSpec> design;
};

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names{"phi", "t1", "t2", "k_v", "V_r", "omega0"};
  return names;
}

Dimension parameter_dimension(const std::string& name) {
  if (name == "phi") return dim::angle;
  if (name == "t1" || name == "t2") return dim::time;
  if (name == "k_v") return dim::damping;
  if (name == "V_r") return dim::velocity;
  return dim::angular_rate;  // omega0
}

std::string parameter_unit(const std::string& name) { return si_unit(parameter_dimension(name)); }

const FieldTable<ModelSpecY>& model_table() {
  static const FieldTable<ModelSpecY> t{
      "tether_planar.model",
      "The hub and the satellites (paper Table 1). The planar model: paper eqs. (1)-(8), N satellites.",
      {
          integer(&ModelSpecY::satellites, "satellites", 3LL, Range::at_least(2),
                  "Number N of satellites in the symmetric star (paper: 3)"),
          quantity(&ModelSpecY::hub_inertia_kgm2, "hub_inertia", dim::inertia, 320.0, Range::positive(),
                   "Hub moment of inertia J about the spin axis (paper Table 1: 320 kg m^2)"),
          quantity(&ModelSpecY::hub_radius_m, "hub_radius", dim::length, 2.0, Range::positive(),
                   "Hub radius r = tether attachment radius (paper Table 1: 2 m)"),
          quantity(&ModelSpecY::satellite_mass_kg, "satellite_mass", dim::mass, 20.0, Range::positive(),
                   "Mass m of one satellite (paper Table 1: 20 kg)"),
      }};
  return t;
}

const FieldTable<control::DeploymentProgram>& program_table() {
  using P = control::DeploymentProgram;
  static const FieldTable<P> t{
      "tether_planar.program",
      "The nominal program: relay thrust (paper eq. (9)), brake law (10), hub torque (11).",
      {
          quantity(&P::thrust_N, "thrust", dim::force, 2.0, Range::non_negative(), "Thrust F0 of each satellite (paper Table 1: 2 N)"),
          quantity(&P::thrust_angle_rad, "thrust_angle", dim::angle, kPi / 3.0, Range::closed(-kPi / 2.0, kPi / 2.0),
                   "Angle phi of the thrust from the tether, towards the spin (paper Table 1: pi/3)"),
          quantity(&P::t1_s, "t1", dim::time, 200.0, Range::non_negative(), "End of thrust arc 1 (paper Table 1: tau1 = 20)"),
          quantity(&P::t2_s, "t2", dim::time, 600.0, Range::positive(),
                   "End of braking: the reel locks, thrust arc 3 starts (paper Table 1: tau2 = 60)"),
          quantity(&P::brake_gain_kgps, "brake_gain", dim::damping, 0.202, Range::non_negative(),
                   "k_v of the brake law F_c = F_in + k_v l_dot (paper Table 1: 0.202 kg/s)"),
          quantity(&P::hub_gain_kgm2ps, "hub_gain", dim::torsional_damping, -100.0, Range{std::nullopt, 0.0, false, false},
                   "k_theta of M_theta = k_theta (theta_dot - theta_t_dot), <= 0; 0 = no hub control (paper Table 1: -100 kg m^2/s)"),
          quantity(&P::omega_end_radps, "omega_end", dim::angular_rate, 0.1, Range::positive(),
                   "Spin rate that ends thrust arc 3 (t_end) (paper Table 1: 0.1 1/s)"),
      },
      [](const Node& node, P& p) {
        if (!(p.t2_s > p.t1_s)) {
          node.child("t2").fail("a time after t1 = " + format_number(p.t1_s) + " s", format_number(p.t2_s) + " s");
        }
      }};
  return t;
}

const FieldTable<sim::PlanarDeploymentInitial>& initial_table() {
  using I = sim::PlanarDeploymentInitial;
  static const FieldTable<I> t{
      "tether_planar.initial",
      "State just after separation: theta = theta_t = 0, l_dot = V_r, both rates omega0 (paper §2).",
      {
          quantity(&I::l0_m, "length", dim::length, 0.2, Range::positive(),
                   "Initial tether length l0 (not given by the paper; the model is singular at 0; see docs/tether_planar.md)"),
          quantity(&I::separation_speed_mps, "separation_speed", dim::velocity, 0.1, Range::non_negative(),
                   "Relative separation speed V_r = l_dot(0) (paper Table 1: 0.1 m/s)"),
          quantity(&I::omega0_radps, "spin_rate", dim::angular_rate, 0.1, Range{},
                   "Initial spin rate omega0 of hub and tethers (paper Table 1: 0.1 1/s)"),
      }};
  return t;
}

const FieldTable<sim::PlanarDeploymentTargets>& targets_table() {
  using T = sim::PlanarDeploymentTargets;
  static const FieldTable<T> t{
      "tether_planar.targets",
      "End conditions and constraint limits (paper §3), with the tolerances they are checked to.",
      {
          quantity(&T::l_end_m, "length", dim::length, 1000.0, Range::positive(), "Required length l_end at the end of braking (paper: 1 km)"),
          quantity(&T::l_end_tolerance_m, "length_tolerance", dim::length, 0.01, Range::positive(), "Allowed |l(t2) - l_end|"),
          quantity(&T::residual_speed_bound_mps, "residual_speed_bound", dim::velocity, 0.08, Range::positive(),
                   "Allowed l_dot(t2): the brake law never reaches 0 by itself; the reel arrests the rest"),
          quantity(&T::tension_min_N, "tension_min", dim::force, 0.2, Range::non_negative(),
                   "F_min, the smallest brake force of the deployer (paper Table 1: 0.2 N)"),
          quantity(&T::omega_end_tolerance_radps, "spin_tolerance", dim::angular_rate, 1e-6, Range::positive(),
                   "Allowed |theta_dot - omega_end| and |theta_t_dot - omega_end| at t_end"),
      }};
  return t;
}

template <class S>
Field<S> bound_field(std::optional<double> S::*member, const std::string& key, const std::string& description) {
  FieldDoc doc{key, "quantity in the unit of the parameter", "rad, s, kg/s, m/s or rad/s", "", "optional", description};
  return {doc, [=](const Node& parent, S& out) {
            if (auto c = parent.find(key)) out.*member = c->as_quantity(parameter_dimension(out.parameter));
          }};
}

const FieldTable<TetherDesignFreeSpec>& free_table() {
  using F = TetherDesignFreeSpec;
  static const FieldTable<F> t{
      "tether_planar.design.free[]",
      "One free parameter of the design and its search bounds.",
      {
          choice(&F::parameter, "parameter", parameter_names(), required,
                 "phi (thrust angle), t1, t2, k_v (brake gain), V_r (separation speed), omega0 (initial spin)"),
          bound_field(&F::lower, "lower", "Lower bound (default: start/4; V_r 0; phi 0.05 rad)"),
          bound_field(&F::upper, "upper", "Upper bound (default: 4 x start; V_r 4 x start + 0.1 m/s; phi pi/2 - 0.05 rad)"),
      },
      [](const Node& node, F& f) {
        if (f.lower && f.upper && !(*f.lower < *f.upper)) {
          node.child("upper").fail("a bound above lower = " + format_number(*f.lower) + " " + parameter_unit(f.parameter),
                                   format_number(*f.upper));
        }
      }};
  return t;
}

const FieldTable<TetherDesignSpec>& design_table() {
  using D = TetherDesignSpec;
  static const FieldTable<D> t{
      "tether_planar.design",
      "Input of `kosmodyn design`: the free parameters; the targets are in `targets`, the horizon is run.t_final.",
      {
          section_list(&D::free, "free", free_table(), "Free parameters (at least one, each at most once)"),
          boolean(&D::minimize_residual_speed, "minimize_residual_speed", true,
                  "With >= 2 free parameters, minimise l_dot(t2) (the arrest impulse) besides meeting the bound"),
          integer(&D::max_simulations, "max_simulations", 400LL, Range::at_least(10), "Levenberg-Marquardt budget (runs)"),
      },
      [](const Node& node, D& d) {
        if (d.free.empty()) node.child("free", "a list of free parameters").fail("at least one free parameter", "an empty list");
        for (std::size_t i = 0; i < d.free.size(); ++i) {
          for (std::size_t j = 0; j < i; ++j) {
            if (d.free[i].parameter == d.free[j].parameter) {
              node.child("free").fail("each parameter at most once", "'" + d.free[i].parameter + "' twice");
            }
          }
        }
      }};
  return t;
}

const FieldTable<TopSpec>& top_table() {
  static const FieldTable<TopSpec> t{
      "tether_planar",
      "Planar deployment of a hub-and-spoke tethered constellation under the paper's nominal program (docs/tether_planar.md).",
      {
          section(&TopSpec::model, "model", model_table(), "Hub and satellites"),
          section(&TopSpec::program, "program", program_table(), "Nominal program (paper eqs. (9)-(11))"),
          section(&TopSpec::initial, "initial", initial_table(), "Initial conditions after separation"),
          section(&TopSpec::targets, "targets", targets_table(), "End conditions and constraint limits"),
          boolean(&TopSpec::stop_at_t_end, "stop_at_t_end", false, "End the run at t_end instead of run.t_final"),
          optional_section(&TopSpec::design, "design", design_table(), "Free parameters for `kosmodyn design`"),
      },
      [](const Node& node, TopSpec& s) {
        if (!(s.targets.l_end_m > s.initial.l0_m)) {
          node.child("targets").child("length").fail("a length above initial.length = " + format_number(s.initial.l0_m) + " m",
                                                     format_number(s.targets.l_end_m) + " m");
        }
      }};
  return t;
}

TetherPlanarScenarioSpec to_spec(const TopSpec& t) {
  TetherPlanarScenarioSpec s;
  s.config.model.satellite_count = static_cast<int>(t.model.satellites);
  s.config.model.hub_inertia_kgm2 = t.model.hub_inertia_kgm2;
  s.config.model.hub_radius_m = t.model.hub_radius_m;
  s.config.model.satellite_mass_kg = t.model.satellite_mass_kg;
  s.config.program = t.program;
  s.config.initial = t.initial;
  s.config.targets = t.targets;
  s.config.stop_at_t_end = t.stop_at_t_end;
  s.design = t.design;
  return s;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string q(double v, const std::string& unit) {
  const std::string n = format_number(v);
  return unit.empty() || unit == "1" ? n : n + " " + unit;
}

}  // namespace

TetherPlanarJob::TetherPlanarJob(const TetherPlanarScenarioSpec& spec, const CommonSpec& common)
    : Job(common), spec_(spec), common_(common), system_(spec.config), monitor_(system_) {}

nlohmann::json planar_result_json(const sim::PlanarDeploymentResult& r) {
  using nlohmann::json;
  json j;
  j["completed"] = r.completed;
  j["failure"] = r.failure;
  j["all_constraints_met"] = r.all_constraints_met();
  j["end_of_braking"] = {{"time_s", number_or_null(r.end_of_braking_time_s)},
                         {"length_m", number_or_null(r.end_of_braking_length_m)},
                         {"speed_mps", number_or_null(r.end_of_braking_speed_mps)},
                         {"arrest_impulse_per_tether_Ns", number_or_null(r.arrest_impulse_Ns)},
                         {"spin_rate_after_arrest_radps", number_or_null(r.spin_at_end_of_braking_radps)}};
  j["t_end_s"] = number_or_null(r.t_end_s);
  j["at_t_end"] = {{"theta_dot_radps", number_or_null(r.theta_dot_at_t_end_radps)},
                   {"theta_t_dot_radps", number_or_null(r.theta_t_dot_at_t_end_radps)}};
  j["final"] = {{"time_s", number_or_null(r.t_final_s)},
                {"length_m", number_or_null(r.final_length_m)},
                {"theta_dot_radps", number_or_null(r.final_theta_dot_radps)},
                {"theta_t_dot_radps", number_or_null(r.final_theta_t_dot_radps)}};
  json mins = json::object();
  for (int k = 0; k < 4; ++k) {
    mins[control::phase_name(static_cast<control::DeploymentPhase>(k))] = number_or_null(r.min_tension_N[k]);
  }
  j["min_tension_N_by_phase"] = mins;
  j["min_tension_note"] = "minimum over the recorded samples (output grid and event instants) of each phase";
  j["min_l_dot_mps"] = number_or_null(r.min_l_dot_mps);
  j["max_abs_misalignment_rad"] = r.max_abs_misalignment_rad;
  j["reel_stalls"] = r.reel_stalls;
  json verdicts = json::array();
  for (const auto& v : r.verdicts) {
    verdicts.push_back({{"constraint", v.name},
                        {"satisfied", v.satisfied},
                        {"evaluated", v.evaluated},
                        {"first_violation_time_s", number_or_null(v.first_violation_time_s)},
                        {"worst_value", number_or_null(v.worst_value)},
                        {"limit", number_or_null(v.limit)},
                        {"detail", v.detail}});
  }
  j["constraints"] = verdicts;
  return j;
}

void TetherPlanarJob::add_results(const sim::RunResult& result, nlohmann::json& results,
                                  std::vector<std::string>& warnings) const {
  const sim::Vector x_end = result.x_end.size() == 6 ? result.x_end : system_.initial_state();
  const sim::PlanarDeploymentResult r = system_.finish(result, x_end);
  results = planar_result_json(r);
  // The geometry a viewer needs to draw the star from l, theta, theta_t (report playback).
  results["model"] = {{"satellite_count", spec_.config.model.satellite_count},
                      {"hub_radius", spec_.config.model.hub_radius_m}};
  if (!r.failure.empty()) warnings.push_back("deployment failed: " + r.failure);
  for (const auto& v : r.verdicts) {
    if (!v.satisfied) warnings.push_back("constraint violated: " + v.name + ": " + v.detail);
  }
}

KindInfo tether_planar_kind() {
  return {"tether_planar", "Planar deployment of a tethered constellation (paper eqs. (1)-(11)).", &top_table(),
          [](const Node& root, const CommonSpec& common) -> std::unique_ptr<Job> {
            return std::make_unique<TetherPlanarJob>(to_spec(top_table().read(root)), common);
          }};
}

sim::DesignRequest design_request(const TetherPlanarJob& job) {
  const auto& spec = job.spec();
  if (!spec.design) {
    throw std::invalid_argument("scenario '" + job.common().name +
                                "' has no `design` section: name the free parameters there (design: {free: [{parameter: t1}, ...]})");
  }
  sim::DesignRequest q;
  q.start = spec.config;
  q.run_options = job.run_options();
  q.minimize_residual_speed = spec.design->minimize_residual_speed;
  q.max_function_evaluations = static_cast<int>(spec.design->max_simulations);
  for (const auto& f : spec.design->free) {
    sim::FreeParameter p;
    p.which = sim::parameter_from_name(f.parameter);
    if (f.lower) p.lower = *f.lower;
    if (f.upper) p.upper = *f.upper;
    q.free.push_back(p);
  }
  return q;
}

std::string designed_scenario_yaml(const TetherPlanarJob& job, const sim::DesignResult& d) {
  const CommonSpec& c = job.common();
  const sim::PlanarDeploymentConfig& k = d.designed;
  std::ostringstream y;
  y << "# Written by `kosmodyn design` from " << quoted(c.name) << ". " << (d.feasible ? "Feasible" : "NOT feasible")
    << ": " << d.message << "\n";
  for (const auto& ch : d.changes) {
    y << "#   " << ch.name << ": " << format_number(ch.before) << " -> " << format_number(ch.after) << " "
      << parameter_unit(ch.name) << "\n";
  }
  y << "name: " << quoted(c.name + "_designed") << "\n";
  y << "description: " << quoted("Designed program (" + d.method + ") from: " + c.description) << "\n";
  y << "kind: tether_planar\n";
  y << "integrator:\n  method: " << c.integrator.method << "\n  rtol: " << format_number(c.integrator.rtol)
    << "\n  atol: " << format_number(c.integrator.atol) << "\n  fixed_step: " << q(c.integrator.fixed_step_s, "s") << "\n";
  if (c.integrator.max_step_s) y << "  max_step: " << q(*c.integrator.max_step_s, "s") << "\n";
  if (c.integrator.max_steps != IntegratorSpec{}.max_steps) y << "  max_steps: " << c.integrator.max_steps << "\n";
  y << "run:\n  t_final: " << q(c.run.t_final_s, "s") << "\n  output_interval: " << q(c.run.output_interval_s, "s") << "\n";
  y << "model:\n  satellites: " << k.model.satellite_count << "\n  hub_inertia: " << q(k.model.hub_inertia_kgm2, "kg m^2")
    << "\n  hub_radius: " << q(k.model.hub_radius_m, "m") << "\n  satellite_mass: " << q(k.model.satellite_mass_kg, "kg") << "\n";
  y << "program:\n  thrust: " << q(k.program.thrust_N, "N") << "\n  thrust_angle: " << q(k.program.thrust_angle_rad, "rad")
    << "\n  t1: " << q(k.program.t1_s, "s") << "\n  t2: " << q(k.program.t2_s, "s") << "\n  brake_gain: "
    << q(k.program.brake_gain_kgps, "kg/s") << "\n  hub_gain: " << q(k.program.hub_gain_kgm2ps, "N m s/rad")
    << "\n  omega_end: " << q(k.program.omega_end_radps, "rad/s") << "\n";
  y << "initial:\n  length: " << q(k.initial.l0_m, "m") << "\n  separation_speed: " << q(k.initial.separation_speed_mps, "m/s")
    << "\n  spin_rate: " << q(k.initial.omega0_radps, "rad/s") << "\n";
  y << "targets:\n  length: " << q(k.targets.l_end_m, "m") << "\n  length_tolerance: " << q(k.targets.l_end_tolerance_m, "m")
    << "\n  residual_speed_bound: " << q(k.targets.residual_speed_bound_mps, "m/s") << "\n  tension_min: "
    << q(k.targets.tension_min_N, "N") << "\n  spin_tolerance: " << q(k.targets.omega_end_tolerance_radps, "rad/s") << "\n";
  y << "stop_at_t_end: " << (job.spec().config.stop_at_t_end ? "true" : "false") << "\n";
  if (job.spec().design) {
    const auto& ds = *job.spec().design;
    y << "design:\n  minimize_residual_speed: " << (ds.minimize_residual_speed ? "true" : "false")
      << "\n  max_simulations: " << ds.max_simulations << "\n  free:\n";
    for (const auto& f : ds.free) {
      y << "    - parameter: " << f.parameter << "\n";
      const std::string u = parameter_unit(f.parameter);
      if (f.lower) y << "      lower: " << q(*f.lower, u) << "\n";
      if (f.upper) y << "      upper: " << q(*f.upper, u) << "\n";
    }
  }
  return y.str();
}

nlohmann::json design_report_json(const TetherPlanarJob& job, const sim::DesignResult& d) {
  using nlohmann::json;
  json j;
  j["scenario"] = job.common().name;
  j["feasible"] = d.feasible;
  j["message"] = d.message;
  j["binding_constraint"] = d.binding_constraint;
  j["method"] = d.method;
  j["simulations"] = d.simulations;
  json ch = json::array();
  for (const auto& c : d.changes) {
    ch.push_back({{"parameter", c.name}, {"before", c.before}, {"after", c.after}, {"unit", parameter_unit(c.name)},
                  {"relative_change", c.before != 0.0 ? json((c.after - c.before) / c.before) : json(nullptr)}});
  }
  j["changes"] = ch;
  j["arrest_impulse_per_tether_Ns"] = number_or_null(d.verification.arrest_impulse_Ns);
  j["verification"] = planar_result_json(d.verification);
  return j;
}

}  // namespace kosmodyn::scenario
