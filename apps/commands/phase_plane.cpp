// kosmodyn phase-plane --inertia J --thrust P --arm L (--isp Q | --exhaust-velocity W) --min-on DT
//                      (--phi0 PHI | --k1 K1 --sigma S) [--k2 K2] [--sigma-off S1] [--delay H0] [--closing-delay H1]
//                      [--cycle-rate A] [--disturbance-torque MB [--rate-a A]]
//                      [--slew-angle PHI_N [--slew-time TN | --coast-rate WN]] [--json FILE]
// The predicted relay-jet limit cycles and jet slews of book ch. 3 (control/phase_plane.hpp,
// control/jet_slew.hpp; docs/phase_plane.md): the two-sided single-pulse cycle (impulsive, as the
// book, and with the finite pulse along its parabola), the one-sided cycle under a constant
// disturbance (or why there is none), and the rest-to-rest slews, printed with units; --json FILE
// writes the same numbers for machines. SI units on every option (rad, rad/s, s, N, m, N m).
// Exit 0, or 2 with one line on stderr for bad input.
//
// print_phase_plane_prediction() below is the whole output from a control::JetLoopRequest, so a
// scenario-reading variant (`kosmodyn phase-plane SCENARIO`) fills the request and calls it.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "kosmodyn/scenario/jet_loop_check.hpp"
#include "options.hpp"
#include "kosmodyn/control/jet_slew.hpp"

namespace kosmodyn::cli {

namespace {

using nlohmann::ordered_json;

ordered_json json_of(const control::TwoSidedCycle& c) {
  return {{"phi0_rad", c.phi0_rad},
          {"rate_step_rad_s", c.rate_step_rad_s},
          {"rate1_rad_s", c.rate1_rad_s},
          {"rate2_rad_s", c.rate2_rad_s},
          {"T1_s", c.T1_s},
          {"T2_s", c.T2_s},
          {"period_s", c.period_s},
          {"fuel_per_cycle_kg", c.fuel_per_cycle_kg},
          {"mean_fuel_rate_kg_s", c.mean_fuel_rate_kg_s},
          {"max_mean_fuel_rate_kg_s", c.max_mean_fuel_rate_kg_s}};
}
ordered_json json_of(const control::FinitePulseCycle& c) {
  if (!c.exists) return {{"exists", false}, {"why_not", c.why_not}};
  return {{"exists", true},
          {"rate_step_rad_s", c.rate_step_rad_s},
          {"rate_left_rad_s", c.rate_left_rad_s},
          {"rate_right_rad_s", c.rate_right_rad_s},
          {"effective_half_width_rad", c.effective_half_width_rad},
          {"period_s", c.period_s},
          {"coast_right_s", c.coast_right_s},
          {"coast_left_s", c.coast_left_s},
          {"phi_on_left_rad", c.phi_on_left_rad},
          {"phi_on_right_rad", c.phi_on_right_rad},
          {"phi_min_rad", c.phi_min_rad},
          {"phi_max_rad", c.phi_max_rad},
          {"fuel_per_cycle_kg", c.fuel_per_cycle_kg},
          {"mean_fuel_rate_kg_s", c.mean_fuel_rate_kg_s},
          {"impulsive_period_s", c.impulsive_period_s}};
}
ordered_json json_of(const control::OneSidedCycle& c) {
  ordered_json j{{"exists", c.exists},
                 {"onset_torque_Nm", c.onset_torque_Nm},
                 {"line_side", c.line_side},
                 {"disturbance_accel_rad_s2", c.disturbance_accel_rad_s2}};
  if (!c.exists) {
    j["why_not"] = c.why_not;
    return j;
  }
  j["rate_A_rad_s"] = c.rate_A_rad_s;
  j["rate_B_rad_s"] = c.rate_B_rad_s;
  j["T1_s"] = c.T1_s;
  j["T2_s"] = c.T2_s;
  j["period_s"] = c.period_s;
  j["excursion_rad"] = c.excursion_rad;
  j["fuel_per_cycle_kg"] = c.fuel_per_cycle_kg;
  j["mean_fuel_rate_kg_s"] = c.mean_fuel_rate_kg_s;
  j["duty"] = c.duty;
  return j;
}
ordered_json json_of(const control::FinitePulseOneSidedCycle& c) {
  if (!c.exists) return {{"exists", false}, {"why_not", c.why_not}};
  return {{"exists", true},
          {"line_side", c.line_side},
          {"rate_change_rad_s", c.rate_change_rad_s},
          {"switch_on_rate_rad_s", c.switch_on_rate_rad_s},
          {"phi_on_rad", c.phi_on_rad},
          {"phi_outer_rad", c.phi_outer_rad},
          {"phi_inner_rad", c.phi_inner_rad},
          {"elementary_period_s", c.elementary_period_s},
          {"period_s", c.period_s},
          {"multiplier", c.multiplier},
          {"attracting", c.attracting},
          {"mean_fuel_rate_kg_s", c.mean_fuel_rate_kg_s},
          {"duty", c.duty}};
}
ordered_json json_of(const control::JetSlewPlan& s) {
  return {{"angle_rad", s.angle_rad},
          {"torque_sign", s.torque_sign},
          {"accel_rad_s2", s.accel_rad_s2},
          {"accel_time_s", s.accel_time_s},
          {"coast_time_s", s.coast_time_s},
          {"duration_s", s.duration_s},
          {"coast_rate_rad_s", s.coast_rate_rad_s},
          {"time_optimal", s.time_optimal},
          {"switch_times_s", s.switch_times_s},
          {"fuel_kg", s.fuel_kg},
          {"min_fuel_kg", s.min_fuel_kg},
          {"min_time_s", s.min_time_s}};
}
ordered_json json_of(const control::SwitchingLine& l) {
  return {{"side", l.side}, {"switch_on", l.switch_on}, {"phi_axis_rad", l.phi_axis_rad}, {"tau_s", l.tau_s}};
}

ordered_json json_of(const control::JetLoopPrediction& p) {
  const auto& r = p.request;
  ordered_json j;
  j["inputs"] = {{"inertia_kgm2", r.inertia_kgm2},
                 {"thrust_N", r.thrust_N},
                 {"arm_m", r.arm_m},
                 {"exhaust_velocity_m_s", r.exhaust_velocity_m_s},
                 {"gravity_m_s2", r.gravity_m_s2},
                 {"min_on_s", r.min_on_s},
                 {"k1", r.gains.k1},
                 {"k2", r.gains.k2},
                 {"sigma_on", r.gains.sigma_on},
                 {"sigma_off", r.gains.sigma_off},
                 {"delay_s", r.delay_s},
                 {"closing_delay_s", r.closing_delay_s.value_or(r.delay_s)}};
  j["jets"] = {{"torque_Nm", p.torque_Nm},
               {"accel_rad_s2", p.accel_rad_s2},
               {"isp_s", p.isp_s},
               {"mass_flow_kg_s", p.mass_flow_kg_s},
               {"fuel_coefficient_kgs", p.fuel_coefficient_kgs},
               {"pulse_torque_time_s", p.pulse_torque_time_s},
               {"rate_step_rad_s", p.rate_step_rad_s},
               {"fuel_per_pulse_kg", p.fuel_per_pulse_kg},
               {"impulse_bit_Ns", p.impulse_bit_Ns},
               {"angular_impulse_bit_Nms", p.angular_impulse_bit_Nms}};
  j["relay"] = {{"tau_s", p.tau_s},
                {"phi_on_rad", p.phi_on_rad},
                {"phi_off_rad", p.phi_off_rad},
                {"sliding_rate_rad_s", p.sliding_rate_rad_s},
                {"lines",
                 {json_of(p.lines.right_on), json_of(p.lines.left_on), json_of(p.lines.right_off), json_of(p.lines.left_off)}}};
  j["two_sided"] = {{"impulsive", json_of(p.two_sided)}, {"finite_pulse", json_of(p.two_sided_finite)}};
  if (p.two_sided_given)
    j["two_sided_given"] = {{"impulsive", json_of(*p.two_sided_given)}, {"finite_pulse", json_of(*p.two_sided_finite_given)}};
  j["one_sided_onset_torque_Nm"] = p.onset_torque_Nm;
  j["one_sided"] = p.one_sided ? json_of(*p.one_sided) : ordered_json(nullptr);
  j["one_sided_finite_pulse"] = p.one_sided_finite ? json_of(*p.one_sided_finite) : ordered_json(nullptr);
  if (p.slew_time_optimal) {
    j["slew"] = {{"time_optimal", json_of(*p.slew_time_optimal)},
                 {"requested", p.slew_requested ? json_of(*p.slew_requested) : ordered_json(nullptr)}};
  } else {
    j["slew"] = nullptr;
  }
  return j;
}

struct PhasePlaneArgs {
  double inertia = 0, thrust = 0, arm = 0, min_on = 0;
  std::optional<double> isp, exhaust_velocity;
  std::string gravity = "standard";
  std::optional<double> phi0, k1, sigma, sigma_off;
  double k2 = 0.0, delay = 0.0;
  std::optional<double> closing_delay;
  std::optional<double> cycle_rate, disturbance, rate_a, slew_angle, slew_time, coast_rate;
  std::string json_file;
  std::string scenario, relay;
  bool no_run = false;
};

[[noreturn]] void bad(const std::string& msg) { throw CLI::ValidationError("phase-plane", msg); }

control::JetLoopRequest request_of(const PhasePlaneArgs& a) {
  control::JetLoopRequest q;
  if (!(a.inertia > 0) || !(a.thrust > 0) || !(a.arm > 0) || !(a.min_on > 0))
    bad("without a SCENARIO, --inertia, --thrust, --arm and --min-on are required");
  q.inertia_kgm2 = a.inertia;
  q.thrust_N = a.thrust;
  q.arm_m = a.arm;
  q.min_on_s = a.min_on;
  q.gravity_m_s2 = a.gravity == "book" ? control::kBookGravity_m_s2 : control::kStandardGravity_m_s2;
  if (a.isp.has_value() == a.exhaust_velocity.has_value()) bad("give one of --isp (s) and --exhaust-velocity (m/s)");
  q.exhaust_velocity_m_s = a.isp ? control::exhaust_velocity_from_isp(*a.isp, q.gravity_m_s2) : *a.exhaust_velocity;
  // the relay: --phi0 alone means k1 = 1, sigma = phi0 (and k2 is then tau)
  if (a.phi0) {
    if (a.k1 || a.sigma) bad("give --phi0, or --k1 with --sigma, not both");
    q.gains.k1 = 1.0;
    q.gains.sigma_on = *a.phi0;
  } else {
    if (!a.k1 || !a.sigma) bad("the relay needs --phi0, or --k1 with --sigma");
    q.gains.k1 = *a.k1;
    q.gains.sigma_on = *a.sigma;
  }
  q.gains.k2 = a.k2;
  q.gains.sigma_off = a.sigma_off.value_or(q.gains.sigma_on);
  if (!(q.gains.sigma_off <= q.gains.sigma_on)) bad("--sigma-off: expected at most the switch-on threshold");
  q.delay_s = a.delay;
  q.closing_delay_s = a.closing_delay;
  q.cycle_rate_rad_s = a.cycle_rate;
  q.disturbance_torque_Nm = a.disturbance;
  if (a.rate_a && !a.disturbance) bad("--rate-a needs --disturbance-torque");
  q.one_sided_rate_A_rad_s = a.rate_a;
  if ((a.slew_time || a.coast_rate) && !a.slew_angle) bad("--slew-time and --coast-rate need --slew-angle");
  if (a.slew_time && a.coast_rate) bad("give --slew-time or --coast-rate, not both");
  q.slew_angle_rad = a.slew_angle;
  q.slew_time_s = a.slew_time;
  q.slew_coast_rate_rad_s = a.coast_rate;
  return q;
}

}  // namespace

/// The whole output of `kosmodyn phase-plane` for a request: the text report on stdout and, with
/// a non-empty json_file, the JSON document there. Returns the exit code (2 when the library
/// refuses the request, with one line on stderr).
int print_phase_plane_prediction(const control::JetLoopRequest& q, const std::string& json_file) {
  control::JetLoopPrediction p;
  try {
    p = control::predict_jet_loop(q);
  } catch (const std::invalid_argument& e) {
    std::cerr << "kosmodyn: phase-plane: " << e.what() << "\n";
    return static_cast<int>(kExitBadInput);
  }
  std::cout << control::jet_loop_report(p);
  if (!json_file.empty()) {
    std::ofstream out(json_file);
    out.precision(17);
    out << json_of(p).dump(2) << "\n";
    if (!out) {
      std::cerr << "kosmodyn: phase-plane: cannot write " << json_file << "\n";
      return static_cast<int>(kExitInternal);
    }
    std::cout << "wrote " << json_file << "\n";
  }
  return static_cast<int>(kExitOk);
}

namespace {
/// `kosmodyn phase-plane SCENARIO`: the request read off the scenario, the run's settled cycle
/// (scenario::check_jet_loop), the prediction printed with the cycle's measured coast rate, and
/// the measurement beside it.
int check_scenario(const PhasePlaneArgs& a) {
  scenario::LoadedScenario s = scenario::load_scenario_file(a.scenario, scenario::builtin_registry());
  scenario::JetLoopCheck c;
  try {
    c = scenario::check_jet_loop(s, a.relay, !a.no_run);
  } catch (const std::invalid_argument& e) {
    std::cerr << a.scenario << ": " << e.what() << "\n";
    return static_cast<int>(kExitBadInput);
  } catch (const std::runtime_error& e) {
    std::cerr << a.scenario << ": " << e.what() << "\n";
    return static_cast<int>(kExitRunFailed);
  }
  std::cout << "relay " << c.relay << " of " << a.scenario << "\n";
  for (const auto& n : c.notes) std::cout << "  note: " << n << "\n";
  const int code = print_phase_plane_prediction(c.request, a.json_file);
  if (code != 0 || !c.measured) return code;
  const scenario::MeasuredJetCycle& m = *c.measured;
  const control::JetLoopPrediction p = control::predict_jet_loop(c.request);
  char line[256];
  std::cout << "\nsimulated, t in [" << m.t_from_s << ", " << m.t_to_s << "] s (the second half of the run):\n";
  std::snprintf(line, sizeof line, "  pulses +M %d, -M %d\n  period (every second switch-on) %.9g s, spread %.3g s\n", m.pulses_positive,
                m.pulses_negative, m.period_s, m.period_spread_s);
  std::cout << line;
  std::snprintf(line, sizeof line, "  coast rates at the switch-ons: %.6g rad/s (to the left line), %.6g rad/s (to the right)\n",
                m.rate_left_rad_s, m.rate_right_rad_s);
  std::cout << line;
  std::snprintf(line, sizeof line, "  mean fuel rate %.9g kg/s\n", m.mean_fuel_rate_kg_s);
  std::cout << line;
  if (p.one_sided_finite && p.one_sided_finite->exists) {
    std::snprintf(line, sizeof line, "  predicted (finite pulse, one-sided): period %.9g s, fuel %.9g kg/s: period off by %.2e relative\n",
                  p.one_sided_finite->period_s, p.one_sided_finite->mean_fuel_rate_kg_s,
                  (m.period_s - p.one_sided_finite->period_s) / p.one_sided_finite->period_s);
    std::cout << line;
  } else if (p.two_sided_finite_given && p.two_sided_finite_given->exists) {
    std::snprintf(line, sizeof line,
                  "  predicted (finite pulse, two-sided at the measured coast rate): period %.9g s, fuel %.9g kg/s: period off by %.2e "
                  "relative (the book's impulsive formula: %.9g s)\n",
                  p.two_sided_finite_given->period_s, p.two_sided_finite_given->mean_fuel_rate_kg_s,
                  (m.period_s - p.two_sided_finite_given->period_s) / p.two_sided_finite_given->period_s,
                  p.two_sided_finite_given->impulsive_period_s);
    std::cout << line;
  }
  if (!a.json_file.empty()) {
    // the measured cycle joins the prediction's JSON
    nlohmann::json j;
    {
      std::ifstream in(a.json_file);
      in >> j;
    }
    j["simulated"] = {{"t_from_s", m.t_from_s}, {"t_to_s", m.t_to_s}, {"pulses_positive", m.pulses_positive},
                      {"pulses_negative", m.pulses_negative}, {"period_s", m.period_s}, {"period_spread_s", m.period_spread_s},
                      {"rate_left_rad_s", m.rate_left_rad_s}, {"rate_right_rad_s", m.rate_right_rad_s},
                      {"mean_fuel_rate_kg_s", m.mean_fuel_rate_kg_s}};
    std::ofstream out(a.json_file);
    out.precision(17);
    out << j.dump(2) << "\n";
  }
  return 0;
}
}  // namespace

void add_phase_plane_command(CLI::App& app, Action& action) {
  auto a = std::make_shared<PhasePlaneArgs>();
  CLI::App* cmd = app.add_subcommand(
      "phase-plane", "Predicted relay-jet limit cycles and jet slews on the phase plane (book ch. 3; SI units)");
  const auto pos = CLI::PositiveNumber;
  cmd->add_option("--inertia", a->inertia, "Moment of inertia J about the axis [kg m^2]")->check(finite_number())->check(pos);
  cmd->add_option("--thrust", a->thrust, "Thrust P of one thruster [N]")->check(finite_number())->check(pos);
  cmd->add_option("--arm", a->arm, "Arm L, M = P L (a pure-couple pair: the distance between its thrusters) [m]")
      ->check(finite_number())
      ->check(pos);
  cmd->add_option("--isp", a->isp, "Specific impulse q [s] (w = g q, g from --gravity)")->check(finite_number())->check(pos);
  cmd->add_option("--exhaust-velocity", a->exhaust_velocity, "Exhaust velocity w [m/s] (the Isp in m/s)")
      ->check(finite_number())
      ->check(pos);
  cmd->add_option("--gravity", a->gravity, "g of --isp: standard (9.80665 m/s^2, default) or book (9.8 m/s^2)")
      ->check(CLI::IsMember({"standard", "book"}));
  cmd->add_option("--min-on", a->min_on, "Minimum on-time Delta t of a pulse [s]")->check(finite_number())->check(pos);
  cmd->add_option("--phi0", a->phi0, "Dead-zone half width phi0 = sigma/k1 [rad] (k1 = 1; --k2 is then tau)")
      ->check(finite_number())
      ->check(pos);
  cmd->add_option("--k1", a->k1, "Relay angle gain k1 (with --sigma)")->check(finite_number())->check(pos);
  cmd->add_option("--sigma", a->sigma, "Relay switch-on threshold sigma2 (with --k1)")->check(finite_number())->check(pos);
  cmd->add_option("--sigma-off", a->sigma_off, "Relay switch-off threshold sigma1 <= sigma2 (default: = sigma2)")
      ->check(finite_number())
      ->check(pos);
  cmd->add_option("--k2", a->k2, "Relay rate gain k2 >= 0 [s times k1's unit] (tau = k2/k1)")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--delay", a->delay, "Switching delay h0 >= 0: command on -> torque (and off -> none unless --closing-delay) [s]")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--closing-delay", a->closing_delay, "Closing delay h1 >= 0: command off -> no torque (default: = --delay) [s]")
      ->check(finite_number())
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--cycle-rate", a->cycle_rate, "Also the two-sided cycle with coast rate |phi'_1| in (0, Delta phi') [rad/s]")
      ->check(finite_number())
      ->check(pos);
  cmd->add_option("--disturbance-torque", a->disturbance, "Constant disturbance torque M_B (signed) [N m]")
      ->check(finite_number());
  cmd->add_option("--rate-a", a->rate_a, "One-sided cycle: the rate phi'_A at A in (0, Delta phi') (default Delta phi'/2) [rad/s]")
      ->check(finite_number())
      ->check(pos);
  cmd->add_option("--slew-angle", a->slew_angle, "Rest-to-rest slew angle phi_n (signed) [rad]")->check(finite_number());
  cmd->add_option("--slew-time", a->slew_time, "Slew duration t_n >= t_min [s]")->check(finite_number())->check(pos);
  cmd->add_option("--coast-rate", a->coast_rate, "Slew coast rate omega_n [rad/s]")->check(finite_number())->check(pos);
  cmd->add_option("--json", a->json_file, "Also write the numbers as JSON to FILE");
  cmd->add_option("scenario", a->scenario,
                  "A spacecraft scenario: the relay and the thrusters its state fires give the request; the run's settled cycle is "
                  "printed beside the prediction (the options above are then not used)");
  cmd->add_option("--relay", a->relay, "With SCENARIO: the relay to check (default: the only one)");
  cmd->add_flag("--no-run", a->no_run, "With SCENARIO: the prediction only, without running it");
  cmd->callback([a, &action] {
    if (!a->scenario.empty()) {
      action = [a] { return check_scenario(*a); };
      return;
    }
    const control::JetLoopRequest q = request_of(*a);  // cross-option checks: CLI::ValidationError, exit 2
    action = [a, q] { return print_phase_plane_prediction(q, a->json_file); };
  });
}

}  // namespace kosmodyn::cli
