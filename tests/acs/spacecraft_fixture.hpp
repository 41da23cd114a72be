#pragma once
// Helpers for the spacecraft-assembly tests: a scenario text with the common keys and a free body
// in a high inertial-reference orbit (no disturbance), and a run that keeps every output row.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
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

// ---- builders shared by the component families' tests ----------------------------------------------

/// `text` with the first `from` replaced by `to` (`from` must be there).
/// A run of rows [first, last] where an axis_select's `selected` output is 1 (the axis handed over).
struct Interval {
  std::size_t first = 0, last = 0;  ///< rows with selected = 1
};
/// The runs of rows where `selected` is 1 (test_jet_handover, test_loop_handover).
inline std::vector<Interval> handed_over(const std::vector<double>& selected) {
  std::vector<Interval> out;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    if (selected[i] < 0.5) continue;
    if (out.empty() || out.back().last + 1 != i) out.push_back({i, i});
    out.back().last = i;
  }
  return out;
}

inline std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "pattern not found: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// `text` must fail to load with a message containing every one of `words` (and, with
/// `names_the_file`, the file and line: "test.yaml:").
inline void expect_load_fails_with_all(const std::string& text, const std::vector<std::string>& words, bool names_the_file = false) {
  try {
    load(text);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const std::exception& e) {
    for (const std::string& what : words) EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    if (names_the_file) {
      EXPECT_NE(std::string(e.what()).find("test.yaml:"), std::string::npos) << e.what();
    }
  }
}

/// `text` must fail to load with a message containing `what` (and, with `names_the_file`, the file
/// and line: "test.yaml:").
inline void expect_load_fails(const std::string& text, const std::string& what, bool names_the_file = false) {
  expect_load_fails_with_all(text, {what}, names_the_file);
}

/// The message with which `text` fails to load, or "(accepted)" when it loads: for the checks of
/// a message's exact wording or of several of its parts. With Error = scenario::ScenarioError, only
/// the loader's own error counts (any other exception goes on and fails the test).
template <class Error = std::exception>
std::string load_error(const std::string& text) {
  try {
    load(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

/// A run's results as summary.json records them (the job's add_results).
inline nlohmann::json results_of(LoadedRun& r, const sim::RunResult& res) {
  nlohmann::json results;
  std::vector<std::string> warnings;
  r.loaded.job->add_results(res, results, warnings);
  return results;
}

/// The outputs after the tick at t = 0 (the flight software has run once), by signal name.
class FirstTick {
 public:
  explicit FirstTick(LoadedRun& r) : x_(r.loaded.job->initial_state()) {
    sim::HybridSystem& sys = *r.system;
    sys.on_sample(0, 0, 0.0, x_);
    y_.resize(static_cast<Eigen::Index>(sys.signals().size()));
    sys.outputs(0.0, x_, y_);
    names_.emplace(sys);
  }
  const sim::Vector& x() const { return x_; }
  double get(const std::string& name) const { return y_[static_cast<Eigen::Index>(names_->signal(name))]; }
  math::Vec3 get3(const std::string& name) const { return {get(name + ".x"), get(name + ".y"), get(name + ".z")}; }

 private:
  sim::Vector x_, y_;
  std::optional<RowKeeper> names_;
};

// ---- CMGs (tests/acs/test_cmgs.cpp, test_cmg_failures.cpp, test_cmg_double_gimbal.cpp) ----

/// Text of pyramid member k (0..3): its command signal, or its further keys (", key: value ...").
using CmgMemberText = std::function<std::string(int k)>;
/// Member k reads prefix + k + suffix, e.g. ("s.rates[", "]") or ("p", ".value").
inline CmgMemberText indexed_command(const std::string& prefix, const std::string& suffix) {
  return [=](int k) { return prefix + std::to_string(k) + suffix; };
}
/// Every member takes the same further keys.
inline CmgMemberText same_keys(const std::string& keys) {
  return [=](int) { return keys; };
}

/// The 54.74 deg pyramid of CMGs c1 ... c4 (G N m s each) as control::pyramid_cluster builds it (h_k at
/// 54.74 deg from +z, azimuths 45 + k 90 deg; g_ref = unit(z x h_k)), written out as a scenario would;
/// `first` numbers the members from another index (c0 ... c3).
inline std::string cmg_pyramid(double G, const CmgMemberText& command, const CmgMemberText& keys = same_keys(""), int first = 1) {
  const char* h[4] = {"[1, 1, 1]", "[-1, 1, 1]", "[-1, -1, 1]", "[1, -1, 1]"};
  const char* g[4] = {"[-1, 1, 0]", "[-1, -1, 0]", "[1, -1, 0]", "[1, 1, 0]"};
  std::string s;
  for (int k = 0; k < 4; ++k)
    s += "  - {type: cmg, name: c" + std::to_string(k + first) + ", momentum: " + std::to_string(G) + " N m s, gimbal_axis: " + h[k] +
         ", spin_ref: " + g[k] + ", command: \"" + command(k) + "\"" + keys(k) + "}\n";
  return s;
}

/// The truth sensor and an inertial attitude_pd `pd` on it (w_n 0.05 1/s, zeta 0.7, target (5, -3, 4) deg)
/// that the CMGs realise; `gyroscopic` adds w x h with the CMGs' momentum truth.h_cmg_B.
inline std::string cmg_truth_and_pd(bool gyroscopic = false) {
  return std::string("sensors: [{type: truth, name: truth}]\nflight_software:\n"
                     "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.05, damping: 0.7, target_angles: [5 deg, -3 deg, 4 deg], ") +
         (gyroscopic ? "gyroscopic_compensation: true, attitude: truth.q_BI, rate: truth.w_B, wheel_momentum: truth.h_cmg_B}\n"
                     : "attitude: truth.q_BI, rate: truth.w_B}\n");
}

/// `actuators:` and one CMG `a` (G = 10 N m s, gimbal z, rotor x), its entry left open for more keys.
inline const std::string kCmgA = "actuators:\n  - {type: cmg, name: a, momentum: 10 N m s, gimbal_axis: [0, 0, 1], spin_ref: [1, 0, 0]";

/// kCmgA with `a_keys`, a second CMG `b` on the gimbal `b_gimbal_axis`, the truth sensor and an inertial
/// attitude_pd `pd`: the loader tests' set-up for a cmg_steering entry (append it).
inline std::string two_cmgs_and_pd(const std::string& a_keys, const std::string& b_gimbal_axis) {
  return kCmgA + a_keys + "}\n  - {type: cmg, name: b, momentum: 10 N m s, gimbal_axis: " + b_gimbal_axis +
         ", spin_ref: [1, 0, 0]}\n"
         "sensors: [{type: truth, name: truth}]\nflight_software:\n"
         "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.1, damping: 0.7, attitude: truth.q_BI, rate: truth.w_B}\n";
}

// ---- solar arrays (tests/acs/test_solar_arrays.cpp, test_array_limit_switch.cpp) ----

/// solar_array_tracking.yaml's run line and its start-stop logic (with the slew rate), for replacing.
inline const std::string kArrayTrackingRun = "run: {t_final: 5680 s, output_interval: 5 s}";
inline const std::string kArrayStartStop =
    "    law: start_stop\n    hysteresis: small\n    sigma1: 1 deg\n    sigma2: 3 deg\n    field_of_view: 30 deg\n    slew_rate: 0.5 deg/s\n";

/// scenarios/acs/solar_array_tracking.yaml (an orbit-stabilised array under the three-field sensor's
/// start-stop logic) with its run line replaced by `run` and its logic by `logic`, each when not empty.
inline std::string solar_array_tracking(const std::string& run = "", const std::string& logic = "") {
  std::string text = scenario_text("solar_array_tracking.yaml");
  if (!run.empty()) text = replace_once(text, kArrayTrackingRun, run);
  if (!logic.empty()) text = replace_once(text, kArrayStartStop, logic);
  return text;
}

/// A solar array `sa` on the hinge z, normal x: 80 kg, J = [700, 670, 40] kg m^2, the book's gear 14400 of
/// stiffness 3400 N m/rad (`damping`: its damping key, or empty), rotor 1e-3 kg m^2, rate loop gain 0.02;
/// commanded by `command`, further keys `extra`.
inline std::string solar_array_entry(const std::string& command, const std::string& extra = "", const std::string& damping = "gear_damping: 300, ") {
  return "  - {type: solar_array, name: sa, hinge_axis: [0, 0, 1], normal: [1, 0, 0], mass: 80 kg, moments_of_inertia: [700, 670, 40], "
         "gear_ratio: 14400, gear_stiffness: 3400, " + damping + "rotor_inertia: 1e-3, rate_loop_gain: 0.02, command: " + command + extra + "}\n";
}

// ---- jet unloading (tests/acs/test_jet_unloading.cpp, test_unloading_modules.cpp) ----

/// jet_unloading.yaml's levels: H_p = 2 N m s, H_0 = 0.5 N m s, M_p = 10 mN m on each axis.
inline const std::string kJetUnloadingLevels =
    "on_level: [2 N m s, 2 N m s, 2 N m s], off_level: [0.5 N m s, 0.5 N m s, 0.5 N m s], jet_torque: [0.01 N m, 0.01 N m, 0.01 N m]";

/// jet_unloading.yaml's spacecraft (J = [100, 120, 140] kg m^2, M_b = 2 mN m about x, the Fig. 3.1 set of
/// 0.01 N jets on arms of 1 m) with three wheels on the body axes under an attitude_pd and a
/// wheel_distribution over 1400 s, rows at every 0.1 s tick: the jet_unloading module `unload` takes
/// `unloading` (its keys after the name), the distribution takes unload.wheel_torque_B as its
/// feed-forward when `feed_forward`.
inline std::string three_wheel_jet_unloading(const std::string& name, const std::string& unloading, bool feed_forward) {
  return "name: " + name + "\nkind: spacecraft\nintegrator: {method: dop853, rtol: 1e-10, atol: 1e-12}\n"
         "run: {t_final: 1400 s, output_interval: 0.1 s}\n"
         "orbit: {altitude: 20000 km, inclination: 30 deg, j2: false}\n"
         "spacecraft: {mass: 500 kg, moments_of_inertia: [100, 120, 140]}\n"
         "attitude: {reference: inertial}\ndisturbances: {gravity_gradient: false}\nclock: {base_period: 0.1 s}\n"
         "actuators:\n"
         "  - {type: reaction_wheel, name: rwx, axis: [1, 0, 0], inertia: 0.02, max_speed: 6000 rpm, command: \"dist.wheel_torque[0]\"}\n"
         "  - {type: reaction_wheel, name: rwy, axis: [0, 1, 0], inertia: 0.02, max_speed: 6000 rpm, command: \"dist.wheel_torque[1]\"}\n"
         "  - {type: reaction_wheel, name: rwz, axis: [0, 0, 1], inertia: 0.02, max_speed: 6000 rpm, command: \"dist.wheel_torque[2]\"}\n"
         "  - {type: constant_torque, name: disturbance, torque_B: [2e-3 N m, 0, 0]}\n"
         "  - {type: propellant_tank, name: tank, propellant: 2 kg}\n"
         "  - {type: thruster_set, name: rcs, layout: fig3_1, thrust: 0.01 N, arms: [1 m, 1 m, 1 m], propellant: hydrazine, tank: tank,"
         " command_x: \"unload.state[0]\"}\n"
         "sensors:\n  - {type: truth, name: truth}\n"
         "flight_software:\n"
         "  - {type: attitude_pd, name: pd, reference: inertial, natural_frequency: 0.1 1/s, damping: 0.7071067811865476,"
         " attitude: truth.q_BI, rate: truth.w_B}\n"
         "  - {type: jet_unloading, name: unload, " + unloading + "}\n"
         "  - {type: wheel_distribution, name: dist, wheels: [rwx, rwy, rwz], torque: pd.torque_B" +
         (feed_forward ? std::string(", feed_forward: unload.wheel_torque_B") : std::string()) + "}\n";
}

// ---- magnetometers (tests/acs/test_magnetometer_interference.cpp, test_magnetometer_coupling.cpp) ----

/// Two single-coil magnetorquers ma (coil a on x) and mb (coil b on (0, 0.6, 0.8)) stepped by command
/// profiles to constant moments at t = 10 s (3 A m^2 and -2 A m^2), on a free body over 20 s; the truth
/// sensor, a plain noise-free magnetometer `plain` and one `seen` with the further keys `seen_keys`
/// (its interference: `torquers` or `torquer_coupling`). No attitude control: only the measurement counts.
inline std::string two_coil_magnetometers(const std::string& seen_keys) {
  return spacecraft_head("{method: rk4, fixed_step: 0.1 s}", 20.0, 1.0, "[10, 10, 10]") +
         "actuators:\n"
         "  - {type: magnetorquer, name: ma, max_dipole: 5 A m^2, command_kind: per_coil, command: pa.value, coils: [{name: a, axis: [1, 0, 0]}]}\n"
         "  - {type: magnetorquer, name: mb, max_dipole: 5 A m^2, command_kind: per_coil, command: pb.value, coils: [{name: b, axis: [0, 0.6, 0.8]}]}\n"
         "sensors:\n  - {type: truth, name: truth}\n"
         "  - {type: magnetometer, name: plain}\n"
         "  - {type: magnetometer, name: seen, " + seen_keys + "}\n"
         "flight_software:\n"
         "  - {type: command_profile, name: pa, unit: A m^2, initial: 0, final: 3, step_time: 10 s}\n"
         "  - {type: command_profile, name: pb, unit: A m^2, initial: 0, final: -2, step_time: 10 s}\n";
}

// ---- the hot paths by hand (tests/acs/test_spacecraft_loading.cpp's no-allocation checks) ----

/// A loaded assembly's state and buffers (sized once), and its hot paths at the 0.1 s ticks.
struct HotPaths {
  explicit HotPaths(LoadedRun& r)
      : sys(*r.system),
        x(r.loaded.job->initial_state()),
        xdot(x.size()),
        g(static_cast<Eigen::Index>(sys.event_count())),
        y(static_cast<Eigen::Index>(sys.signals().size())) {}
  /// Ticks first .. last - 1: the right-hand side, the event functions (with `events`), the tick and
  /// the outputs (with `outputs`), in that order, at t = 0.1 i.
  void step(int first, int last, bool events, bool outputs) {
    for (int i = first; i < last; ++i) {
      sys.derivatives(0.1 * i, x, xdot);
      if (events) sys.event_functions(0.1 * i, x, g);
      sys.on_sample(0, i, 0.1 * i, x);
      if (outputs) sys.outputs(0.1 * i, x, y);
    }
  }
  sim::HybridSystem& sys;
  sim::Vector x, xdot, g, y;
};

}  // namespace kosmodyn::testing
