// GCC 12 reports a false -Wrestrict inside std::string operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "kosmodyn/scenario/spacecraft_scenario.hpp"

#include <climits>
#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "kosmodyn/control/linear_loop.hpp"
#include "kosmodyn/control/momentum_envelope.hpp"
#include "kosmodyn/control/slew_design.hpp"
#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/models/actuators/thruster_layouts.hpp"
#include "kosmodyn/models/variable_mass.hpp"
#include "kosmodyn/models/orbit/frames.hpp"
#include "kosmodyn/scenario/jet_loop_check.hpp"
#include "kosmodyn/scenario/orbit_scenario.hpp"

namespace kosmodyn::scenario {
namespace {

namespace sc = sim::spacecraft;
namespace act = models::actuators;
using math::Mat3;
using math::Vec3;
constexpr double kPi = 3.14159265358979323846;

// ---- a wired input -------------------------------------------------------------------------------

struct InputSpec {
  std::string signal;  ///< "component.port" or "component.port[i]"; empty when not wired
  bool delayed = false;
  std::optional<Node> node;  ///< where it was written (messages)
};

/// An input key: a signal name, or {signal: name, delay: one_tick}.
template <class S>
Field<S> input(InputSpec S::*member, std::string key, std::string expected, std::string description) {
  FieldDoc doc{key, "signal", "", "", "optional", description + " (" + expected + "; `{signal: ..., delay: one_tick}` reads the previous tick)"};
  return {doc, [=](const Node& parent, S& out) {
            const auto c = parent.find(key);
            if (!c) return;
            InputSpec in;
            in.node = *c;
            if (c->is_map()) {
              c->reject_unknown_keys({"signal", "delay"});
              in.signal = c->child("signal", "a signal name component.port").as_string();
              if (const auto d = c->find("delay")) {
                const std::string v = d->as_choice({"none", "one_tick"});
                in.delayed = v == "one_tick";
              }
            } else {
              in.signal = c->as_string();
            }
            if (in.signal.find('.') == std::string::npos) c->fail("a signal name component.port (e.g. truth.w_B)", "'" + in.signal + "'");
            out.*member = in;
          }};
}

/// A list of names.
template <class S>
Field<S> name_list(std::vector<std::string> S::*member, std::string key, std::string description) {
  FieldDoc doc{key, "list of names", "", "", "required", std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            const Node c = parent.child(key, "a list of component names");
            for (const Node& e : c.elements("a list of component names")) (out.*member).push_back(e.as_string());
            if ((out.*member).empty()) c.fail("at least one name");
          }};
}

// ---- shared field groups: rows that several tables have, each written once -------------------------
//
// A single shared row is a function returning the row; a group of rows goes into a table through
// table_rows<S>({...}), which flattens the groups and the table's own rows in order (the reference lists
// every table's keys in the order written, so the groups keep each table's order).

template <class S>
struct FieldRows {
  std::vector<Field<S>> fields;
  FieldRows(Field<S> f) : fields{std::move(f)} {}                  // NOLINT(google-explicit-constructor)
  FieldRows(std::vector<Field<S>> g) : fields(std::move(g)) {}     // NOLINT(google-explicit-constructor)
};
template <class S>
std::vector<Field<S>> table_rows(std::initializer_list<FieldRows<S>> parts) {
  std::vector<Field<S>> out;
  for (const FieldRows<S>& p : parts) out.insert(out.end(), p.fields.begin(), p.fields.end());
  return out;
}

/// name: a component's or a module's name (its signals are <name>.<port>).
template <class S>
Field<S> component_name() {
  return text(&S::name, "name", required, "Component name");
}
/// period: a flight-software module's period, a multiple of the base clock.
template <class S>
Field<S> module_period() {
  return optional_quantity(&S::period, "period", dim::time, Range::positive(), "Period (a multiple of clock.base_period)");
}
/// reference and axis: the channel of a single-axis law (axis_pd, tachometric, relay, switching_curve).
template <class S>
std::vector<Field<S>> single_axis_channel() {
  return {
      choice(&S::reference, "reference", {"inertial", "orbital_book_a"}, "inertial", "Frame the angle is measured from"),
      choice(&S::axis, "axis", {"x", "y", "z"}, "x", "Body axis of the channel"),
  };
}
/// attitude and rate: a single-axis law's measurements (axis_pd, switching_curve).
template <class S>
std::vector<Field<S>> single_axis_measurements() {
  return {
      input(&S::attitude, "attitude", "q_BI", "Measured attitude"),
      input(&S::rate, "rate", "rad/s, body axes", "Measured body rate"),
  };
}
/// position and velocity: the orbit inputs an orbital reference frame needs.
template <class S>
std::vector<Field<S>> orbital_reference_inputs() {
  return {
      input(&S::position, "position", "m, inertial", "Position (orbital reference)"),
      input(&S::velocity, "velocity", "m/s, inertial", "Velocity (orbital reference)"),
  };
}
/// gain and constant_gain: c of the cross-product law (6.4) or c1 of (6.6), exactly one of them
/// (check_cross_product_gain).
template <class S>
std::vector<Field<S>> cross_product_gains() {
  return {
      optional_quantity(&S::gain, "gain", dim::rate, Range::positive(), "c [1/s] of (6.4) (or constant_gain)"),
      optional_quantity(&S::constant_gain, "constant_gain", dim::none, Range::positive(), "c1 of (6.6) in SI, A m^2 per (N m s T) (or gain)"),
  };
}
template <class S>
void check_cross_product_gain(const Node& node, const S& s) {
  if (s.gain.has_value() == s.constant_gain.has_value()) node.fail("one of gain and constant_gain", s.gain ? "both" : "neither");
}
/// max_dipole: a magnetic module's limit of its command.
template <class S>
Field<S> dipole_command_limit() {
  return optional_vec3(&S::max_dipole, "max_dipole", dim::magnetic_dipole,
                       "Per-axis limit of the command (scaled as a whole; default none: the magnetorquer saturates)");
}
/// momentum: the wheels' momentum H an unloading module reads.
template <class S>
Field<S> wheel_momentum_input() {
  return input(&S::momentum, "momentum", "N m s, body axes, e.g. truth.h_wheels_B", "The wheels' momentum H");
}
/// A hysteresis with both levels required: H_0 = off_level below H_p = on_level.
template <class S>
void check_level_order(const Node& node, const S& s) {
  if (!(s.off_level < s.on_level)) node.child("off_level").fail("off_level < on_level", format_number(s.off_level) + " N m s");
}

// ---- component tables ------------------------------------------------------------------------------

struct FrictionSpec {
  double coulomb = 0, stat = 0, stribeck = 0, viscous = 0;
};
const FieldTable<FrictionSpec>& friction_table() {
  static const FieldTable<FrictionSpec> t{
      "friction",
      "Bearing friction: the book's dry M_T and viscous k_B (§4.3), and a Stribeck peak (beyond the book). Stick at "
      "zero speed and breakaway are located events.",
      {
          quantity(&FrictionSpec::coulomb, "coulomb", dim::torque, 0.0, Range::non_negative(), "Dry (Coulomb) friction M_c = the book's M_T"),
          quantity(&FrictionSpec::stat, "static", dim::torque, 0.0, Range::non_negative(), "Breakaway torque M_s >= coulomb (0: equal to coulomb)"),
          quantity(&FrictionSpec::stribeck, "stribeck_speed", dim::angular_rate, 0.0, Range::non_negative(),
                   "Stribeck speed Omega_s: friction falls from M_s to M_c as exp(-(Omega/Omega_s)^2)"),
          quantity(&FrictionSpec::viscous, "viscous", dim::torsional_damping, 0.0, Range::non_negative(), "Viscous coefficient k_B"),
      },
      [](const Node& node, FrictionSpec& f) {
        if (f.stat > 0 && f.stat < f.coulomb) node.child("static").fail("a breakaway torque >= coulomb", format_number(f.stat) + " N m");
        if (f.stribeck > 0 && !(f.stat > f.coulomb)) node.child("stribeck_speed").fail("a static torque above coulomb with a Stribeck speed");
      }};
  return t;
}

struct CoggingSpec {
  double amplitude = 0;
  long long pole_pairs = 0;
};
const FieldTable<CoggingSpec>& cogging_table() {
  static const FieldTable<CoggingSpec> t{
      "cogging",
      "Positional (cogging) torque: M_e = (1 + a sin n gamma) k(Omega) M(u), book §4.3, gamma the rotor angle.",
      {
          quantity(&CoggingSpec::amplitude, "amplitude", dim::none, 0.0, Range::closed(0.0, 0.9), "Relative amplitude a"),
          integer(&CoggingSpec::pole_pairs, "pole_pairs", 0LL, Range::closed(0, 1000), "Number of magnet pole pairs n"),
      },
      [](const Node& node, CoggingSpec& c) {
        if (c.amplitude > 0 && c.pole_pairs == 0) node.child("pole_pairs").fail("a number of pole pairs > 0 with a cogging amplitude");
      }};
  return t;
}

struct ImbalanceSpec {
  double stat = 0, dyn = 0;
  Eigen::Vector3d position{0, 0, 0};
};
const FieldTable<ImbalanceSpec>& imbalance_table() {
  static const FieldTable<ImbalanceSpec> t{
      "imbalance",
      "Rotor imbalance (jitter, as Basilisk's and 42's wheels): F = U_s Omega^2 and tau = r x F + U_d Omega^2, "
      "turning with the rotor angle. Not in the book.",
      {
          quantity(&ImbalanceSpec::stat, "static", dim::mass * dim::length, 0.0, Range::non_negative(), "Static imbalance U_s (rotor mass x offset)"),
          quantity(&ImbalanceSpec::dyn, "dynamic", dim::inertia, 0.0, Range::non_negative(), "Dynamic imbalance U_d (rotor product of inertia)"),
          vec3(&ImbalanceSpec::position, "position", dim::length, Eigen::Vector3d::Zero(), "Wheel centre relative to the centre of mass, body axes"),
      }};
  return t;
}

struct PowerSpec {
  double motor = 1, drive = 1, idle = 0;
  bool regen = false;
};
const FieldTable<PowerSpec>& power_table() {
  static const FieldTable<PowerSpec> t{
      "power",
      "Electrical power: P = idle + M_e Omega / (eta_motor eta_drive) when motoring; braking costs nothing, or returns "
      "M_e Omega eta_motor eta_drive with regeneration (book §4.7 end).",
      {
          quantity(&PowerSpec::motor, "motor_efficiency", dim::none, 1.0, Range{0.0, 1.0, true, false}, "Motor efficiency"),
          quantity(&PowerSpec::drive, "drive_efficiency", dim::none, 1.0, Range{0.0, 1.0, true, false}, "Drive electronics efficiency"),
          quantity(&PowerSpec::idle, "idle", dim::power, 0.0, Range::non_negative(), "Standby power"),
          boolean(&PowerSpec::regen, "regenerative", false, "Braking returns power"),
      }};
  return t;
}

struct FailureSpec {
  std::string mode = "none";
  double time = 0;
};
const FieldTable<FailureSpec>& failure_table() {
  static const FieldTable<FailureSpec> t{
      "failure",
      "A wheel failure at a time (issue 12): the distribution re-solves over the other wheels from then on.",
      {
          choice(&FailureSpec::mode, "mode", {"none", "no_torque", "stuck_command", "seized"}, "none",
                 "none; no_torque (the drive gives nothing, the rotor coasts under friction); stuck_command (the drive "
                 "keeps its last command); seized (the rotor locks to the body at once, the body takes its momentum)"),
          quantity(&FailureSpec::time, "time", dim::time, 0.0, Range::non_negative(), "When the wheel fails (a located event)"),
      }};
  return t;
}

struct WheelSpec {
  std::string name, preset, curve = "none", mode = "torque";
  Eigen::Vector3d axis{1, 0, 0};
  std::optional<double> inertia, max_speed, max_torque, threshold, max_momentum;
  double gain = 1, lag = 0, knee = 0, speed_gain = 0, initial_speed = 0;
  std::vector<double> table_speeds, table_factors;
  InputSpec command;
  FrictionSpec friction;
  CoggingSpec cogging;
  ImbalanceSpec imbalance;
  PowerSpec power;
  FailureSpec failure;
};
std::string preset_choices() {
  std::string s;
  for (const auto& p : act::wheel_preset_names()) s += (s.empty() ? "" : ", ") + p;
  return s;
}
const FieldTable<WheelSpec>& wheel_table() {
  static const FieldTable<WheelSpec> t{
      "reaction_wheel",
      "A reaction wheel (book §1.11, §4.3, Fig. 4.11). Its command is the control torque on the body along +axis "
      "(M = -dH/dt), or the wheel speed in speed mode.",
      {
          text(&WheelSpec::name, "name", required, "Component name (signals <name>.Omega, ...)"),
          text(&WheelSpec::preset, "preset", "", "A wheel of the book: " + preset_choices() + " (fills inertia, max_speed, max_torque)"),
          vec3(&WheelSpec::axis, "axis", dim::none, required, "Spin axis in body axes (normalised)"),
          optional_quantity(&WheelSpec::inertia, "inertia", dim::inertia, Range::positive(), "Axial rotor inertia J_m"),
          optional_quantity(&WheelSpec::max_speed, "max_speed", dim::angular_rate, Range::positive(), "Speed limit (a located event)"),
          optional_quantity(&WheelSpec::max_momentum, "max_momentum", dim::angular_momentum, Range::positive(),
                            "Momentum at the speed limit (sets max_speed = max_momentum / inertia)"),
          optional_quantity(&WheelSpec::max_torque, "max_torque", dim::torque, Range::positive(), "Saturation of the input characteristic"),
          optional_quantity(&WheelSpec::threshold, "threshold", dim::torque, Range::non_negative(), "Smallest torque the drive gives (dead zone)"),
          quantity(&WheelSpec::gain, "gain", dim::none, 1.0, Range::positive(), "Slope k_M of the input characteristic"),
          quantity(&WheelSpec::lag, "lag", dim::time, 0.0, Range::non_negative(), "First-order lag tau of the drive"),
          choice(&WheelSpec::curve, "torque_speed_curve", {"none", "linear", "table"}, "none",
                 "k(Omega), book Fig. 1.46: none (k = 1), linear (1 up to knee_speed, 0 at max_speed), table"),
          quantity(&WheelSpec::knee, "knee_speed", dim::angular_rate, 0.0, Range::non_negative(), "Linear curve: where k starts to fall"),
          quantity_list(&WheelSpec::table_speeds, "torque_speed_speeds", dim::angular_rate, Range::non_negative(), "Table curve: |Omega| knots from 0"),
          quantity_list(&WheelSpec::table_factors, "torque_speed_factors", dim::none, Range::closed(0, 1), "Table curve: k at the knots"),
          choice(&WheelSpec::mode, "mode", {"torque", "speed"}, "torque", "Command: torque on the body, or wheel speed through an inner loop"),
          quantity(&WheelSpec::speed_gain, "speed_loop_gain", dim::torsional_damping, 0.0, Range::non_negative(),
                   "Speed mode: rotor torque = gain (Omega_cmd - Omega)"),
          input(&WheelSpec::command, "command", "N m, or rad/s in speed mode", "The command signal"),
          quantity(&WheelSpec::initial_speed, "initial_speed", dim::angular_rate, 0.0, Range{}, "Speed relative to the body at t = 0"),
          section(&WheelSpec::friction, "friction", friction_table(), "Bearing friction"),
          section(&WheelSpec::cogging, "cogging", cogging_table(), "Cogging torque"),
          section(&WheelSpec::imbalance, "imbalance", imbalance_table(), "Imbalance (jitter)"),
          section(&WheelSpec::power, "power", power_table(), "Electrical power"),
          section(&WheelSpec::failure, "failure", failure_table(), "Failure injection"),
      }};
  return t;
}

struct ConstantTorqueSpec {
  std::string name;
  Eigen::Vector3d torque_B{0, 0, 0}, torque_I{0, 0, 0};
};
const FieldTable<ConstantTorqueSpec>& constant_torque_table() {
  static const FieldTable<ConstantTorqueSpec> t{
      "constant_torque",
      "A constant external torque from t = 0 (the book's step disturbance M_B, §4.5.1), in body and/or inertial axes.",
      {
          component_name<ConstantTorqueSpec>(),
          vec3(&ConstantTorqueSpec::torque_B, "torque_B", dim::torque, Eigen::Vector3d::Zero(), "Torque in body axes"),
          vec3(&ConstantTorqueSpec::torque_I, "torque_I", dim::torque, Eigen::Vector3d::Zero(), "Torque in inertial axes"),
      }};
  return t;
}

struct ThrusterFailureSpec {
  std::string mode = "none";
  double time = 0;
};
const FieldTable<ThrusterFailureSpec>& thruster_failure_table() {
  static const FieldTable<ThrusterFailureSpec> t{
      "thruster_failure",
      "A thruster failure at a time (issue 14).",
      {
          choice(&ThrusterFailureSpec::mode, "mode", {"none", "off", "stuck_on"}, "none",
                 "none; off (the valve stays closed for good); stuck_on (it stays open until the tank is empty)"),
          quantity(&ThrusterFailureSpec::time, "time", dim::time, 0.0, Range::non_negative(), "When the thruster fails (a located event)"),
      }};
  return t;
}

struct ThrusterRampSpec {
  double rise = 0, fall = 0, tail_fraction = 0, tail_time_constant = 0;
};
const FieldTable<ThrusterRampSpec>& thruster_ramp_table() {
  static const FieldTable<ThrusterRampSpec> t{
      "thruster_ramp",
      "The valve's thrust transients, book Fig. 1.43 (solid line, feature A3): after the opening delay the thrust rises "
      "linearly to P in `rise`; after the closing delay it falls linearly (P to 0 in `fall`) down to tail_fraction P, then "
      "decays as tail_fraction P exp(-t / tail_time_constant) (the gas trapped behind the valve) until below 1e-6 P. "
      "Each phase end is a located event `<thruster>.ramp`; a valve that reverses mid-ramp starts from the level reached. "
      "Mass flow follows the thrust. Omitted: the dashed line (thrust jumps).",
      {
          quantity(&ThrusterRampSpec::rise, "rise", dim::time, 0.0, Range::closed(0.0, 1e3), "0 -> P (t1 -> t2 of Fig. 1.43)"),
          quantity(&ThrusterRampSpec::fall, "fall", dim::time, 0.0, Range::closed(0.0, 1e3), "P -> 0 would take this long (t4 -> t5)"),
          quantity(&ThrusterRampSpec::tail_fraction, "tail_fraction", dim::none, 0.0, Range::closed(0.0, 0.99),
                   "Level (of P) where the exponential tail-off takes over (0: none)"),
          quantity(&ThrusterRampSpec::tail_time_constant, "tail_time_constant", dim::time, 0.0, Range::closed(0.0, 1e3),
                   "Time constant of the tail-off after t5"),
      }};
  return t;
}
models::actuators::ThrusterRamp thruster_ramp_of(const ThrusterRampSpec& s, const std::string& thruster, const Node& element) {
  const models::actuators::ThrusterRamp r{s.rise, s.fall, s.tail_fraction, s.tail_time_constant};
  try {
    models::actuators::validate(r, thruster);
  } catch (const std::invalid_argument& err) {
    element.child("ramp").fail("a consistent ramp", err.what());
  }
  return r;
}

struct ThrusterSpec {
  std::string name, tank, command_kind = "level", fire_when = "positive", propellant;
  Eigen::Vector3d position{0, 0, 0}, direction{1, 0, 0}, misalignment{0, 0, 0};
  double thrust = 0, isp_g = act::kStandardGravity_m_s2, opening_delay = 0, closing_delay = 0, min_on = 0, max_on = 0, thrust_error = 0;
  std::optional<double> isp, exhaust_velocity;
  InputSpec command;
  ThrusterFailureSpec failure;
  ThrusterRampSpec ramp;
};
const FieldTable<ThrusterSpec>& thruster_table() {
  static const FieldTable<ThrusterSpec> t{
      "thruster",
      "A reaction-jet thruster (book §1.10, ch. 3): thrust along `direction` at `position` (from the centre of mass) while its "
      "valve is open, propellant drawn from its tank at P / (g isp). The valve follows the command after opening_delay "
      "(tau0) and closing_delay (tau1), each a located event. Signals <name>.valve, <name>.command.",
      {
          component_name<ThrusterSpec>(),
          vec3(&ThrusterSpec::position, "position", dim::length, required, "Nozzle position from the centre of mass, body axes"),
          vec3(&ThrusterSpec::direction, "direction", dim::none, required, "Direction of the force on the body (normalised; the jet leaves the other way)"),
          quantity(&ThrusterSpec::thrust, "thrust", dim::force, required, Range::positive(), "Thrust P while open"),
          optional_quantity(&ThrusterSpec::isp, "isp", dim::time, Range::positive(), "Specific impulse q = w/g (book [E10.2]); or exhaust_velocity"),
          optional_quantity(&ThrusterSpec::exhaust_velocity, "exhaust_velocity", dim::velocity, Range::positive(),
                            "Specific impulse as P dt / dm = w (book [E10.3]); or isp"),
          text(&ThrusterSpec::propellant, "propellant", "",
               "A propellant class of book §1.10 whose nominal isp is used when neither isp nor exhaust_velocity is given: " + [] {
                 std::string names;
                 for (const auto& n : act::propellant_preset_names()) names += (names.empty() ? "" : ", ") + n;
                 return names;
               }()),
          quantity(&ThrusterSpec::isp_g, "isp_gravity", dim::acceleration, act::kStandardGravity_m_s2, Range::positive(),
                   "The g that isp is defined with (the book's examples use 9.8 m/s^2)"),
          text(&ThrusterSpec::tank, "tank", required, "Name of the propellant_tank it draws from"),
          input(&ThrusterSpec::command, "command", "level: a signal in 1 (a relay's state); on_time: a signal in s", "The valve command"),
          choice(&ThrusterSpec::command_kind, "command_kind", {"level", "on_time"}, "level",
                 "level: open while the command (times fire_when) exceeds 0.5, re-read at every tick and relay switching; "
                 "on_time: at each tick a value v > 0 fires one pulse of max(v, min_on) s (pulse-width modulation)"),
          choice(&ThrusterSpec::fire_when, "fire_when", {"positive", "negative"}, "positive", "Level commands: fire on a positive or a negative value"),
          quantity(&ThrusterSpec::opening_delay, "opening_delay", dim::time, 0.0, Range::non_negative(), "tau0: from command on to thrust"),
          quantity(&ThrusterSpec::closing_delay, "closing_delay", dim::time, 0.0, Range::non_negative(), "tau1: from command off to no thrust"),
          quantity(&ThrusterSpec::min_on, "min_on", dim::time, 0.0, Range::non_negative(), "Minimum command length (impulse bit thrust min_on)"),
          quantity(&ThrusterSpec::max_on, "max_on", dim::time, 0.0, Range::non_negative(), "Longest continuous firing (0: no limit)"),
          quantity(&ThrusterSpec::thrust_error, "thrust_error", dim::none, 0.0, Range::closed(-0.99, 10.0),
                   "Relative thrust error: the thruster gives thrust (1 + thrust_error) (dispersible)"),
          vec3(&ThrusterSpec::misalignment, "misalignment", dim::angle, Eigen::Vector3d::Zero(),
               "Direction error as a small rotation vector in body axes (dispersible)"),
          section(&ThrusterSpec::failure, "failure", thruster_failure_table(), "Failure injection"),
          section(&ThrusterSpec::ramp, "ramp", thruster_ramp_table(), "Thrust transients of the valve (Fig. 1.43); omitted: none"),
      }};
  return t;
}

/// A preset thruster layout expanded into individual thrusters (issue 14: the book's Fig. 3.1 as a
/// scenario key). The members are ordinary thrusters named <set>_<member> (A1a, A1b, ... C2b), so
/// every signal, event and report plot of a thruster applies to them.
struct ThrusterSetSpec {
  std::string name, layout = "fig3_1", tank, propellant;
  Eigen::Vector3d arms{0, 0, 0}, centre{0, 0, 0};
  double thrust = 0, isp_g = act::kStandardGravity_m_s2, opening_delay = 0, closing_delay = 0, min_on = 0, max_on = 0;
  std::optional<double> isp, exhaust_velocity;
  InputSpec command_x, command_y, command_z;
  ThrusterRampSpec ramp;
};
const FieldTable<ThrusterSetSpec>& thruster_set_table() {
  static const FieldTable<ThrusterSetSpec> t{
      "thruster_set",
      "A preset thruster layout expanded into thrusters named <name>_<member>. layout fig3_1: the book's Fig. 3.1 (§3.1, "
      "digest book_ch3_4 §1.1), 12 thrusters of thrust P in 6 pure-couple pairs, A1 (+x, +P L1), A2 (-x), B1 (+y, +P L2), "
      "B2 (-y), C1 (+z, +P L3), C2 (-z), members A1a A1b A2a A2b B1a B1b B2a B2b C1a C1b C2a C2b at the sites of "
      "docs/thrusters.md. Axis i's positive pair fires while command_<i> > 0.5, its negative pair while command_<i> < -0.5 "
      "(a relay's state). For per-thruster errors, failures or on-time (PWM) commands, list the thrusters one by one.",
      {
          text(&ThrusterSetSpec::name, "name", required, "Set name; the members are <name>_A1a ... <name>_C2b"),
          choice(&ThrusterSetSpec::layout, "layout", {"fig3_1"}, "fig3_1", "The layout preset"),
          quantity(&ThrusterSetSpec::thrust, "thrust", dim::force, required, Range::positive(), "Thrust P of every member"),
          vec3(&ThrusterSetSpec::arms, "arms", dim::length, required, "L1, L2, L3: the separation of each pair's lines of action (couples P L_i)"),
          vec3(&ThrusterSetSpec::centre, "centre", dim::length, Eigen::Vector3d::Zero(),
               "The point the pairs are symmetric about, from the centre of mass (zero: pure couples about the centre of mass)"),
          optional_quantity(&ThrusterSetSpec::isp, "isp", dim::time, Range::positive(), "Specific impulse q = w/g (book [E10.2]); or exhaust_velocity"),
          optional_quantity(&ThrusterSetSpec::exhaust_velocity, "exhaust_velocity", dim::velocity, Range::positive(),
                            "Specific impulse as P dt / dm = w (book [E10.3]); or isp"),
          text(&ThrusterSetSpec::propellant, "propellant", "", "A propellant class of book §1.10 (as for a thruster)"),
          quantity(&ThrusterSetSpec::isp_g, "isp_gravity", dim::acceleration, act::kStandardGravity_m_s2, Range::positive(),
                   "The g that isp is defined with (the book's examples use 9.8 m/s^2)"),
          text(&ThrusterSetSpec::tank, "tank", required, "Name of the propellant_tank every member draws from"),
          input(&ThrusterSetSpec::command_x, "command_x", "a signal in 1 (a relay's state)", "Fires A1 (> 0.5) or A2 (< -0.5)"),
          input(&ThrusterSetSpec::command_y, "command_y", "a signal in 1 (a relay's state)", "Fires B1 (> 0.5) or B2 (< -0.5)"),
          input(&ThrusterSetSpec::command_z, "command_z", "a signal in 1 (a relay's state)", "Fires C1 (> 0.5) or C2 (< -0.5)"),
          quantity(&ThrusterSetSpec::opening_delay, "opening_delay", dim::time, 0.0, Range::non_negative(), "tau0 of every member"),
          quantity(&ThrusterSetSpec::closing_delay, "closing_delay", dim::time, 0.0, Range::non_negative(), "tau1 of every member"),
          quantity(&ThrusterSetSpec::min_on, "min_on", dim::time, 0.0, Range::non_negative(), "Minimum command length of every member"),
          quantity(&ThrusterSetSpec::max_on, "max_on", dim::time, 0.0, Range::non_negative(), "Longest continuous firing (0: no limit)"),
          section(&ThrusterSetSpec::ramp, "ramp", thruster_ramp_table(), "Thrust transients of every member's valve (Fig. 1.43)"),
      }};
  return t;
}

/// The members of a set as thruster specs (the same path into the assembly as a listed thruster),
/// each with the key of the command it reads.
std::vector<std::pair<ThrusterSpec, std::string>> thruster_set_members(const ThrusterSetSpec& set, const Node& where) {
  for (int i = 0; i < 3; ++i)
    if (!(set.arms[i] > 0)) where.child("arms").fail("three separations L1, L2, L3 > 0", format_number(set.arms[i]) + " m at [" + std::to_string(i) + "]");
  const act::Fig31Layout layout = act::fig31_layout(set.thrust, set.arms[0], set.arms[1], set.arms[2], set.centre);
  std::vector<std::pair<ThrusterSpec, std::string>> out;
  for (const act::CouplePair& pair : layout.pairs) {
    for (const int k : {pair.first, pair.second}) {
      const act::ThrusterGeometry& g = layout.thrusters[static_cast<std::size_t>(k)];
      ThrusterSpec t;
      t.name = set.name + "_" + g.name;
      t.position = g.position_B;
      t.direction = g.direction_B;
      t.thrust = g.thrust_N;
      t.isp = set.isp;
      t.exhaust_velocity = set.exhaust_velocity;
      t.propellant = set.propellant;
      t.isp_g = set.isp_g;
      t.tank = set.tank;
      t.opening_delay = set.opening_delay;
      t.closing_delay = set.closing_delay;
      t.min_on = set.min_on;
      t.max_on = set.max_on;
      t.ramp = set.ramp;
      t.fire_when = pair.sign > 0 ? "positive" : "negative";
      const InputSpec& c = pair.axis == 0 ? set.command_x : pair.axis == 1 ? set.command_y : set.command_z;
      t.command = c;
      out.push_back({t, std::string("command_") + "xyz"[pair.axis]});
    }
  }
  return out;
}

struct TankSpec {
  std::string name;
  double propellant = 0;
  // ---- variable mass properties (issue 14): a tank placed in the body
  std::optional<Eigen::Vector3d> position;
  std::string propellant_model = "point";
  std::optional<double> radius;
};
const FieldTable<TankSpec>& tank_table() {
  static const FieldTable<TankSpec> t{
      "propellant_tank",
      "A propellant tank: its propellant is a state (signal <name>.propellant); the spacecraft's mass is the dry mass plus "
      "every tank's propellant (spacecraft.mass is the initial total). An empty tank stops its thrusters (a located event).",
      {
          component_name<TankSpec>(),
          quantity(&TankSpec::propellant, "propellant", dim::mass, required, Range::non_negative(), "Propellant at t = 0"),
          // ---- variable mass properties (issue 14; docs/thrusters.md "Mass properties that move")
          optional_vec3(&TankSpec::position, "position", dim::length,
                        "Tank centre from the body's reference point (the centre of mass at t = 0, where thruster positions are "
                        "measured). Given for every tank: the centre of mass and the inertia move with the propellant used"),
          choice(&TankSpec::propellant_model, "propellant_model", {"point", "solid_sphere"}, "point",
                 "With a position: point (a point mass at the tank centre) or solid_sphere (a homogeneous sphere of `radius` "
                 "whose density falls as it drains: inertia 2/5 m R^2 about its centre)"),
          optional_quantity(&TankSpec::radius, "radius", dim::length, Range::positive(), "The sphere's radius (solid_sphere)"),
      }};
  return t;
}

/// Issue 14: with every tank placed (a `position`), the dry body that the totals at t = 0 imply
/// (spacecraft.mass and moments_of_inertia are the whole spacecraft's about its centre of mass at
/// t = 0, the reference point O); without any, nothing (the mass properties stay fixed).
std::optional<models::VariableMassModel> variable_mass_of(const std::vector<std::pair<TankSpec, Node>>& tanks, const sim::OrbitAttitudeModel& base) {
  bool any = false;
  for (const auto& [s, node] : tanks) any = any || s.position.has_value();
  if (!any) return std::nullopt;
  models::VariableMassModel vm;
  std::vector<double> propellant;
  for (const auto& [s, node] : tanks) {
    if (!s.position) node.fail("a `position` (once one tank is placed in the body, every tank must be)", "none");
    models::TankPlacement t;
    t.position_B = *s.position;
    t.shape = s.propellant_model == "solid_sphere" ? models::PropellantShape::SolidSphere : models::PropellantShape::Point;
    if (t.shape == models::PropellantShape::SolidSphere) {
      if (!s.radius) node.fail("a `radius` for a solid_sphere propellant", "none");
      t.radius_m = *s.radius;
    } else if (s.radius) {
      node.child("radius").fail("no radius for a point propellant (propellant_model: solid_sphere takes one)", format_number(*s.radius) + " m");
    }
    vm.tanks.push_back(t);
    propellant.push_back(s.propellant);
  }
  try {
    vm.dry = models::dry_body_from_total({base.mass_kg, Vec3::Zero(), models::InertiaTensor(base.rigid.J_B)}, vm.tanks, propellant);
  } catch (const std::invalid_argument& err) {
    tanks.front().second.fail("tanks whose propellant fits inside spacecraft.mass and moments_of_inertia", err.what());
  }
  return vm;
}

// ---- magnetorquers (issue 16) ----------------------------------------------------------------------

std::string magnetorquer_preset_choices() {
  std::string s;
  for (const auto& p : act::magnetorquer_preset_names()) s += (s.empty() ? "" : ", ") + p;
  return s;
}

struct CoilSpec {
  std::string name, preset;
  Eigen::Vector3d axis{1, 0, 0};
  std::optional<double> max_dipole, max_power;
};
const FieldTable<CoilSpec>& coil_table() {
  static const FieldTable<CoilSpec> t{
      "magnetorquer_coil",
      "One rod of a magnetorquer: its axis and dipole limit (or a book preset).",
      {
          text(&CoilSpec::name, "name", "", "Coil name (default: x, y, z for three coils, else c0, c1, ...)"),
          vec3(&CoilSpec::axis, "axis", dim::none, required, "Coil axis in body axes (normalised)"),
          text(&CoilSpec::preset, "preset", "", "A torquer of the book, §6.2.1: " + magnetorquer_preset_choices() + " (fills max_dipole)"),
          optional_quantity(&CoilSpec::max_dipole, "max_dipole", dim::magnetic_dipole, Range::positive(),
                            "Dipole limit m_max (default: the magnetorquer's max_dipole or preset)"),
          optional_quantity(&CoilSpec::max_power, "max_power", dim::power, Range::non_negative(),
                            "Electrical power at m_max (p = p_max (m/m_max)^2; default: the magnetorquer's)"),
      }};
  return t;
}

struct MagnetorquerSpec {
  std::string name, preset, command_kind = "dipole_B";
  std::optional<double> max_dipole;
  double max_power = 0;
  Eigen::Vector3d residual{0, 0, 0};
  std::vector<CoilSpec> coils;
  InputSpec command;
};
const FieldTable<MagnetorquerSpec>& magnetorquer_table() {
  static const FieldTable<MagnetorquerSpec> t{
      "magnetorquer",
      "Magnetorquers (book §1.9, §6.2): coils with axes and dipole limits whose moments add as vectors, the torque M = P x B "
      "in the right-hand side with the environment's field at the current position. The command is latched at each tick: a "
      "body dipole allocated over the coils and scaled as a whole to the limits (direction kept), or one moment per coil "
      "clipped to its limit. Without `coils`: three coils on body x, y, z. Signals <name>.dipole_B, <name>.commanded_dipole_B, "
      "<name>.moment[i], torque.magnetorquers_B.",
      {
          component_name<MagnetorquerSpec>(),
          section_list(&MagnetorquerSpec::coils, "coils", coil_table(), "The coils (default: three on body x, y, z)"),
          text(&MagnetorquerSpec::preset, "preset", "", "Every coil a torquer of the book: " + magnetorquer_preset_choices()),
          optional_quantity(&MagnetorquerSpec::max_dipole, "max_dipole", dim::magnetic_dipole, Range::positive(),
                            "Dipole limit of every coil that names none (or a preset)"),
          quantity(&MagnetorquerSpec::max_power, "max_power", dim::power, 0.0, Range::non_negative(),
                   "Electrical power of a coil at its limit, p = p_max (m/m_max)^2 (0: not modelled)"),
          vec3(&MagnetorquerSpec::residual, "residual_dipole", dim::magnetic_dipole, Eigen::Vector3d::Zero(),
               "The coils' residual dipole (remanence), body axes, always acting (the spacecraft's own: spacecraft.residual_dipole "
               "with disturbances.magnetic)"),
          input(&MagnetorquerSpec::command, "command", "A m^2: a body dipole (frame B, 3 values) or one value per coil",
                "The dipole command, e.g. bdot.dipole_B"),
          choice(&MagnetorquerSpec::command_kind, "command_kind", {"dipole_B", "per_coil"}, "dipole_B",
                 "dipole_B: a body-frame dipole allocated over the coils; per_coil: one moment per coil (e.g. one coil on \"bdot.dipole_B[1]\")"),
      }};
  return t;
}

// ---- control moment gyros (issue 15) ---------------------------------------------------------------

// ---- CMG gimbal drive and failures (issue 15, G19, G27)
struct CmgDriveSpec {
  std::string model = "ideal";
  double time_constant = 0.05;
  double T2 = 0.5, T3 = 0.5, k = 1e6, z_max = 5.0, d1 = 0.07, h = 0.045, d2 = 0.4, rho = 100.0, backlash = 0.0012;  // the book's, act::GimbalDriveParams
};
const FieldTable<CmgDriveSpec>& cmg_drive_table() {
  static const FieldTable<CmgDriveSpec> t{
      "cmg_drive",
      "How the gimbal follows its rate command (issue 15, G19). ideal: exactly (no gimbal inertia); rate_loop: beta'' = "
      "(lambda - beta')/T, a loop that cancels its load; book: the drive of book §5.4.4 (models/actuators/cmg.hpp "
      "gimbal_drive_derivative: the lead/lag corrector, the quadratic acceleration law with saturation, dry friction on the "
      "motor and the gimbal, the backlash spring of the gear), the gyroscopic load h.(-w x G g)/I_g on the gimbal. rate_loop "
      "and book need the cmg's gimbal_inertia; the gimbal rate is then a state and I_g beta' h joins the body's momentum. "
      "Accelerations are per unit I_g at the gearbox output (the book's, §5.5.2 defaults).",
      {
          choice(&CmgDriveSpec::model, "model", {"ideal", "rate_loop", "book"}, "ideal", "The drive model"),
          quantity(&CmgDriveSpec::time_constant, "time_constant", dim::time, 0.05, Range::positive(), "rate_loop: T"),
          quantity(&CmgDriveSpec::T2, "T2", dim::time, 0.5, Range::positive(), "book: corrector denominator T2"),
          quantity(&CmgDriveSpec::T3, "T3", dim::time, 0.5, Range::non_negative(),
                   "book: corrector numerator T3 (not in the book; T3 = T2 makes the corrector unity)"),
          quantity(&CmgDriveSpec::k, "k", dim::none, 1e6, Range::positive(), "book: quadratic-law gain k (z = k|x2|x2)"),
          quantity(&CmgDriveSpec::z_max, "z_max", dim::angular_acceleration, 5.0, Range::positive(),
                   "book: the acceleration saturation z*"),
          quantity(&CmgDriveSpec::d1, "motor_friction", dim::angular_acceleration, 0.07, Range::non_negative(),
                   "book: motor dry friction d1"),
          quantity(&CmgDriveSpec::h, "load_coefficient", dim::none, 0.045, Range::non_negative(),
                   "book: the gear load on the motor, h"),
          quantity(&CmgDriveSpec::d2, "gimbal_friction", dim::angular_acceleration, 0.4, Range::non_negative(),
                   "book: gimbal-axis dry friction d2"),
          quantity(&CmgDriveSpec::rho, "gear_frequency", dim::rate, 100.0, Range::positive(),
                   "book: gear stiffness as the frequency rho (spring rho^2 (delta - chi sign delta))"),
          quantity(&CmgDriveSpec::backlash, "backlash", dim::angle, 0.0012, Range::non_negative(),
                   "book: backlash half-width chi"),
      }};
  return t;
}

struct CmgFailureSpec {
  std::string mode = "none";
  double time = 0, brake = 0, brake_activation = 0;
};
const FieldTable<CmgFailureSpec>& cmg_failure_table() {
  static const FieldTable<CmgFailureSpec> t{
      "cmg_failure",
      "A CMG failure at a time (issue 15, G27; a located event). The cmg_steering laws pseudo_inverse, sr_inverse and weighted "
      "drop a failed CMG's column from then on; the book's laws go on as written.",
      {
          choice(&CmgFailureSpec::mode, "mode", {"none", "stop", "free_wheel", "rotor_loss"}, "none",
                 "none; stop (the gimbal locks at once: its rate to zero, the body takes the gimbal's momentum); free_wheel (power off: "
                 "the gimbal turns under the gyroscopic load alone, I_g (beta'' + h.w') = h.(-w x G g) - brake; needs gimbal_inertia and "
                 "a drive model); rotor_loss (a variable-speed rotor's speed loop and acceleration command are lost: Omega' = 0 from "
                 "then on, the gimbal goes on as commanded; needs a rotor). Law vscmg drops a failed CMG (any mode) with both its "
                 "columns"),
          quantity(&CmgFailureSpec::time, "time", dim::time, 0.0, Range::non_negative(), "When the CMG fails"),
          quantity(&CmgFailureSpec::brake, "brake", dim::inertia, 0.0, Range::non_negative(),
                   "free_wheel: the centrifugal brake's c in c beta'|beta'| [N m s^2]"),
          quantity(&CmgFailureSpec::brake_activation, "brake_activation", dim::angular_rate, 0.0, Range::non_negative(),
                   "free_wheel: the brake acts above this gimbal rate"),
      }};
  return t;
}

struct CmgRotorSpec {
  double inertia = 0, initial_speed = 0, speed_reference = 0, gain = 1, max_torque = 0;
  InputSpec acceleration_command;  // ---- VSCMG steering (issue 15)
};
const FieldTable<CmgRotorSpec>& cmg_rotor_table() {
  static const FieldTable<CmgRotorSpec> t{
      "cmg_rotor",
      "A variable-speed rotor (issue 15, G28): the rotor speed Omega (relative to its gimbal) a state, G = J_s Omega, under the speed "
      "loop Omega' = clamp(gain (speed_reference - Omega), +-max_torque/J_s) (models/actuators/cmg.hpp rotor_speed_loop_acceleration): "
      "the spin-up from rest at the torque limit takes J_s Omega_ref / max_torque. Signal <name>.rotor_speed. The cmg's momentum "
      "key, when given, is the nominal G the steering laws use (default J_s speed_reference).",
      {
          quantity(&CmgRotorSpec::inertia, "inertia", dim::inertia, 0.0, Range::non_negative(), "Rotor axial inertia J_s (0: a constant G)"),
          quantity(&CmgRotorSpec::initial_speed, "initial_speed", dim::angular_rate, 0.0, Range{}, "Omega at t = 0"),
          quantity(&CmgRotorSpec::speed_reference, "speed_reference", dim::angular_rate, 0.0, Range{}, "The speed loop's reference"),
          quantity(&CmgRotorSpec::gain, "gain", dim::rate, 1.0, Range::positive(), "The speed loop's gain k"),
          quantity(&CmgRotorSpec::max_torque, "max_torque", dim::torque, 0.0, Range::non_negative(), "The rotor motor's torque limit"),
          // ---- VSCMG steering (issue 15)
          input(&CmgRotorSpec::acceleration_command, "acceleration_command", "rad/s^2, e.g. steer.wheel_accels[0]",
                "The rotor acceleration Omega' (e.g. a cmg_steering law: vscmg): replaces the speed loop, clipped to +-max_torque/J_s, "
                "latched at each tick and held (optional)"),
      }};
  return t;
}

// ---- double gimbal (issue 15, G29)
struct CmgInnerGimbalSpec {
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double initial_angle = 0;
  InputSpec command;
  // ---- DGCMG drives and failures (review)
  double gimbal_inertia = 0;
  CmgDriveSpec drive;
  CmgFailureSpec failure;
};
const FieldTable<CmgInnerGimbalSpec>& cmg_inner_gimbal_table() {
  static const FieldTable<CmgInnerGimbalSpec> t{
      "cmg_inner_gimbal",
      "A second (inner) gimbal: the cmg becomes a double-gimbal CMG (issue 15, G29; models/actuators/cmg.hpp DgcmgParams, digest A13). "
      "gimbal_axis is then the outer axis a_o (fixed in the body, angle beta = <name>.angle), the inner axis a_i = R(a_o, beta) axis "
      "is carried by the outer gimbal (angle gamma = <name>.inner_angle), g = R(a_o, beta) R(axis, gamma) spin_ref, and the body gets "
      "-G (beta' a_o x g + gamma' a_i x g) - w x G g. Both rates are latched commands, clipped to rate_limit. A cmg_steering module "
      "whose CMGs all have an inner gimbal steers both gimbals (law pseudo_inverse or sr_inverse, with the inner-gimbal lock guard; "
      "issue 15). Drives and failures (docs/cmg.md): each gimbal ideal or rate_loop (the cmg's own drive, gimbal_inertia I_o and "
      "failure are the outer gimbal's: I_o about a_o of the outer gimbal with the inner gimbal and rotor; these are the inner "
      "gimbal's: I_i about a_i of the inner gimbal with the rotor); a driven gimbal's rate is a state and h = G g + I_o beta' a_o + "
      "I_i gamma' a_i. The book drive and free_wheel are not offered for a double gimbal (no book data); failure mode stop locks that "
      "gimbal and the steering drops its column. No variable-speed rotor.",
      {
          vec3(&CmgInnerGimbalSpec::axis, "axis", dim::none, Eigen::Vector3d::Zero(),
               "Inner gimbal axis a_i0 at beta = 0, body axes, perpendicular to gimbal_axis and spin_ref (0: no inner gimbal)"),
          quantity(&CmgInnerGimbalSpec::initial_angle, "initial_angle", dim::angle, 0.0, Range{}, "Inner gimbal angle gamma at t = 0"),
          input(&CmgInnerGimbalSpec::command, "command", "rad/s", "The inner gimbal-rate command"),
          // ---- DGCMG drives and failures (review)
          quantity(&CmgInnerGimbalSpec::gimbal_inertia, "gimbal_inertia", dim::inertia, 0.0, Range::non_negative(),
                   "I_i: the inner gimbal with the rotor about the inner axis; needs drive model rate_loop"),
          section(&CmgInnerGimbalSpec::drive, "drive", cmg_drive_table(), "The inner gimbal's drive: ideal or rate_loop (time_constant T_i)"),
          section(&CmgInnerGimbalSpec::failure, "failure", cmg_failure_table(), "The inner gimbal's failure: mode stop at a time"),
      }};
  return t;
}

// ---- rotor suspension (issue 15, G17/G18)
struct CmgSuspensionSpec {
  std::string model = "rigid";
  std::optional<double> transverse_inertia, stiffness;
  double damping = 0, derivative_time = 0, integral_time = 0;
  std::vector<double> initial_tilt, initial_tilt_rate;
};
const FieldTable<CmgSuspensionSpec>& cmg_suspension_table() {
  static const FieldTable<CmgSuspensionSpec> t{
      "cmg_suspension",
      "The rotor on a compliant suspension (issue 15, G17/G18; sim/spacecraft/spacecraft_cmg_suspension.hpp, docs/cmg.md): the "
      "rotor tilts relative to its gimbal by alpha1 (about the gimbal axis, signal <name>.tilt_gimbal) and alpha2 (about the "
      "sensitivity axis g x h, <name>.tilt_sensitivity), states <name>.tilt; its momentum G (g - alpha1 s + alpha2 h) + I3 alpha' "
      "joins the body's and the suspension's torque acts between rotor and gimbal. elastic: a spring C1 = stiffness (and damping) with "
      "the rotor's transverse inertia I3, book §5.4.2 Fig. 5.18 (nutation and precession, digest V3); em_bearing: the precession-only "
      "electromagnetic-bearing model (5.2) as corrected in digest §6 item 6, g = C/G with C = stiffness, the regulator W = 1 + T s (PD) "
      "or 1 + 1/(T0 s) + T s (PID) and the feedforward G lambda of the gimbal-rate command. Constant-speed single-gimbal CMGs only.",
      {
          choice(&CmgSuspensionSpec::model, "model", {"rigid", "elastic", "em_bearing"}, "rigid", "rigid (no tilt states), elastic or em_bearing"),
          optional_quantity(&CmgSuspensionSpec::transverse_inertia, "transverse_inertia", dim::inertia, Range::positive(),
                            "elastic: the rotor's equatorial inertia I3 (required)"),
          optional_quantity(&CmgSuspensionSpec::stiffness, "stiffness", dim::torsional_stiffness, Range::positive(),
                            "The angular stiffness: C1 (elastic) or C of the bearings (em_bearing; g = C/G); required"),
          quantity(&CmgSuspensionSpec::damping, "damping", dim::torsional_damping, 0.0, Range::non_negative(),
                   "elastic: a viscous damper in parallel with the spring"),
          quantity(&CmgSuspensionSpec::derivative_time, "derivative_time", dim::time, 0.0, Range::non_negative(),
                   "em_bearing: the regulator's T in W = 1 + T s (book §5.5.2: 0.08 s)"),
          quantity(&CmgSuspensionSpec::integral_time, "integral_time", dim::time, 0.0, Range::non_negative(),
                   "em_bearing: the regulator's T0 in W = 1 + 1/(T0 s) + T s (0: PD; book §5.5.2: 0.6 s)"),
          quantity_list(&CmgSuspensionSpec::initial_tilt, "initial_tilt", dim::angle, Range{}, "[alpha1, alpha2] at t = 0 (default 0)"),
          quantity_list(&CmgSuspensionSpec::initial_tilt_rate, "initial_tilt_rate", dim::angular_rate, Range{},
                        "elastic: [alpha1', alpha2'] at t = 0 (default 0)"),
      }};
  return t;
}

struct CmgSpec {
  std::string name, preset;
  std::optional<double> momentum, rate_limit;
  Eigen::Vector3d gimbal_axis{0, 0, 1}, spin_ref{1, 0, 0};
  double initial_angle = 0;
  InputSpec command;
  double gimbal_inertia = 0;  // ---- gimbal dynamics and failures (issue 15)
  CmgDriveSpec drive;
  CmgFailureSpec failure;
  CmgRotorSpec rotor;
  CmgInnerGimbalSpec inner_gimbal;  // ---- double gimbal (issue 15, G29)
  CmgSuspensionSpec suspension;     // ---- rotor suspension (issue 15, G17/G18)
};
const FieldTable<CmgSpec>& cmg_table() {
  static const FieldTable<CmgSpec> t{
      "cmg",
      "A single-gimbal control moment gyro (book §1.12, §5.2; models/actuators/cmg.hpp): rotor momentum G along g(beta) = cos beta "
      "g_ref + sin beta (h x g_ref), the gimbal angle beta a state. The gimbal-rate command is latched at each tick, clipped to the "
      "rate limit and held; the body gets -dh/dt - w x h (gimbal inertia only with a `drive` model, then the gimbal rate is a state). Signals <name>.angle, <name>.rate, "
      "<name>.momentum_B, h_cmg_B, torque.cmgs_B (-dh/dt), cmgs.work (the motors' work).",
      {
          component_name<CmgSpec>(),
          text(&CmgSpec::preset, "preset", "", "gyrodyne: the book's gyrodyne (§1.12), G = 1000 N m s, 12 deg/s"),
          optional_quantity(&CmgSpec::momentum, "momentum", dim::angular_momentum, Range::positive(), "Rotor momentum G (constant; or a preset)"),
          optional_quantity(&CmgSpec::rate_limit, "rate_limit", dim::angular_rate, Range::positive(),
                            "Gimbal rate limit lambda* (default 12 deg/s, the book's)"),
          vec3(&CmgSpec::gimbal_axis, "gimbal_axis", dim::none, required, "Gimbal axis h in body axes (normalised)"),
          vec3(&CmgSpec::spin_ref, "spin_ref", dim::none, required,
               "Rotor direction g_ref at beta = 0, body axes, perpendicular to the gimbal axis (normalised)"),
          quantity(&CmgSpec::initial_angle, "initial_angle", dim::angle, 0.0, Range{}, "Gimbal angle beta at t = 0"),
          input(&CmgSpec::command, "command", "rad/s, e.g. \"steer.rates[0]\"", "The gimbal-rate command"),
          quantity(&CmgSpec::gimbal_inertia, "gimbal_inertia", dim::inertia, 0.0, Range::non_negative(),
                   "Gimbal (with rotor) inertia about the gimbal axis I_g; needs a drive model other than ideal (a double gimbal: I_o, "
                   "the outer gimbal with the inner gimbal and rotor it carries, about the outer axis)"),
          section(&CmgSpec::drive, "drive", cmg_drive_table(), "Gimbal drive (G19)"),
          section(&CmgSpec::failure, "failure", cmg_failure_table(), "Failure injection (G27)"),
          section(&CmgSpec::rotor, "rotor", cmg_rotor_table(), "Variable-speed rotor (G28)"),
          section(&CmgSpec::inner_gimbal, "inner_gimbal", cmg_inner_gimbal_table(), "A second gimbal: the double-gimbal CMG (G29)"),
          section(&CmgSpec::suspension, "suspension", cmg_suspension_table(), "The rotor on an elastic suspension or EM bearings (G17/G18)"),
      }};
  return t;
}

// ---- solar arrays (issue 16) ---------------------------------------------------------------------

struct CableDrumSpec {
  double min_angle = 0, max_angle = 0, stop_stiffness = 0, stop_damping = 0;
  bool limit_switch = false;  // ---- limit switch (issue 16)
  double switch_margin = 0;
};
const FieldTable<CableDrumSpec>& cable_drum_table() {
  static const FieldTable<CableDrumSpec> t{
      "cable_drum",
      "The cable drum of book §7.6: the array's travel [min_angle, max_angle] with a mechanical stop (a one-sided spring and damper "
      "on the array) beyond it. Absent: slip rings, unlimited rotation.",
      {
          quantity(&CableDrumSpec::min_angle, "min_angle", dim::angle, required, Range{}, "Lower end of the travel"),
          quantity(&CableDrumSpec::max_angle, "max_angle", dim::angle, required, Range{}, "Upper end of the travel (> min_angle)"),
          quantity(&CableDrumSpec::stop_stiffness, "stop_stiffness", dim::torsional_stiffness, required, Range::non_negative(), "The stop's stiffness"),
          quantity(&CableDrumSpec::stop_damping, "stop_damping", dim::torsional_damping, 0.0, Range::non_negative(), "The stop's damping while engaged"),
          boolean(&CableDrumSpec::limit_switch, "limit_switch", false,
                  "The limit switch of §7.6 that reverses the drive when it is reached (a located event; the motor's command is turned away from "
                  "the end until the command itself points away)"),
          quantity(&CableDrumSpec::switch_margin, "switch_margin", dim::angle, 0.0, Range::non_negative(),
                   "Where the limit switch sits, inside each end of the travel (< half the travel; the drive's coast must fit in it)"),
      }};
  return t;
}

struct SolarArraySpec {
  std::string name, command_kind;
  Eigen::Vector3d hinge_axis{0, 1, 0}, normal{1, 0, 0}, hinge_point{0, 0, 0}, cm_offset{0, 0, 0}, moments{0, 0, 0}, products{0, 0, 0};
  double mass = 0, gear_ratio = 1, stiffness = 0, damping = 0, backlash = 0, rotor_inertia = 0, shaft_flywheel = 0, flywheel = 0;
  bool output_reverses = true, compensate = false;
  double flywheel_gain = 0, hinge_friction = 0, motor_friction = 0, flywheel_friction = 0, rate_loop_gain = 0;
  std::optional<double> max_motor_torque;
  double initial_angle = 0, area = 0, specific_power = 0;
  std::optional<CableDrumSpec> drum;
  InputSpec command;
};
const FieldTable<SolarArraySpec>& solar_array_table() {
  static const FieldTable<SolarArraySpec> t{
      "solar_array",
      "A solar array on a geared single-axis drive (book §7.4, §7.6; models/actuators/solar_array_drive.hpp, docs/solar_arrays.md): a "
      "second body on a hinge, its centre of mass on the hinge line, with the motor rotor, gear stiffness, damping and backlash, an "
      "optional compensating flywheel and cable drum. States theta, theta', phi, phi' (and the flywheel's speed); the array's inertia "
      "moves with theta and its momentum joins the body's. moments_of_inertia of the spacecraft exclude the arrays and include the "
      "drives' rotors and flywheels; mass is the total. Signals <name>.angle, .rate, .motor_rate, .flywheel_rate, .windup, "
      ".gear_torque, .motor_torque, .command, .sun_angle (normal to Sun), .ideal_angle (theta*), .misalignment, .power_factor, "
      ".power, and h_arrays_B.",
      {
          component_name<SolarArraySpec>(),
          vec3(&SolarArraySpec::hinge_axis, "hinge_axis", dim::none, Eigen::Vector3d(0, 1, 0), "Hinge axis a in body axes (normalised)"),
          vec3(&SolarArraySpec::normal, "normal", dim::none, Eigen::Vector3d(1, 0, 0),
               "The array normal n0 at theta = 0, body axes, perpendicular to the hinge axis (normalised)"),
          vec3(&SolarArraySpec::hinge_point, "hinge_point", dim::length, Eigen::Vector3d::Zero(), "Hinge point from the bus centre of mass, body axes"),
          quantity(&SolarArraySpec::mass, "mass", dim::mass, required, Range::positive(), "The array's mass (part of spacecraft.mass)"),
          vec3(&SolarArraySpec::cm_offset, "cm_offset", dim::length, Eigen::Vector3d::Zero(),
               "The array's centre of mass from the hinge point, along the hinge axis"),
          vec3(&SolarArraySpec::moments, "moments_of_inertia", dim::inertia, required,
               "The array's principal-axis moments about its centre of mass (array axes = body axes at theta = 0)"),
          vec3(&SolarArraySpec::products, "products_of_inertia", dim::inertia, Eigen::Vector3d::Zero(), "J_xy, J_xz, J_yz of the array"),
          quantity(&SolarArraySpec::gear_ratio, "gear_ratio", dim::none, 1.0, Range::closed(1.0, 1e7), "Reduction ratio i (book: 14400)"),
          boolean(&SolarArraySpec::output_reverses, "output_reverses", true,
                  "The output turns against the motor (odd number of external meshes, N = -i); false: a wave gear, N = +i"),
          quantity(&SolarArraySpec::stiffness, "gear_stiffness", dim::torsional_stiffness, required, Range::positive(),
                   "Torsional stiffness at the output (book [4]: 3400 N m/rad)"),
          quantity(&SolarArraySpec::damping, "gear_damping", dim::torsional_damping, 0.0, Range::non_negative(), "Viscous damping of the gear at the output"),
          quantity(&SolarArraySpec::backlash, "backlash", dim::angle, 0.0, Range::non_negative(), "Total free play at the output (book [4]: 4.5 arcmin)"),
          quantity(&SolarArraySpec::rotor_inertia, "rotor_inertia", dim::inertia, required, Range::positive(), "The motor rotor's axial inertia"),
          quantity(&SolarArraySpec::shaft_flywheel, "shaft_flywheel_inertia", dim::inertia, 0.0, Range::non_negative(),
                   "A compensating flywheel on the motor shaft (book [7.4-g]: rotor + flywheel = J_a/i cancels the reaction)"),
          boolean(&SolarArraySpec::compensate, "compensating_shaft_flywheel", false,
                  "Size the shaft flywheel to J_a/i - rotor_inertia (instead of shaft_flywheel_inertia)"),
          quantity(&SolarArraySpec::flywheel, "flywheel_inertia", dim::inertia, 0.0, Range::non_negative(),
                   "A separate compensating flywheel with its own motor (0: none)"),
          quantity(&SolarArraySpec::flywheel_gain, "flywheel_gain", dim::rate, 0.0, Range::non_negative(),
                   "The separate flywheel's regulator T_f = -k (J_a theta' + J_m phi' + J_f Omega_f)"),
          quantity(&SolarArraySpec::hinge_friction, "hinge_friction", dim::torsional_damping, 0.0, Range::non_negative(), "Viscous friction at the hinge"),
          quantity(&SolarArraySpec::motor_friction, "motor_friction", dim::torsional_damping, 0.0, Range::non_negative(), "Viscous friction of the motor"),
          quantity(&SolarArraySpec::flywheel_friction, "flywheel_friction", dim::torsional_damping, 0.0, Range::non_negative(),
                   "Viscous friction of the separate flywheel"),
          choice(&SolarArraySpec::command_kind, "command_kind", {"rate", "motor_torque"}, "rate",
                 "rate: an output-shaft rate [rad/s] that the drive's speed loop follows; motor_torque: the motor's torque [N m] held"),
          quantity(&SolarArraySpec::rate_loop_gain, "rate_loop_gain", dim::torsional_damping, 0.0, Range::non_negative(),
                   "The speed loop T_m = k (N rate - phi') on the motor shaft (command_kind rate)"),
          optional_quantity(&SolarArraySpec::max_motor_torque, "max_motor_torque", dim::torque, Range::positive(), "The motor's torque limit (default: none)"),
          quantity(&SolarArraySpec::initial_angle, "initial_angle", dim::angle, 0.0, Range{}, "theta at t = 0 (no windup)"),
          quantity(&SolarArraySpec::area, "area", dim::area, 0.0, Range::non_negative(), "Cell area for the power signal"),
          quantity(&SolarArraySpec::specific_power, "specific_power", dim::none, 0.0, Range::non_negative(),
                   "Specific power [W/m^2] at normal incidence (book: 50-120 W/m^2 near the Earth)"),
          optional_section(&SolarArraySpec::drum, "cable_drum", cable_drum_table(), "A cable drum limiting the travel (absent: slip rings)"),
          input(&SolarArraySpec::command, "command", "rad/s (rate) or N m (motor_torque), e.g. track.rate_command", "The drive's command"),
      }};
  return t;
}

struct SpeedProfileSpec {
  double creep_rate = 0, backlash = 0, acceleration = 0, working_rate = 0, coast_deceleration = 0;
};
const FieldTable<SpeedProfileSpec>& speed_profile_table() {
  static const FieldTable<SpeedProfileSpec> t{
      "speed_profile",
      "The drive speed profile of book §7.5, Fig. 7.14 (output-shaft rates): creep until the backlash is taken up, accelerate to the "
      "working rate, cruise, coast down to rest.",
      {
          quantity(&SpeedProfileSpec::creep_rate, "creep_rate", dim::angular_rate, required, Range::positive(), "Creep rate"),
          quantity(&SpeedProfileSpec::backlash, "backlash", dim::angle, 0.0, Range::non_negative(), "Backlash taken up by the creep"),
          quantity(&SpeedProfileSpec::acceleration, "acceleration", dim::angular_acceleration, required, Range::positive(), "Acceleration"),
          quantity(&SpeedProfileSpec::working_rate, "working_rate", dim::angular_rate, required, Range::positive(), "Working rate (>= creep_rate)"),
          quantity(&SpeedProfileSpec::coast_deceleration, "coast_deceleration", dim::angular_acceleration, required, Range::positive(),
                   "Coast-down deceleration"),
      }};
  return t;
}

struct ArrayTrackingSpec {
  std::string name, array, law, hysteresis;
  std::optional<double> period;
  double gain = 0.1, max_rate = 0.0174532925199432957692, kp = 0, kd = 0, slew_rate = 0;
  double sigma1 = 0, sigma2 = 0, fov = 0, alpha_max = 0, back_threshold = 0, mir_rate = 0.8 * 0.0174532925199432957692, elektro_hysteresis = 0;
  double arrival = 0.05 * 0.0174532925199432957692;
  long long sectors = 16;
  bool acquire = true;
  std::optional<SpeedProfileSpec> profile;
  InputSpec sun, angle, rate;
};
const FieldTable<ArrayTrackingSpec>& solar_array_tracking_table() {
  static const FieldTable<ArrayTrackingSpec> t{
      "solar_array_tracking",
      "Solar-array tracking (issue 16; control/solar_array_pointing.hpp, book §7.3-§7.5): the misalignment alpha of the array's "
      "normal from the Sun's projection, from the measured angle and the Sun in body axes, and the logic at the module's period. "
      "Laws: continuous (rate_command = clamp(gain alpha + Sun rate, max_rate), torque_command = (kp alpha + kd (Sun rate - "
      "theta'))/N), start_stop (three-field Sun sensor, hysteresis small or large), commanded_start_stop (central computer, Fig. "
      "7.12), mir_sectors (16 sectors), elektro (two positions 0 and 90 deg). Outputs rate_command [rad/s], torque_command [N m], "
      "misalignment [rad], state (-1/0/+1, the Mir sector or the Elektro position), target [rad].",
      {
          component_name<ArrayTrackingSpec>(),
          module_period<ArrayTrackingSpec>(),
          text(&ArrayTrackingSpec::array, "array", required, "The solar_array it drives (its mount and gear)"),
          choice(&ArrayTrackingSpec::law, "law", {"continuous", "start_stop", "commanded_start_stop", "mir_sectors", "elektro"}, required, "The logic"),
          quantity(&ArrayTrackingSpec::gain, "gain", dim::rate, 0.1, Range::positive(), "continuous: k of the rate law"),
          quantity(&ArrayTrackingSpec::max_rate, "max_rate", dim::angular_rate, 0.0174532925199432957692, Range::positive(), "continuous: rate limit"),
          quantity(&ArrayTrackingSpec::kp, "kp", dim::torsional_stiffness, 0.0, Range::non_negative(), "continuous: PD proportional gain (array torque)"),
          quantity(&ArrayTrackingSpec::kd, "kd", dim::torsional_damping, 0.0, Range::non_negative(), "continuous: PD rate gain (array torque)"),
          quantity(&ArrayTrackingSpec::slew_rate, "slew_rate", dim::angular_rate, 0.0, Range::non_negative(),
                   "start_stop, commanded_start_stop, elektro: the drive's rate while moving"),
          quantity(&ArrayTrackingSpec::sigma1, "sigma1", dim::angle, 0.0, Range::non_negative(), "start_stop: В (Н) lit beyond +sigma1 (-sigma1)"),
          quantity(&ArrayTrackingSpec::sigma2, "sigma2", dim::angle, 0.0, Range::non_negative(), "start_stop: ЗН lit inside +-sigma2"),
          quantity(&ArrayTrackingSpec::fov, "field_of_view", dim::angle, 0.0, Range::non_negative(), "start_stop: the sensor's half field of view"),
          choice(&ArrayTrackingSpec::hysteresis, "hysteresis", {"small", "large"}, "small",
                 "start_stop: small (stop when В goes dark) or large (stop when Н lights)"),
          boolean(&ArrayTrackingSpec::acquire, "acquire", true,
                  "start_stop: with the Sun outside the field of view, turn toward it at slew_rate (state +-2) until a field lights"),
          quantity(&ArrayTrackingSpec::alpha_max, "alpha_max", dim::angle, 0.0, Range::non_negative(), "commanded_start_stop: start at alpha_max"),
          quantity(&ArrayTrackingSpec::back_threshold, "back_threshold", dim::angle, 0.0, Range::non_negative(),
                   "commanded_start_stop: drive back below -back_threshold (> alpha_max)"),
          integer(&ArrayTrackingSpec::sectors, "sectors", 16LL, Range::closed(2, 360), "mir_sectors: number of sectors"),
          quantity(&ArrayTrackingSpec::mir_rate, "sector_slew_rate", dim::angular_rate, 0.8 * 0.0174532925199432957692, Range::positive(),
                   "mir_sectors: slew rate (book 0.8 deg/s)"),
          quantity(&ArrayTrackingSpec::arrival, "arrival_tolerance", dim::angle, 0.05 * 0.0174532925199432957692, Range::positive(),
                   "mir_sectors: the drive stops within this of the sector's middle (above the drive's lag, or it hunts)"),
          quantity(&ArrayTrackingSpec::elektro_hysteresis, "elektro_hysteresis", dim::angle, 0.0, Range::non_negative(), "elektro: switching hysteresis"),
          optional_section(&ArrayTrackingSpec::profile, "speed_profile", speed_profile_table(), "mir_sectors, elektro: turns follow this profile"),
          input(&ArrayTrackingSpec::sun, "sun", "1, body axes, e.g. truth.sun_B", "The Sun direction"),
          input(&ArrayTrackingSpec::angle, "angle", "rad, e.g. truth.array_angles[0]", "The array's measured angle"),
          input(&ArrayTrackingSpec::rate, "rate", "rad/s, e.g. truth.array_rates[0]", "The array's measured rate (continuous PD; optional)"),
      }};
  return t;
}

/// A named CMG cluster of book ch. 5 expanded into single-gimbal CMGs <name>_1 ... <name>_n (issue
/// 15: a cluster preset as a scenario key), the geometry of control/cmg_cluster.hpp.
struct CmgClusterSpec {
  std::string name, layout;
  double momentum = 0;
  std::optional<double> rate_limit;
  std::vector<double> initial_angles;
  InputSpec command;
};
const FieldTable<CmgClusterSpec>& cmg_cluster_table() {
  static const FieldTable<CmgClusterSpec> t{
      "cmg_cluster",
      "A CMG cluster preset of book ch. 5 (control/cmg_cluster.hpp, docs/cmg.md) expanded into cmg components <name>_1 ... <name>_n "
      "with the preset's gimbal axes and reference rotor directions: pair (the scissored pair), parallel3 (three parallel "
      "gimbals), two_pair (Fig. 5.48), pyramid (54.74 deg, azimuths 45 + k 90 deg), octahedron, dodecahedron (as on Mir), "
      "icosahedron. Member i reads `command`[i-1] (e.g. a cmg_steering's rates); list the members in the steering module.",
      {
          text(&CmgClusterSpec::name, "name", required, "Cluster name; the members are <name>_1 ... <name>_n"),
          choice(&CmgClusterSpec::layout, "layout", control::named_cmg_cluster_names(), required, "The cluster preset"),
          quantity(&CmgClusterSpec::momentum, "momentum", dim::angular_momentum, required, Range::positive(), "Rotor momentum G of every member"),
          optional_quantity(&CmgClusterSpec::rate_limit, "rate_limit", dim::angular_rate, Range::positive(),
                            "Gimbal rate limit lambda* of every member (default 12 deg/s, the book's)"),
          quantity_list(&CmgClusterSpec::initial_angles, "initial_angles", dim::angle, Range{},
                        "Gimbal angles at t = 0, one per member (default all 0)"),
          input(&CmgClusterSpec::command, "command", "rad/s, one value per member, e.g. steer.rates", "The gimbal-rate commands"),
      }};
  return t;
}

struct TruthSpec {
  std::string name;
  std::optional<double> period;
};
const FieldTable<TruthSpec>& truth_table() {
  static const FieldTable<TruthSpec> t{
      "truth",
      "The exact state at each tick: outputs q_BI, w_B, r_I, v_I, sun_B (unit), B_B (T), wheel_speed (one per wheel, in the "
      "order of `actuators`), h_wheels_B; with CMGs also cmg_angles (one per CMG, in the order of `actuators`) and h_cmg_B (with a double-gimbal CMG also cmg_inner_angles, with a variable-speed rotor cmg_rotor_speeds, one per CMG, 0 where a CMG has none; issue 15); with solar arrays array_angles and "
      "array_rates (one per array, in the order of `actuators`).",
      {
          component_name<TruthSpec>(),
          optional_quantity(&TruthSpec::period, "period", dim::time, Range::positive(), "Sample period (a multiple of clock.base_period)"),
      }};
  return t;
}

// ---- sensors with error models (issue 13; models/sensors/, docs/sensors.md) -----------------------
//
// Every sensor type takes the keys of the common output chain (chain_fields) in its own unit, then
// its own keys. The spec is checked here by key (ranges), then by the model's validate(), whose
// message names a field: that field is mapped back to its key for the FILE:LINE:key message.

/// A per-axis value: one value for every axis, or a list of 1 to 3 (the last repeated).
template <class S>
Field<S> axes_quantity(std::optional<Eigen::Vector3d> S::*member, std::string key, Dimension d, Range each, std::string description) {
  FieldDoc doc{key, "value or list per axis (" + detail::type_of(d) + ")", detail::unit_of(d), each.text(), "optional", std::move(description)};
  return {doc, [=](const Node& parent, S& out) {
            const auto c = parent.find(key);
            if (!c) return;
            Eigen::Vector3d v;
            if (c->is_list()) {
              const std::vector<double> xs = c->as_quantity_list(d, each);
              if (xs.empty() || xs.size() > 3) c->fail("one value, or a list of 1 to 3 (one per axis)");
              for (int i = 0; i < 3; ++i) v[i] = xs[std::min<std::size_t>(static_cast<std::size_t>(i), xs.size() - 1)];
            } else {
              v.setConstant(c->as_quantity(d, each));
            }
            out.*member = v;
          }};
}

struct FaultSpec {
  std::string type;
  double start = 0;
  std::optional<double> duration;
  Eigen::Vector3d value{0, 0, 0};
};
/// The fault list of a sensor whose unit has dimension d (spike: d, bias_drift: d per second).
const FieldTable<FaultSpec>& fault_table(const Dimension& d) {
  auto make = [](const Dimension& dd) {
    const Field<FaultSpec> value{
        FieldDoc{"value", "value or list per axis", detail::unit_of(dd), "", "0",
                 "spike: the added value [" + detail::unit_of(dd) + "]; bias_drift: the drift rate [" + detail::unit_of(dd) + "/s]"},
        [dd](const Node& parent, FaultSpec& out) {
          const auto c = parent.find("value");
          if (!c) return;
          const Dimension vd = out.type == "bias_drift" ? dd / dim::time : dd;
          if (c->is_list()) {
            const std::vector<double> xs = c->as_quantity_list(vd);
            if (xs.empty() || xs.size() > 3) c->fail("one value, or a list of 1 to 3 (one per axis)");
            for (int i = 0; i < 3; ++i) out.value[i] = xs[std::min<std::size_t>(static_cast<std::size_t>(i), xs.size() - 1)];
          } else {
            out.value.setConstant(c->as_quantity(vd));
          }
        }};
    return FieldTable<FaultSpec>{
        "sensor_fault",
        "A fault over the samples with t in [start, start + duration): stuck (repeats its first sample, still valid), off "
        "(invalid, 0), spike (+value), bias_drift (+value (t - start)). docs/sensors.md, output chain.",
        {
            choice(&FaultSpec::type, "type", {"stuck", "off", "spike", "bias_drift"}, required, "Kind of fault"),
            quantity(&FaultSpec::start, "start", dim::time, required, Range{}, "Start time"),
            optional_quantity(&FaultSpec::duration, "duration", dim::time, Range::non_negative(),
                              "Duration (default: for ever; 0: the single first sample at or after start)"),
            value,
        },
        [](const Node& node, FaultSpec& f) {
          if ((f.type == "stuck" || f.type == "off") && node.has("value")) node.child("value").fail("no value for a " + f.type + " fault");
        }};
  };
  static const FieldTable<FaultSpec> rate = make(dim::angular_rate), angle = make(dim::angle), field = make(dim::magnetic_field);
  if (d == dim::angular_rate) return rate;
  if (d == dim::magnetic_field) return field;
  return angle;
}

/// The keys of the common output chain (models/sensors/output_chain.hpp), every error term a key.
struct ChainSpec {
  std::string name;
  std::optional<double> period, delay;
  std::optional<Eigen::Matrix3d> mounting, misalignment;
  std::optional<Eigen::Vector3d> bias, noise, noise_density, markov_sigma, markov_tau, random_walk, scale_factor, lsb, range,
      saturation, loss_limit;
  std::vector<FaultSpec> faults;
};
template <class S>
std::vector<Field<S>> chain_fields(const Dimension& d, const std::string& mounting_default) {
  const std::string u = detail::unit_of(d);
  return {
      text<S>(&S::name, "name", required, "Component name (its outputs are <name>.<port>)"),
      optional_quantity<S>(&S::period, "period", dim::time, Range::positive(), "Sample period T, a multiple of clock.base_period (default: the base period)"),
      optional_quantity<S>(&S::delay, "delay", dim::time, Range::non_negative(), "Output delay, a whole number (0 to 16) of sample periods"),
      optional_mat3<S>(&S::mounting, "mounting", dim::none,
                       "Mounting C_SB: rows = the sensor axes in body axes, a proper rotation (default: " + mounting_default + ")"),
      axes_quantity<S>(&S::bias, "bias", d, Range{}, "Constant bias b per sensor axis"),
      axes_quantity<S>(&S::noise, "noise", d, Range::non_negative(), "White noise, 1 sigma per sample"),
      axes_quantity<S>(&S::noise_density, "noise_density", dim::none, Range::non_negative(),
                       "White noise as a density N [" + u + " sqrt(s), SI number; a gyro's angle random walk in rad/sqrt(s)]: sigma = N / sqrt(T) (instead of noise)"),
      axes_quantity<S>(&S::markov_sigma, "markov_sigma", d, Range::non_negative(), "First-order Gauss-Markov bias: stationary 1 sigma"),
      axes_quantity<S>(&S::markov_tau, "markov_tau", dim::time, Range::positive(), "Gauss-Markov correlation time (default: infinite, a turn-on bias drawn once)"),
      axes_quantity<S>(&S::random_walk, "random_walk", dim::none, Range::non_negative(),
                       "Random-walk bias density K [" + u + "/sqrt(s), SI number; a gyro's rate random walk]: Var = K^2 t"),
      axes_quantity<S>(&S::scale_factor, "scale_factor", dim::none, Range::above(-1.0), "Relative scale-factor error per axis"),
      optional_mat3<S>(&S::misalignment, "misalignment", dim::none, "Cross-coupling matrix N (small angles, zero diagonal): y = (I + diag(s) + N) u"),
      axes_quantity<S>(&S::lsb, "lsb", d, Range::non_negative(), "Quantisation step (0: none)"),
      axes_quantity<S>(&S::range, "range", d, Range::positive(), "Output range: clipped to +-range"),
      axes_quantity<S>(&S::saturation, "saturation", d, Range::positive(), "End of the linear zone: the input saturates there"),
      axes_quantity<S>(&S::loss_limit, "loss_limit", d, Range::positive(), "Beyond this |input| the signal is lost (invalid)"),
      section_list<S, FaultSpec>(&S::faults, "faults", fault_table(d), "Faults at times (at most 4)"),
  };
}
template <class S>
std::vector<Field<S>> with_chain(const Dimension& d, const std::string& mounting_default, std::vector<Field<S>> own) {
  std::vector<Field<S>> f = chain_fields<S>(d, mounting_default);
  for (auto& x : own) f.push_back(std::move(x));
  return f;
}

struct RateGyroSpec : ChainSpec {
  long long axes = 3;
  bool frame_dynamics = false;
  double nu = 2 * kPi * 5, xi = 0.707;
};
const FieldTable<RateGyroSpec>& rate_gyro_table() {
  static const FieldTable<RateGyroSpec> t{
      "rate_gyro",
      "Rate gyro (book §1.8): the body rate about the input axes (rows of mounting) through the output chain, optionally "
      "through the frame dynamics W(s) = nu^2/(s^2 + 2 xi nu s + nu^2). Outputs rate_S (rad/s, sensor axes), rate_B (3 "
      "axes: C_SB^T rate_S, body axes, for `rate:` inputs), valid.",
      with_chain<RateGyroSpec>(dim::angular_rate, "identity",
                               {
                                   integer<RateGyroSpec>(&RateGyroSpec::axes, "axes", 3LL, Range::closed(1, 3), "Measuring axes (the first rows of mounting)"),
                                   boolean<RateGyroSpec>(&RateGyroSpec::frame_dynamics, "frame_dynamics", false, "Each axis through the DUS frame dynamics (1.4)"),
                                   quantity<RateGyroSpec>(&RateGyroSpec::nu, "natural_frequency", dim::rate, 2 * kPi * 5, Range::positive(),
                                                          "Frame natural frequency nu (book L911: 5 Hz)"),
                                   quantity<RateGyroSpec>(&RateGyroSpec::xi, "damping", dim::none, 0.707, Range::positive(), "Frame damping ratio xi (book L903)"),
                               })};
  return t;
}

// ---- magnetorquer interference in the magnetometer (issue 13)
struct MagTorquerSpec {
  std::string magnetorquer, coil;
  Eigen::Vector3d position{0, 0, 0};
};
const FieldTable<MagTorquerSpec>& mag_torquer_table() {
  static const FieldTable<MagTorquerSpec> t{
      "magnetometer_torquer",
      "A magnetorquer coil whose field the magnetometer sees: a point dipole (its moment along its axis) at `position`.",
      {
          text(&MagTorquerSpec::magnetorquer, "magnetorquer", required, "The magnetorquer (in `actuators`)"),
          text(&MagTorquerSpec::coil, "coil", required, "The coil's name (x, y, z for the default three)"),
          vec3(&MagTorquerSpec::position, "position", dim::length, required, "Coil centre minus magnetometer position, body axes (non-zero)"),
      }};
  return t;
}

// ---- magnetometer coupling matrix (issue 13): B += C m per magnetorquer, instead of `torquers`
inline constexpr Dimension kFieldPerDipole{{-2, 1, -2, -2, 0, 0}};  // T/(A m^2)
struct MagCouplingSpec {
  std::string magnetorquer;
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Zero();
};
const FieldTable<MagCouplingSpec>& mag_coupling_table() {
  static const FieldTable<MagCouplingSpec> t{
      "magnetometer_coupling",
      "A magnetorquer whose coils' dipole m (body axes, as latched) adds C m to the field the magnetometer sees (body axes).",
      {
          text(&MagCouplingSpec::magnetorquer, "magnetorquer", required, "The magnetorquer (in `actuators`)"),
          Field<MagCouplingSpec>{FieldDoc{"matrix", "3x3 matrix (a field per dipole)", "T/(A m^2)", "finite", "required",
                                          "The coupling matrix C: body field per body dipole (rows: field axes), e.g. {value: [[..],[..],[..]], unit: nT/(A m^2)}"},
                                 [](const Node& parent, MagCouplingSpec& out) {
                                   out.matrix = parent.mat3("matrix", kFieldPerDipole);
                                 }},
      }};
  return t;
}

struct MagnetometerSpec : ChainSpec {
  long long axes = 3;
  std::vector<MagTorquerSpec> torquers;  // issue 13: the interference of the spacecraft's own coils
  std::vector<MagCouplingSpec> coupling;  // issue 13: ... as coupling matrices
};
const FieldTable<MagnetometerSpec>& magnetometer_table() {
  static const FieldTable<MagnetometerSpec> t{
      "magnetometer",
      "Magnetometer (book §1.9): the environment's field (dipole or WMM) in sensor axes through the output chain (hard "
      "iron = bias, soft iron = scale_factor + misalignment). Outputs B_S (T, sensor axes), B_B (3 axes, body axes), valid.",
      with_chain<MagnetometerSpec>(dim::magnetic_field, "identity",
                                   {integer<MagnetometerSpec>(&MagnetometerSpec::axes, "axes", 3LL, Range::closed(1, 3), "Measuring axes"),
                                    section_list<MagnetometerSpec>(&MagnetometerSpec::torquers, "torquers", mag_torquer_table(),
                                                                   "Coils whose dipole field adds to the measured field (B = mu0/4pi (3 r (r.m) - m)/|r|^3 with "
                                                                   "r from the coil; at most 6; default none)"),
                                    section_list<MagnetometerSpec>(&MagnetometerSpec::coupling, "torquer_coupling", mag_coupling_table(),
                                                                   "Instead of `torquers`: magnetorquers whose coils' dipole m adds C m (C a 3x3 matrix in "
                                                                   "T/(A m^2), body axes; S2E's form; default none)")})};
  return t;
}

struct SunTwoAxisSpec : ChainSpec {
  double half_x = 10 * kPi / 180, half_y = 10 * kPi / 180;
};
const FieldTable<SunTwoAxisSpec>& sun_two_axis_table() {
  static const FieldTable<SunTwoAxisSpec> t{
      "sun_sensor_two_axis",
      "Two-axis proportional Sun sensor (book L688): alpha = atan(s_x/s_z), beta = atan(s_y/s_z) about the boresight +z of "
      "the sensor, invalid outside the field or in the Earth's shadow. Outputs angles (rad, [alpha, beta]), sun_B (the "
      "unit Sun direction they give, body axes), valid.",
      with_chain<SunTwoAxisSpec>(dim::angle, "identity: boresight on body +z",
                                 {
                                     quantity<SunTwoAxisSpec>(&SunTwoAxisSpec::half_x, "half_fov_x", dim::angle, 10 * kPi / 180, Range::positive(),
                                                              "Half field of view in alpha (book: 20 x 20 deg)"),
                                     quantity<SunTwoAxisSpec>(&SunTwoAxisSpec::half_y, "half_fov_y", dim::angle, 10 * kPi / 180, Range::positive(),
                                                              "Half field of view in beta"),
                                 })};
  return t;
}

struct SunSlitSpec : ChainSpec {
  std::string variant = "small_spacecraft";
};
const FieldTable<SunSlitSpec>& sun_slit_table() {
  static const FieldTable<SunSlitSpec> t{
      "sun_sensor_slit",
      "Binary slit presence Sun sensor (book L667-682): azimuth and elevation about the boresight +z, the zones' bits. "
      "Outputs angles (rad, [azimuth, elevation]), zones (bit i: zone i lit), sun_present, all_zones_lit, valid.",
      with_chain<SunSlitSpec>(dim::angle, "identity: boresight on body +z",
                              {choice<SunSlitSpec>(&SunSlitSpec::variant, "variant", {"small_spacecraft", "geo"}, "small_spacecraft",
                                                   "small_spacecraft: 116 x 42 deg with 4 zones (all lit in the central 2 x 2 deg); geo: 20 x 180 deg, one zone")})};
  return t;
}

// ---- sun coordinator (issue 13, S9): the gimbal Sun tracker (models/sensors/sun_coordinator.hpp)
struct SunCoordinatorSpec : ChainSpec {
  double motor_step = 1.8 * kPi / 180, gear_ratio = 1620, max_step_rate = 1000, loop_gain = 5;
  double outer_min = -90 * kPi / 180, outer_max = 90 * kPi / 180, inner_min = -60 * kPi / 180, inner_max = 60 * kPi / 180;
  double outer_initial = 0, inner_initial = 0;
  double head_half_fov = 2 * kPi / 180, head_noise = 0, track_threshold = kPi / 180 / 60, hold_time = 10;
  long long track_samples = 5;
  std::optional<double> scan_lane;
  double coarse_half_fov = 0, coarse_lsb = kPi / 180;
};
const FieldTable<SunCoordinatorSpec>& sun_coordinator_table() {
  using S = SunCoordinatorSpec;
  constexpr double d = kPi / 180;
  static const FieldTable<S> t{
      "sun_coordinator",
      "Sun coordinator (book §1.6 L644-665, the compensation method): a fine Sun head on a two-axis gimbal (outer axis x, "
      "inner axis y at zero outer angle, line of sight z at zero angles, of the gimbal base `mounting`), each axis a stepper "
      "through a gear whose step rate is loop_gain x the head's error / step (the V/f converter). Modes 0 search (a raster "
      "over the gimbal range, or with a coarse channel a slew to its Sun direction), 1 capture, 2 track, 3 hold (the Sun lost). The gimbal angles go through the output chain "
      "(lsb default 2 arcsec, book L663) and are valid only in track, lit and off the stops. Outputs angles (rad, [outer, "
      "inner]), sun_B (unit Sun direction from the measured angles, body axes: usable as a Sun sensor's sun_B), mode, "
      "gimbal (the step positions, rad), head_error (rad, [alpha, beta]), tracking_error (rad, from the truth: the measured "
      "direction's error while valid, else the line of sight's angle from the Sun), valid.",
      with_chain<S>(dim::angle, "identity: gimbal base = body axes",
                    {
                        quantity<S>(&S::motor_step, "motor_step", dim::angle, 1.8 * d, Range::positive(), "Stepper motor step angle (both axes)"),
                        quantity<S>(&S::gear_ratio, "gear_ratio", dim::none, 1620, Range::at_least(1), "Gear ratio: gimbal step = motor_step / gear_ratio (default 4 arcsec)"),
                        quantity<S>(&S::max_step_rate, "max_step_rate", dim::rate, 1000, Range::positive(), "Stepper's largest step rate (Hz); also the search's rate"),
                        quantity<S>(&S::loop_gain, "loop_gain", dim::rate, 5, Range::positive(),
                                    "Servo gain K (1/s): step rate = K e / step; steady lag = body rate / K; K period < 2 (stability)"),
                        quantity<S>(&S::outer_min, "outer_min", dim::angle, -90 * d, Range::closed(-kPi, kPi), "Outer gimbal's lower stop"),
                        quantity<S>(&S::outer_max, "outer_max", dim::angle, 90 * d, Range::closed(-kPi, kPi), "Outer gimbal's upper stop"),
                        quantity<S>(&S::inner_min, "inner_min", dim::angle, -60 * d, Range::closed(-kPi / 2, kPi / 2), "Inner gimbal's lower stop"),
                        quantity<S>(&S::inner_max, "inner_max", dim::angle, 60 * d, Range::closed(-kPi / 2, kPi / 2), "Inner gimbal's upper stop"),
                        quantity<S>(&S::outer_initial, "outer_initial", dim::angle, 0, Range{}, "Outer angle at switch-on"),
                        quantity<S>(&S::inner_initial, "inner_initial", dim::angle, 0, Range{}, "Inner angle at switch-on"),
                        quantity<S>(&S::head_half_fov, "head_half_fov", dim::angle, 2 * d, Range::positive(), "Fine head's half field (square)"),
                        quantity<S>(&S::head_noise, "head_noise", dim::angle, 0, Range::non_negative(), "Fine head's white noise per axis, 1 sigma"),
                        quantity<S>(&S::track_threshold, "track_threshold", dim::angle, d / 60, Range::positive(),
                                    "Capture ends in track when the head's error stays below this (book L665: 1 arcmin)"),
                        integer<S>(&S::track_samples, "track_samples", 5LL, Range::closed(1, 1000), "... for this many samples in a row"),
                        quantity<S>(&S::hold_time, "hold_time", dim::time, 10, Range::non_negative(), "After a loss the gimbal holds this long, then searches"),
                        optional_quantity<S>(&S::scan_lane, "scan_lane", dim::angle, Range::positive(),
                                             "Inner spacing of the search raster's lanes, <= 2 head_half_fov (default 1.8 head_half_fov)"),
                        quantity<S>(&S::coarse_half_fov, "coarse_half_fov", dim::angle, 0, Range::closed(0, kPi),
                                    "Coarse channel's cone about the base's z (0: none): with the Sun in it the search slews to its direction"),
                        quantity<S>(&S::coarse_lsb, "coarse_lsb", dim::angle, d, Range::positive(), "Coarse channel's angle resolution, < head_half_fov"),
                    })};
  return t;
}

struct StarTrackerSpec : ChainSpec {
  double max_rate = 0.5 * kPi / 180, sun_excl = 30 * kPi / 180, earth_excl = 20 * kPi / 180, moon_excl = 10 * kPi / 180;
};
const FieldTable<StarTrackerSpec>& star_tracker_table() {
  static const FieldTable<StarTrackerSpec> t{
      "star_tracker",
      "Star tracker camera (book §1.7): the attitude with error angles about the camera's x, y, z (bias, noise, ... per "
      "axis; the roll about the boresight z is usually 10x worse), invalid above max_rate or with the Sun or the Earth's "
      "limb near the boresight. Outputs q_BI (measured attitude, scalar first; the last valid one while invalid), valid.",
      with_chain<StarTrackerSpec>(dim::angle, "identity: boresight on body +z",
                                  {
                                      quantity<StarTrackerSpec>(&StarTrackerSpec::max_rate, "max_rate", dim::angular_rate, 0.5 * kPi / 180, Range::positive(),
                                                                "Invalid above this |w_B| (book L729: 0.15-0.5 deg/s)"),
                                      quantity<StarTrackerSpec>(&StarTrackerSpec::sun_excl, "sun_exclusion", dim::angle, 30 * kPi / 180,
                                                                Range::non_negative(), "Sun exclusion angle from the boresight"),
                                      quantity<StarTrackerSpec>(&StarTrackerSpec::earth_excl, "earth_exclusion", dim::angle, 20 * kPi / 180,
                                                                Range::non_negative(), "Earth exclusion angle from the limb"),
                                      quantity<StarTrackerSpec>(&StarTrackerSpec::moon_excl, "moon_exclusion", dim::angle, 10 * kPi / 180,
                                                                Range::non_negative(), "Moon exclusion angle (about the Moon's centre, seen from the spacecraft; the Moon from ERFA's eraMoon98)"),
                                  })};
  return t;
}

struct HorizonSpec : ChainSpec {
  long long chords = 4, min_chords = 3;
  std::optional<double> h_min, h_max;
  double margin = 1 * kPi / 180, accuracy = 0.05 * kPi / 180;
  std::string estimator = "auto";
  bool exclude_saturated = false;
};
const FieldTable<HorizonSpec>& horizon_table() {
  static const FieldTable<HorizonSpec> t{
      "horizon_sensor",
      "Chord (secant) IR horizon sensor (book §1.5): n chords from the Earth's disc at the current altitude, Sun-glint "
      "masking, the least-squares or closed-form estimator; roll and pitch through the output chain. Outputs roll_pitch "
      "(rad), nadir_B (unit nadir from them, body axes), earth_present, sun_present, chords_used, earth_radius (the "
      "estimated angular radius, rad), valid.",
      with_chain<HorizonSpec>(
          dim::angle, "boresight on body -y (the book's nadir at zero attitude), sensor x on body x",
          {
              integer<HorizonSpec>(&HorizonSpec::chords, "chords", 4LL, Range::closed(3, 8), "Number of chords n (book: 4, 6, 8)"),
              optional_quantity<HorizonSpec>(&HorizonSpec::h_min, "min_altitude", dim::length, Range::positive(),
                                             "Lowest design altitude (sets the scan radius; default 0.8 x the initial altitude)"),
              optional_quantity<HorizonSpec>(&HorizonSpec::h_max, "max_altitude", dim::length, Range::positive(),
                                             "Highest design altitude (sets the window; default 1.2 x the initial altitude)"),
              quantity<HorizonSpec>(&HorizonSpec::margin, "margin", dim::angle, 1 * kPi / 180, Range::positive(), "Linear-zone margin each way"),
              quantity<HorizonSpec>(&HorizonSpec::accuracy, "accuracy", dim::angle, 0.05 * kPi / 180, Range::non_negative(),
                                    "1-sigma roll/pitch accuracy from chord noise (book L568: 2.5-4 arcmin)"),
              choice<HorizonSpec>(&HorizonSpec::estimator, "estimator", {"auto", "least_squares"}, "auto",
                                  "auto: the closed form with every chord of a symmetric pattern, else least squares"),
              boolean<HorizonSpec>(&HorizonSpec::exclude_saturated, "exclude_saturated", false, "Drop saturated chords"),
              integer<HorizonSpec>(&HorizonSpec::min_chords, "min_chords", 3LL, Range::closed(3, 8), "Fewest chords for a valid estimate"),
          }),
      [](const Node& node, HorizonSpec& s) {
        if (s.h_min && s.h_max && !(*s.h_min < *s.h_max)) node.child("max_altitude").fail("max_altitude > min_altitude");
      }};
  return t;
}

struct TachometerSpec : ChainSpec {
  std::string wheel;
  long long slots = 240;
  bool quadrature = true;
};
const FieldTable<TachometerSpec>& tachometer_table() {
  static const FieldTable<TachometerSpec> t{
      "wheel_tachometer",
      "Wheel tachometer (book §4.2): an optical encoder of `slots` holes (quadrature: 4 counts a slot), the speed from "
      "the count difference over a period. Outputs speed (rad/s, relative to the body), valid (not at the first sample).",
      with_chain<TachometerSpec>(dim::angular_rate, "identity (unused)",
                                 {
                                     text<TachometerSpec>(&TachometerSpec::wheel, "wheel", required, "The reaction wheel it reads"),
                                     integer<TachometerSpec>(&TachometerSpec::slots, "slots", 240LL, Range::closed(1, 1000000), "Holes in the screen"),
                                     boolean<TachometerSpec>(&TachometerSpec::quadrature, "quadrature", true, "Two optical pairs at 90 deg (signed, 4 counts a slot)"),
                                 })};
  return t;
}

struct SlewSpec {
  Eigen::Vector3d axis{0, 0, 1};
  double angle = 0, start = 0;
  std::string profile = "limits";
  std::optional<double> max_rate, max_accel, duration, accel_time;
};
const FieldTable<SlewSpec>& slew_table() {
  static const FieldTable<SlewSpec> t{
      "slew",
      "A rest-to-rest slew of the commanded frame about a fixed axis with the book's profile (§4.7): acceleration to "
      "the coast rate, coast, braking. Given by its limits (max_rate, max_acceleration; a triangle when the angle is "
      "short), or planned from its duration t_n as one of the book's profiles (control/slew_design).",
      {
          vec3(&SlewSpec::axis, "axis", dim::none, required, "Slew axis in the target frame"),
          quantity(&SlewSpec::angle, "angle", dim::angle, required, Range{}, "Slew angle phi_n"),
          quantity(&SlewSpec::start, "start", dim::time, 0.0, Range::non_negative(), "Start time"),
          choice(&SlewSpec::profile, "profile", {"limits", "trapezoid", "bang_bang", "minimum_peak_power"}, "limits",
                 "limits: from max_rate and max_acceleration; trapezoid (spin-up time accel_time), bang_bang (t1 = t_n/2) or "
                 "minimum_peak_power (t1 = t_n/3, book §4.7): planned from duration"),
          optional_quantity(&SlewSpec::max_rate, "max_rate", dim::angular_rate, Range::positive(), "Coast rate omega_n (profile: limits)"),
          optional_quantity(&SlewSpec::max_accel, "max_acceleration", dim::angular_acceleration, Range::positive(),
                            "Acceleration epsilon (profile: limits)"),
          optional_quantity(&SlewSpec::duration, "duration", dim::time, Range::positive(), "Slew time t_n (the planned profiles)"),
          optional_quantity(&SlewSpec::accel_time, "accel_time", dim::time, Range::positive(),
                            "Spin-up time t1 of the trapezoid, at most duration/2"),
      },
      [](const Node& node, SlewSpec& s) {
        if (!(s.axis.norm() > 0)) node.child("axis").fail("a non-zero vector");
        s.axis.normalize();
        const bool limits = s.profile == "limits";
        const std::tuple<const char*, bool, bool> keys[] = {{"max_rate", s.max_rate.has_value(), limits},
                                                            {"max_acceleration", s.max_accel.has_value(), limits},
                                                            {"duration", s.duration.has_value(), !limits},
                                                            {"accel_time", s.accel_time.has_value(), s.profile == "trapezoid"}};
        for (const auto& [key, given, wanted] : keys)  // a key of the other form first: the likelier slip
          if (given && !wanted) node.child(key).fail(std::string("no ") + key + " with profile: " + s.profile);
        for (const auto& [key, given, wanted] : keys)
          if (!given && wanted) node.fail(std::string("a key ") + key + " (profile: " + s.profile + ")", "none");
        if (!limits && s.angle == 0.0) node.child("angle").fail("a non-zero angle for a planned profile");
        if (s.accel_time && !(*s.accel_time <= 0.5 * *s.duration)) node.child("accel_time").fail("at most duration/2");
      }};
  return t;
}

/// The profile a slew section describes: its limits, or the book's profile planned from t_n.
control::SlewProfile slew_profile_of(const SlewSpec& s) {
  if (s.profile == "limits") return {s.angle, *s.max_rate, *s.max_accel};
  return control::plan_slew(*control::slew_kind_from_name(s.profile), s.angle, *s.duration, s.accel_time.value_or(0.0)).profile();
}

/// A PD's gains come one way or the other: natural_frequency + damping, or the two gains
/// (named a and b); anything else is refused on the module's node.
void check_gain_form(const Node& node, bool has_nu, bool has_xi, bool has_a, bool has_b, const std::string& a, const std::string& b) {
  const bool by_freq = has_nu || has_xi, by_gain = has_a || has_b;
  if (by_freq == by_gain) node.fail("gains as natural_frequency + damping, or as " + a + " + " + b, by_freq ? "both" : "neither");
  if (by_freq && !(has_nu && has_xi)) node.fail("both natural_frequency and damping");
  if (by_gain && !(has_a && has_b)) node.fail("both " + a + " and " + b);
}

struct AttitudePdSpec {
  std::string name, reference = "orbital_book_a";
  std::optional<double> period, nu, xi;
  std::optional<Eigen::Vector3d> kp, kd;
  Eigen::Vector3d target{0, 0, 0};
  bool gyro = false;
  std::optional<SlewSpec> slew;
  InputSpec attitude, rate, position, velocity, wheel_momentum;
  InputSpec offset, offset_rate;  // issue 16: an attitude offset from the bus (gravity_unloading)
};
const FieldTable<AttitudePdSpec>& attitude_pd_table() {
  static const FieldTable<AttitudePdSpec> t{
      "attitude_pd",
      "Three-axis quaternion-error PD, M = -Kp e - Kd (w - w_c) [+ w x h]: attitude hold about the orbital frame or an "
      "inertial attitude, optionally with a slew. Outputs torque_B, error_B (2 q_vec of the error, rad), rate_error_B.",
      table_rows<AttitudePdSpec>({
          component_name<AttitudePdSpec>(),
          module_period<AttitudePdSpec>(),
          choice(&AttitudePdSpec::reference, "reference", {"inertial", "orbital_book_a"}, "orbital_book_a",
                 "Frame of the target: inertial, or the book's orbital frame F_orb-A (needs position and velocity)"),
          vec3(&AttitudePdSpec::target, "target_angles", dim::angle, Eigen::Vector3d::Zero(), "Target relative to the reference, 1-2-3 angles"),
          optional_quantity(&AttitudePdSpec::nu, "natural_frequency", dim::rate, Range::positive(),
                            "nu: Kp = J_ii nu^2, Kd = 2 xi nu J_ii per axis (book §4.5.1 per axis)"),
          optional_quantity(&AttitudePdSpec::xi, "damping", dim::none, Range::positive(), "xi (with natural_frequency)"),
          optional_vec3(&AttitudePdSpec::kp, "kp", dim::torque, "Proportional gains per body axis [N m/rad] (instead of natural_frequency)"),
          optional_vec3(&AttitudePdSpec::kd, "kd", dim::torque * dim::time, "Derivative gains per body axis [N m s/rad]"),
          boolean(&AttitudePdSpec::gyro, "gyroscopic_compensation", false, "Add w x h_wheels (needs wheel_momentum)"),
          optional_section(&AttitudePdSpec::slew, "slew", slew_table(), "A rest-to-rest slew"),
          input(&AttitudePdSpec::attitude, "attitude", "q_BI, e.g. truth.q_BI", "Measured attitude"),
          input(&AttitudePdSpec::rate, "rate", "rad/s, body axes, e.g. truth.w_B", "Measured body rate"),
          orbital_reference_inputs<AttitudePdSpec>(),
          input(&AttitudePdSpec::wheel_momentum, "wheel_momentum", "N m s, body axes", "Wheel momentum (gyroscopic compensation)"),
          input(&AttitudePdSpec::offset, "offset", "rad, target axes, e.g. gg.offset",
                "Rotation vector of the commanded frame relative to the target (after the slew; issue 16)"),
          input(&AttitudePdSpec::offset_rate, "offset_rate", "rad/s, target axes, e.g. gg.offset_rate",
                "Its rate about the rotation vector's axis (with offset)"),
      }),
      [](const Node& node, AttitudePdSpec& s) {
        check_gain_form(node, s.nu.has_value(), s.xi.has_value(), s.kp.has_value(), s.kd.has_value(), "kp", "kd");
      }};
  return t;
}

struct AxisPdSpec {
  std::string name, reference = "inertial", axis = "x";
  std::optional<double> period, k1, k2, nu, xi;
  double commanded = 0, step_time = 0;
  InputSpec attitude, rate, position, velocity;
};
const FieldTable<AxisPdSpec>& axis_pd_table() {
  static const FieldTable<AxisPdSpec> t{
      "axis_pd",
      "The book's single-axis PD (§4.5.1): M = -k1 (phi - phi_n) - k2 phi' about one body axis. Outputs torque (N m), "
      "torque_B, angle.",
      table_rows<AxisPdSpec>({
          component_name<AxisPdSpec>(),
          module_period<AxisPdSpec>(),
          single_axis_channel<AxisPdSpec>(),
          optional_quantity(&AxisPdSpec::k1, "k1", dim::torque, Range::positive(), "Angle gain k1 k_M [N m/rad]"),
          optional_quantity(&AxisPdSpec::k2, "k2", dim::torque * dim::time, Range::non_negative(), "Rate gain k2 k_M [N m s/rad]"),
          optional_quantity(&AxisPdSpec::nu, "natural_frequency", dim::rate, Range::positive(), "nu: k1 = I nu^2, k2 = 2 xi I nu (A2)"),
          optional_quantity(&AxisPdSpec::xi, "damping", dim::none, Range::positive(), "xi (with natural_frequency)"),
          quantity(&AxisPdSpec::commanded, "commanded_angle", dim::angle, 0.0, Range{}, "phi_n, applied from step_time"),
          quantity(&AxisPdSpec::step_time, "step_time", dim::time, 0.0, Range::non_negative(), "When phi_n is commanded"),
          single_axis_measurements<AxisPdSpec>(),
          orbital_reference_inputs<AxisPdSpec>(),
      }),
      [](const Node& node, AxisPdSpec& s) {
        check_gain_form(node, s.nu.has_value(), s.xi.has_value(), s.k1.has_value(), s.k2.has_value(), "k1", "k2");
      }};
  return t;
}

struct TachoSpec {
  std::string name, reference = "inertial", axis = "x", wheel;
  std::optional<double> period, k, T, R, v;
  InputSpec attitude, wheel_speed, position, velocity;
  InputSpec hold;  // ---- hand-over inputs (review)
  std::string hold_mode = "freeze";  // ---- bumpless hand-back (review)
};
const FieldTable<TachoSpec>& tacho_table() {
  static const FieldTable<TachoSpec> t{
      "tachometric",
      "The book's tachometric loop (§4.5.3): M = -k (phi + (1/T) int phi dt - R Omega), the wheel speed standing in for "
      "the rate gyro. Gains k, T, R, or the triple-root tuning k = 3 v^2 I, T = 3/v, R = I_M/(I v). Outputs torque, "
      "torque_B (the torque on its axis, 3 values, body axes), angle, integral.",
      table_rows<TachoSpec>({
          component_name<TachoSpec>(),
          module_period<TachoSpec>(),
          single_axis_channel<TachoSpec>(),
          text(&TachoSpec::wheel, "wheel", required, "The wheel of this channel (its inertia I_M for the tuning)"),
          optional_quantity(&TachoSpec::k, "k", dim::torque, Range::positive(), "Gain k [N m/rad]"),
          optional_quantity(&TachoSpec::T, "T", dim::time, Range::positive(), "Integrator time constant T"),
          optional_quantity(&TachoSpec::R, "R", dim::time, Range::non_negative(), "Tachometer coefficient R [s]"),
          optional_quantity(&TachoSpec::v, "triple_root", dim::rate, Range::positive(), "v: place the three poles at -v"),
          input(&TachoSpec::attitude, "attitude", "q_BI", "Measured attitude"),
          input(&TachoSpec::wheel_speed, "wheel_speed", "rad/s, e.g. truth.wheel_speed[0]", "Measured wheel speed"),
          orbital_reference_inputs<TachoSpec>(),
          // ---- hand-over inputs (review)
          input(&TachoSpec::hold, "hold", "1 value in 1, e.g. a jet_unloading's state[0]",
                "Optional: while |hold| > 0.5 (read at the tick) the integral is frozen (conditional integration, anti-windup "
                "while an axis_select ignores this loop's torque_B; docs/unloading.md)"),
          // ---- bumpless hand-back (review)
          choice(&TachoSpec::hold_mode, "hold_mode", {"freeze", "bumpless"}, "freeze",
                 "With `hold`: freeze keeps the integral S while held; bumpless keeps S/T - R Omega (S = S_held + T R (Omega - "
                 "Omega_at_hold)), so the wheel speed an unloading moved does not step the torque at the hand-back "
                 "(docs/unloading.md, \"Bumpless hand-back\")"),
      }),
      [](const Node& node, TachoSpec& s) {
        const bool by_gain = s.k || s.T || s.R;
        if (by_gain == s.v.has_value()) node.fail("gains k, T, R or triple_root", by_gain ? "both" : "neither");
        if (by_gain && !(s.k && s.T && s.R)) node.fail("all of k, T and R");
        // ---- bumpless hand-back (review): the mode says how `hold` holds, so it needs one
        if (node.find("hold_mode") && s.hold.signal.empty())
          node.child("hold_mode").fail("a `hold` input with hold_mode (it says how the hold holds the integral)", "no `hold`");
      }};
  return t;
}

struct NullMotionSpec {
  double gain = 0;
  std::vector<double> target_speeds;
};
const FieldTable<NullMotionSpec>& null_motion_table() {
  static const FieldTable<NullMotionSpec> t{
      "null_motion",
      "Null motion: wheel torques in the null space of A (no torque on the body) that drive the speeds toward targets, "
      "e.g. a bias away from zero speed where dry friction bites. Needs wheel_speeds.",
      {
          quantity(&NullMotionSpec::gain, "gain", dim::rate, 0.0, Range::non_negative(), "Speed-error gain k (0: off)"),
          quantity_list(&NullMotionSpec::target_speeds, "target_speeds", dim::angular_rate, Range{}, "One target speed per listed wheel"),
      }};
  return t;
}

struct DistSpec {
  std::string name;
  std::optional<double> period;
  std::vector<std::string> wheels;
  InputSpec torque, wheel_speeds, feed_forward;
  bool momentum_limits = false;
  NullMotionSpec null_motion;
};
const FieldTable<DistSpec>& dist_table() {
  static const FieldTable<DistSpec> t{
      "wheel_distribution",
      "Minimum-norm distribution of a body torque over wheels, m = A^T (A A^T)^-1 M (book §4.6.1, the digest's corrected "
      "(4.8)); scaled down as a whole when a wheel would exceed its max_torque (or, with momentum_limits, its speed "
      "limit); a failed wheel is left out and the rest re-solve. Output wheel_torque (one per listed wheel).",
      {
          component_name<DistSpec>(),
          module_period<DistSpec>(),
          name_list(&DistSpec::wheels, "wheels", "The wheels, in the order of the output"),
          input(&DistSpec::torque, "torque", "N m, body axes", "Commanded body torque"),
          input(&DistSpec::feed_forward, "feed_forward", "N m, body axes", "Added to `torque` (a jet_unloading's wheel_torque_B)"),
          input(&DistSpec::wheel_speeds, "wheel_speeds", "rad/s, every wheel of the model",
                "The wheel speeds (truth.wheel_speed): momentum limits, null motion and the output envelope_margin [N m s]"),
          boolean(&DistSpec::momentum_limits, "momentum_limits", false,
                  "Scale the torques down (direction kept) so that no wheel passes its speed limit within one period"),
          section(&DistSpec::null_motion, "null_motion", null_motion_table(), "Null motion toward target speeds"),
      }};
  return t;
}

struct ProfileSpec {
  std::string name, unit = "N m";
  std::optional<double> period, final;
  double initial = 0, step_time = 0;
  std::vector<double> step_times, step_values;
};
const FieldTable<ProfileSpec>& profile_table() {
  static const FieldTable<ProfileSpec> t{
      "command_profile",
      "A test signal: `initial` until step_time, then `final` (e.g. a wheel's torque or speed command). Output value.",
      {
          component_name<ProfileSpec>(),
          module_period<ProfileSpec>(),
          choice(&ProfileSpec::unit, "unit", {"N m", "rad/s", "1", "s", "A m^2"}, "N m",
                 "Unit of the signal: a torque, a wheel speed, a number (a thruster's level command), seconds (an on-time) or a "
                 "coil's dipole (a per_coil magnetorquer command); values in SI"),
          quantity(&ProfileSpec::initial, "initial", dim::none, 0.0, Range{}, "Value before step_time (SI)"),
          optional_quantity(&ProfileSpec::final, "final", dim::none, Range{}, "Value from step_time (SI; default: initial)"),
          quantity(&ProfileSpec::step_time, "step_time", dim::time, 0.0, Range::non_negative(), "Time of the step"),
          quantity_list(&ProfileSpec::step_times, "step_times", dim::time, Range::non_negative(),
                        "Further steps after step_time, in increasing time (e.g. a bang-coast-bang firing schedule)"),
          quantity_list(&ProfileSpec::step_values, "step_values", dim::none, Range{}, "The value from each of step_times on (SI)"),
      }};
  return t;
}

struct RelaySpec {
  std::string name, reference = "inertial", axis = "x";
  double k1 = 1, k2 = 0, sigma_on = 0, sigma_off = 0, delay = 0, min_on = 0, torque = 0;
  InputSpec enable;  // ---- axis hand-over (issue 16, F18)
};
const FieldTable<RelaySpec>& relay_table() {
  static const FieldTable<RelaySpec> t{
      "relay",
      "The three-position relay of book A1 (§3.2, §4.4) in continuous time: sigma = k1 phi + k2 phi' from the true angle "
      "and rate of one axis; on at |sigma| = sigma_on, off at |sigma| = sigma_off (hysteresis), the output following "
      "after `delay`, pulses at least `min_on` long. Every switching is a located event. Outputs torque (-M0, 0, +M0) and state.",
      table_rows<RelaySpec>({
          component_name<RelaySpec>(),
          single_axis_channel<RelaySpec>(),
          quantity(&RelaySpec::k1, "k1", dim::none, 1.0, Range::positive(), "Angle gain (sigma per rad)"),
          quantity(&RelaySpec::k2, "k2", dim::time, 0.0, Range::non_negative(), "Rate gain (sigma per rad/s)"),
          quantity(&RelaySpec::sigma_on, "sigma_on", dim::none, required, Range::positive(), "Switch-on threshold sigma2 (dead zone)"),
          quantity(&RelaySpec::sigma_off, "sigma_off", dim::none, required, Range::positive(), "Switch-off threshold sigma1 <= sigma2"),
          quantity(&RelaySpec::delay, "delay", dim::time, 0.0, Range::non_negative(), "Switching delay h"),
          quantity(&RelaySpec::min_on, "min_on", dim::time, 0.0, Range::non_negative(), "Minimum pulse Delta t"),
          quantity(&RelaySpec::torque, "torque", dim::torque, required, Range::positive(), "Output level M0"),
          // ---- axis hand-over (issue 16, F18)
          input(&RelaySpec::enable, "enable", "1 value in 1, e.g. a jet_unloading's state[0]",
                "Optional: the relay works while |enable| > 0.5 (held from the tick) and is switched off, and idle, otherwise "
                "(closed-loop jet unloading hands it the axis; docs/unloading.md)"),
      }),
      [](const Node& node, RelaySpec& r) {
        if (r.sigma_off > r.sigma_on) node.child("sigma_off").fail("sigma_off <= sigma_on", format_number(r.sigma_off));
      }};
  return t;
}

struct MekfSpec {
  std::string name, gyro, star_tracker;
  std::optional<double> period, rate_random_walk;
  double sigma_attitude = 0.01, sigma_bias = 1e-4;
  InputSpec rate, measurement, measurement_valid;
  // ---- vector measurements (issue 13)
  std::string sun_sensor, magnetometer;
  InputSpec position;
};
const FieldTable<MekfSpec>& mekf_table() {
  static const FieldTable<MekfSpec> t{
      "mekf",
      "The multiplicative extended Kalman filter with gyro-bias estimation (issue 13; docs/estimation.md): propagated with "
      "the gyro's rate, updated with each new valid star-tracker attitude and each new valid Sun direction and field "
      "direction of the named sun_sensor_two_axis and magnetometer (against onboard reference models at the wired orbit "
      "position); without a star tracker it starts from TRIAD on the Sun and the field. Its noise model is taken from the named sensors. "
      "Outputs q_BI, w_B (bias removed), bias_B, sigma_attitude_B, sigma_bias_B (1 sigma), nis, valid. Wire a controller's "
      "attitude and rate to mekf.q_BI and mekf.w_B to close the loop on the estimate.",
      {
          component_name<MekfSpec>(),
          module_period<MekfSpec>(),
          text(&MekfSpec::gyro, "gyro", required, "The rate_gyro it reads (3 axes): its white noise sets the angle random walk"),
          text(&MekfSpec::star_tracker, "star_tracker", "", "The star_tracker it reads: its mounting and per-axis noise set R (optional when sun_sensor and magnetometer are named)"),
          text(&MekfSpec::sun_sensor, "sun_sensor", "", "A sun_sensor_two_axis or sun_coordinator whose Sun direction it uses (its angle noise sets R)"),
          text(&MekfSpec::magnetometer, "magnetometer", "", "A 3-axis magnetometer whose field direction it uses (its noise / |B| sets R)"),
          input(&MekfSpec::position, "position", "m in I", "The orbit position of the onboard Sun and field models (required with sun_sensor or magnetometer; e.g. truth.r_I)"),
          optional_quantity(&MekfSpec::rate_random_walk, "rate_random_walk", dim::none, Range::positive(),
                            "sigma_u [rad/s/sqrt(s)] of the bias model (default: the gyro's random_walk, else 1e-10)"),
          quantity(&MekfSpec::sigma_attitude, "initial_sigma_attitude", dim::angle, 0.01, Range::positive(), "Initial attitude sigma per axis"),
          quantity(&MekfSpec::sigma_bias, "initial_sigma_bias", dim::angular_rate, 1e-4, Range::positive(), "Initial bias sigma per axis"),
          input(&MekfSpec::rate, "rate", "rad/s in B", "The gyro rate (default: <gyro>.rate_B)"),
          input(&MekfSpec::measurement, "measurement", "an attitude q_BI", "The attitude measurement (default: <star_tracker>.q_BI)"),
          input(&MekfSpec::measurement_valid, "measurement_valid", "a signal in 1", "Its validity (default: <star_tracker>.valid)"),
      }};
  return t;
}

struct AllocSpec {
  std::string name, rule = "drop";
  std::optional<double> period, max_on_time;
  std::vector<std::string> thrusters;
  bool force_free = true, carry = true;
  InputSpec torque;
};
const FieldTable<AllocSpec>& alloc_table() {
  static const FieldTable<AllocSpec> t{
      "thruster_allocation",
      "A body torque allocated over thrusters (issue 14; control/thruster_allocation.hpp): non-negative bounded thrusts "
      "at minimum fuel on the thrusters' nominal geometry (force_free: with zero net force, pure couples), then "
      "pulse-width modulation over the period with the thrusters' minimum on-time. Outputs on_time (s, one per listed "
      "thruster: wire each thruster's command to <name>.on_time[i] with command_kind: on_time), thrust, "
      "achieved_torque_B, error.",
      {
          component_name<AllocSpec>(),
          optional_quantity(&AllocSpec::period, "period", dim::time, Range::positive(), "Period T of the modulation (a multiple of clock.base_period)"),
          name_list(&AllocSpec::thrusters, "thrusters", "The thrusters, in the order of the outputs"),
          input(&AllocSpec::torque, "torque", "N m in B", "The commanded torque (e.g. pd.torque_B)"),
          boolean(&AllocSpec::force_free, "force_free", true, "Also ask for zero net force (pure couples: the orbit is left alone)"),
          choice(&AllocSpec::rule, "min_impulse_rule", {"drop", "round_up"}, "drop",
                 "An on-time below the minimum: dropped, or rounded up to it"),
          boolean(&AllocSpec::carry, "carry", true, "Carry what the minimum-impulse rule removed or added to the next period"),
          optional_quantity(&AllocSpec::max_on_time, "max_on_time", dim::time, Range::positive(), "Longest on-time in a period (default: the period)"),
      }};
  return t;
}

// ---- magnetic flight software (issue 16) --------------------------------------------------------------

struct BdotSpec {
  std::string name, derivative = "difference";
  std::optional<double> period, gain;
  std::optional<Eigen::Vector3d> max_dipole;
  InputSpec field, rate;
};
const FieldTable<BdotSpec>& bdot_table() {
  static const FieldTable<BdotSpec> t{
      "bdot",
      "B-dot detumbling: P = -(k/|B|^2) dB/dt, dB/dt by differencing successive field samples at the module's period "
      "(wire a magnetometer of the same period), or -w x B from a rate input. Default gain k = 2 omega_orb (1 + sin i) J_min "
      "(Avanzini & Giulietti 2012; control/magnetic_unloading.hpp), the orbit's inclination standing for the geomagnetic one. "
      "Outputs dipole_B (A m^2), field_rate_B (T/s).",
      {
          component_name<BdotSpec>(),
          module_period<BdotSpec>(),
          optional_quantity(&BdotSpec::gain, "gain", dim::angular_momentum, Range::positive(), "k [N m s] (default: the formula above)"),
          choice(&BdotSpec::derivative, "derivative", {"difference", "rate"}, "difference",
                 "difference: (B_n - B_n-1)/T; rate: -w x B (needs `rate`)"),
          dipole_command_limit<BdotSpec>(),
          input(&BdotSpec::field, "field", "T, body axes, e.g. mag.B_B or truth.B_B", "Measured field"),
          input(&BdotSpec::rate, "rate", "rad/s, body axes", "Measured body rate (derivative: rate)"),
      }};
  return t;
}

struct JetUnloadSpec {
  std::string name, scheme = "open_loop", trigger = "wheel_momentum";
  std::optional<double> period;
  Eigen::Vector3d on_level{0, 0, 0}, off_level{0, 0, 0}, jet_torque{0, 0, 0}, brake_torque{0, 0, 0};
  double feedforward_gain = -1.0;
  InputSpec momentum, rate;
};
const FieldTable<JetUnloadSpec>& jet_unloading_table() {
  static const FieldTable<JetUnloadSpec> t{
      "jet_unloading",
      "Momentum unloading by jets (book §6.1, Figs. 6.2-6.4; control/jet_unloading.hpp): per body axis, when |k_i| > H_p "
      "the jets of axis i fire against the sign of k_i (latched) until |k_i| <= H_0. open_loop: the wheels keep the "
      "attitude and their momentum decays; closed_loop: the wheel is braked (wheel_torque_B) while the jets hold the axis; "
      "feed_forward: the wheel gets k_M times the jets' torque (wheel_torque_B; k_M = -1 cancels it). k: the wheels' H "
      "(trigger wheel_momentum) or k_c = J w + H (total_momentum, needs `rate`; for missions with slews, §2.4). Outputs "
      "state (3 values: the jets' torque sign per axis, for level thrusters, e.g. a thruster_set's command_x: "
      "unload.state[0]), jet_torque_B, wheel_torque_B (for a wheel_distribution's feed_forward), active.",
      {
          component_name<JetUnloadSpec>(),
          module_period<JetUnloadSpec>(),
          choice(&JetUnloadSpec::scheme, "scheme", {"open_loop", "closed_loop", "feed_forward"}, "open_loop", "The scheme of §2.1-2.3"),
          choice(&JetUnloadSpec::trigger, "trigger", {"wheel_momentum", "total_momentum"}, "wheel_momentum", "The trigger signal of §2.4"),
          vec3(&JetUnloadSpec::on_level, "on_level", dim::angular_momentum, required, "H_p per body axis"),
          vec3(&JetUnloadSpec::off_level, "off_level", dim::angular_momentum, required, "H_0 per body axis, < H_p"),
          vec3(&JetUnloadSpec::jet_torque, "jet_torque", dim::torque, required, "M_p per axis: the jets' unloading torque (> M_b)"),
          vec3(&JetUnloadSpec::brake_torque, "brake_torque", dim::torque, Eigen::Vector3d::Zero(), "closed_loop: the wheel braking torque per axis"),
          quantity(&JetUnloadSpec::feedforward_gain, "feedforward_gain", dim::none, -1.0, Range::closed(-10.0, 10.0),
                   "feed_forward: k_M (-1: the wheel's torque cancels the jets')"),
          wheel_momentum_input<JetUnloadSpec>(),
          input(&JetUnloadSpec::rate, "rate", "rad/s, body axes", "Body rate (trigger total_momentum)"),
      }};
  return t;
}

struct MagUnloadSpec {
  std::string name;
  std::optional<double> period, gain, constant_gain, on_level, off_level;
  std::optional<Eigen::Vector3d> max_dipole;
  InputSpec momentum, field, rate;
};
const FieldTable<MagUnloadSpec>& magnetic_unloading_table() {
  static const FieldTable<MagUnloadSpec> t{
      "magnetic_unloading",
      "Magnetic unloading by the cross-product law (book (6.3)-(6.5)): P = c (k x B)/B^2 so that M = P x B = -c k_perp (the "
      "part of k across B decays at the rate c), or (6.6) P = c1 (k x B). k is the wheels' momentum (truth.h_wheels_B), "
      "plus J w with a rate input (k_c = J w + H). Optional hysteresis on |k|. Outputs dipole_B, torque_B (the torque P x B "
      "expected in the measured field), active.",
      table_rows<MagUnloadSpec>({
          component_name<MagUnloadSpec>(),
          module_period<MagUnloadSpec>(),
          cross_product_gains<MagUnloadSpec>(),
          optional_quantity(&MagUnloadSpec::on_level, "on_level", dim::angular_momentum, Range::positive(),
                            "Hysteresis: unloading starts when |k| exceeds H_p (with off_level)"),
          optional_quantity(&MagUnloadSpec::off_level, "off_level", dim::angular_momentum, Range::non_negative(),
                            "Hysteresis: unloading stops when |k| falls below H_0 < H_p"),
          dipole_command_limit<MagUnloadSpec>(),
          wheel_momentum_input<MagUnloadSpec>(),
          input(&MagUnloadSpec::field, "field", "T, body axes", "Measured field"),
          input(&MagUnloadSpec::rate, "rate", "rad/s, body axes", "Body rate: unload k_c = J w + H instead of H"),
      }),
      [](const Node& node, MagUnloadSpec& s) {
        check_cross_product_gain(node, s);
        if (s.on_level.has_value() != s.off_level.has_value()) node.fail("both on_level and off_level (hysteresis), or neither");
        if (s.on_level && !(*s.off_level < *s.on_level))
          node.child("off_level").fail("off_level < on_level", format_number(*s.off_level) + " N m s");
      }};
  return t;
}

struct MeteorSpec {
  std::string name, sign = "corrected";
  std::optional<double> period;
  double dipole = 400, gate = 0, on_level = 0, off_level = 0;
  InputSpec momentum, field;
};
const FieldTable<MeteorSpec>& meteor_table() {
  static const FieldTable<MeteorSpec> t{
      "meteor_relay",
      "The Meteor two-magnet relay of book §6.2.4 (its figure 6.8): magnets on body x and z, the field's body-y component, hysteresis "
      "on the wheel momenta H_x, H_z (on above on_level, off below off_level) and the gate |B_y| > field_gate. The digest's "
      "corrected sign by default (the book's print adds to H_z). Outputs dipole_B (wire a magnetorquer with coils on x and z), "
      "relays [U_B, U_x, U_z].",
      {
          component_name<MeteorSpec>(),
          module_period<MeteorSpec>(),
          quantity(&MeteorSpec::dipole, "dipole", dim::magnetic_dipole, 400.0, Range::positive(), "P0 of each magnet (book: 400 A m^2)"),
          quantity(&MeteorSpec::gate, "field_gate", dim::magnetic_field, 0.0, Range::non_negative(), "B_*: the magnets work where |B_y| > B_*"),
          quantity(&MeteorSpec::on_level, "on_level", dim::angular_momentum, required, Range::positive(), "H_p"),
          quantity(&MeteorSpec::off_level, "off_level", dim::angular_momentum, required, Range::non_negative(), "H_0 < H_p"),
          choice(&MeteorSpec::sign, "sign", {"corrected", "as_printed"}, "corrected", "The digest's corrected law, or the book's print"),
          input(&MeteorSpec::momentum, "momentum", "N m s, body axes, e.g. truth.h_wheels_B", "The wheels' momentum (H_x, H_z used)"),
          input(&MeteorSpec::field, "field", "T, body axes", "Measured field (B_y used)"),
      },
      check_level_order<MeteorSpec>};
  return t;
}

// ---- unloading modules (issue 16): the three-magnet system, the gravity-gradient manoeuvre -----------

struct ThreeMagnetSpec {
  std::string name, trigger = "total_momentum";
  std::optional<double> period, gain, constant_gain;
  std::optional<Eigen::Vector3d> max_dipole;
  double on_level = 0, off_level = 0, detumbled = 0;
  InputSpec field, rate, momentum;
};
const FieldTable<ThreeMagnetSpec>& three_magnet_table() {
  static const FieldTable<ThreeMagnetSpec> t{
      "three_magnet",
      "The three-electromagnet system of book §6.2.4 (its figure 6.9; control/magnetic_unloading.hpp three_magnet_step): three coils on the "
      "body axes, a 3-axis field and the cross-product law P = c (k x B)/B^2 (or c1 (k x B)). First detumbling on k = J w (the rates) until "
      "|J w| < detumbled_momentum, then unloading of k_c = J w + H (trigger total_momentum) or H (wheel_momentum), switched on when |k| "
      "exceeds on_level and off below off_level. Outputs dipole_B (for a magnetorquer), torque_B (P x B in the measured field), mode "
      "(0 detumbling, 1 unloading), wheels_enabled, active.",
      table_rows<ThreeMagnetSpec>({
          component_name<ThreeMagnetSpec>(),
          module_period<ThreeMagnetSpec>(),
          cross_product_gains<ThreeMagnetSpec>(),
          dipole_command_limit<ThreeMagnetSpec>(),
          quantity(&ThreeMagnetSpec::on_level, "on_level", dim::angular_momentum, required, Range::positive(), "H_p: unloading starts above |k| = H_p"),
          quantity(&ThreeMagnetSpec::off_level, "off_level", dim::angular_momentum, required, Range::non_negative(), "H_0 < H_p: unloading stops below"),
          quantity(&ThreeMagnetSpec::detumbled, "detumbled_momentum", dim::angular_momentum, required, Range::positive(),
                   "|J w| below this ends detumbling (the wheels are enabled)"),
          choice(&ThreeMagnetSpec::trigger, "trigger", {"total_momentum", "wheel_momentum"}, "total_momentum",
                 "Unload k_c = J w + H (missions with slews) or H alone (§6.2.4)"),
          input(&ThreeMagnetSpec::field, "field", "T, body axes, e.g. mag.B_B", "Measured field"),
          input(&ThreeMagnetSpec::rate, "rate", "rad/s, body axes, e.g. gyro.rate_B", "Measured body rate (detumbling, k_c)"),
          wheel_momentum_input<ThreeMagnetSpec>(),
      }),
      [](const Node& node, ThreeMagnetSpec& s) {
        check_cross_product_gain(node, s);
        check_level_order(node, s);
      }};
  return t;
}

struct GravityUnloadSpec {
  std::string name;
  std::optional<double> period, hold_time;
  double on_level = 0, wheel_limit = 0, turn_momentum = 0;
  InputSpec momentum;
};
const FieldTable<GravityUnloadSpec>& gravity_unloading_table() {
  static const FieldTable<GravityUnloadSpec> t{
      "gravity_unloading",
      "The gravity-gradient unloading manoeuvre of book §6.3 (digest §2.8; control/gravity_gradient_unloading.hpp): when the pitch wheel's "
      "|H_z| (body z = z0 of F_orb-A) exceeds on_level, a pitch offset theta is planned from the measured H_z, with sign M_rz = -sign H_z "
      "and |sin 2 theta| = |H_z|/(1.5 w0^2 |I_y - I_x| hold_time) (45 deg without hold_time), held for t_p = |H_z|/|M_rz| [6.3-c]; the "
      "turns go at theta'_n = turn_momentum/I_z [6.3-d]. Outputs offset and offset_rate (wire them into an attitude_pd on reference "
      "orbital_book_a), phase (0 idle, 1 turn, 2 hold, 3 turn back), planned_offset (rad), planned_hold (s). The body must have "
      "principal axes (no products of inertia); w0 is the initial orbit's mean motion.",
      {
          component_name<GravityUnloadSpec>(),
          module_period<GravityUnloadSpec>(),
          quantity(&GravityUnloadSpec::on_level, "on_level", dim::angular_momentum, required, Range::positive(), "|H_z| above this starts a manoeuvre"),
          quantity(&GravityUnloadSpec::wheel_limit, "wheel_limit", dim::angular_momentum, required, Range::positive(),
                   "The pitch wheel's momentum limit (|H_z| + turn_momentum must stay within it)"),
          quantity(&GravityUnloadSpec::turn_momentum, "turn_momentum", dim::angular_momentum, required, Range::positive(),
                   "|dH| the wheel spends on the turns"),
          optional_quantity(&GravityUnloadSpec::hold_time, "hold_time", dim::time, Range::positive(),
                            "Dump in this time (the offset from it); default: 45 deg, the largest rate"),
          input(&GravityUnloadSpec::momentum, "momentum", "N m s, body axes, e.g. truth.h_wheels_B", "The wheels' momentum (H_z used)"),
      }};
  return t;
}

// ---- axis hand-over (issue 16, F18): a per-axis selector between two commands ----------------------
struct AxisSelectSpec {
  std::string name, unit = "N m";
  std::optional<double> period;
  InputSpec primary, secondary, select;
};
const FieldTable<AxisSelectSpec>& axis_select_table() {
  static const FieldTable<AxisSelectSpec> t{
      "axis_select",
      "Per body axis, the secondary input where |select_i| > 0.5, else the primary (sim/spacecraft/spacecraft_handover.cpp). The "
      "hand-over of closed-loop jet unloading (book §6.1, Fig. 6.3): primary the wheel loop's torque_B, secondary a jet_unloading's "
      "wheel_torque_B (the brake), select its state; the jet relays' `enable` wired to the same state. Outputs value (3 values, "
      "body axes, in `unit`; wire it into a wheel_distribution's torque) and selected (3 values, 1 where the secondary is used).",
      {
          text(&AxisSelectSpec::name, "name", required, "Component name"),
          optional_quantity(&AxisSelectSpec::period, "period", dim::time, Range::positive(), "Period (a multiple of clock.base_period)"),
          choice(&AxisSelectSpec::unit, "unit", {"N m", "rad/s", "rad", "A m^2", "1"}, "N m", "Unit of primary, secondary and value"),
          input(&AxisSelectSpec::primary, "primary", "3 values in `unit`, body axes, e.g. pd.torque_B", "Required: used on an axis whose select is 0"),
          input(&AxisSelectSpec::secondary, "secondary", "3 values in `unit`, body axes, e.g. unload.wheel_torque_B",
                "Required: used on an axis whose |select| > 0.5"),
          input(&AxisSelectSpec::select, "select", "3 values in 1, e.g. unload.state", "Required: the mask per body axis"),
      }};
  return t;
}

// ---- earth acquisition (issue 13): rate damping, Sun search and pointing, Earth search, nadir hold ----
// ---- yaw from the Sun in nadir hold (issue 13, control/sun_earth_yaw.hpp)
struct SunEarthYawSpec {
  std::vector<std::string> sun_sensors;
  std::optional<Eigen::Vector3d> axis;
  double gate = 10 * kPi / 180, yaw_error_limit = 20 * kPi / 180;
};
const FieldTable<SunEarthYawSpec>& sun_earth_yaw_table() {
  static const FieldTable<SunEarthYawSpec> t{
      "earth_acquisition_yaw_steering",
      "Yaw from the Sun in nadir hold (the book's Sun-Earth orientation, §1.3 L349, §1.6 L638): the yaw about the measured nadir n "
      "puts `axis` into the plane of n and the measured Sun, on the Sun's side (error psi, P gain K_p, the gyro's rate damping). "
      "Only while gate < angle(Sun, nadir) < 180 deg - gate; outside the gate and in eclipse the yaw is held by integrating the "
      "gyro's rate about n. Outputs yaw_error (rad), yaw_source (0 off, 1 Sun, 2 gyro hold), sun_nadir_angle (rad, measured).",
      {
          Field<SunEarthYawSpec>{FieldDoc{"sun_sensors", "list of names", "", "1 to 4", "[the module's sun_sensor]",
                                          "The sun_sensor_two_axis units measuring the Sun; at a sample the first valid one is used"},
                                 [](const Node& parent, SunEarthYawSpec& out) {
                                   if (auto c = parent.find("sun_sensors")) {
                                     if (!c->is_list() || c->elements().empty() || c->elements().size() > 4) c->fail("a list of 1 to 4 sun_sensor_two_axis names");
                                     for (const Node& el : c->elements()) {
                                       if (!el.is_scalar()) el.fail("a sun_sensor_two_axis name");
                                       out.sun_sensors.push_back(el.as_string());
                                     }
                                   }
                                 }},
          optional_vec3(&SunEarthYawSpec::axis, "axis", dim::none,
                        "Body axis p to keep in the solar-meridian plane, toward the Sun (perpendicular to the horizon boresight; "
                        "default: the yaw Sun sensor's boresight with its component along the horizon boresight removed)"),
          quantity(&SunEarthYawSpec::gate, "gate", dim::angle, 10 * kPi / 180, Range{0.0, 0.5 * kPi, true, true},
                   "Yaw from the Sun only while the Sun is farther than this from nadir and from zenith"),
          quantity(&SunEarthYawSpec::yaw_error_limit, "yaw_error_limit", dim::angle, 20 * kPi / 180, Range::positive(),
                   "The P term's yaw error is clipped to +-this (a slew at about K_p limit / K_d)"),
      }};
  return t;
}

struct AcquisitionSpec {
  std::string name, gyro, sun_sensor, horizon_sensor;
  std::optional<SunEarthYawSpec> yaw_steering;  // issue 13
  std::string initial_mode = "rate_damping";    // issue 13
  std::optional<double> period, integral_time, earth_capture_angle;
  double natural_frequency = 0.1, damping = 0.7, max_torque = 0.05;
  double damped_rate = 0.1 * kPi / 180, sun_search_rate = 0.5 * kPi / 180, capture_angle = 2 * kPi / 180, settled_rate = 0.05 * kPi / 180,
         earth_search_rate = 0.5 * kPi / 180;
  std::optional<Eigen::Vector3d> search_axis;
  InputSpec sun_present;
};
const FieldTable<AcquisitionSpec>& earth_acquisition_table() {
  static const FieldTable<AcquisitionSpec> t{
      "earth_acquisition",
      "Earth acquisition mode logic (issue 13; control/earth_acquisition.hpp, docs/sensors.md \"Earth acquisition\"): from any attitude "
      "and tip-off rates, 0 rate damping on the gyro until |w| < damped_rate, 1 Sun search (a rate loop at sun_search_rate about "
      "search_axis, then about search_axis x b after each full turn without the Sun) until the presence flag, 2 Sun pointing of the "
      "Sun sensor's boresight b on its two-axis output until within capture_angle and settled_rate, 3 Earth search (a turn at "
      "earth_search_rate about the Sun line, Sun pointing kept) until the horizon sensor's earth_present, 4 nadir hold of the horizon "
      "sensor's boresight on its nadir (PID; yaw rate damped by the gyro). Decisions at its samples only. Gains from the inertia's "
      "diagonal: K_p = J w_n^2, K_d = 2 zeta w_n J, K_i = K_p/integral_time. Outputs torque_B (N m, for a wheel_distribution), mode "
      "(0..4), sun_error and nadir_error (rad, measured; 0 when not valid).",
      {
          component_name<AcquisitionSpec>(),
          module_period<AcquisitionSpec>(),
          text(&AcquisitionSpec::gyro, "gyro", required, "The 3-axis rate_gyro it reads (rate_B)"),
          text(&AcquisitionSpec::sun_sensor, "sun_sensor", required, "The sun_sensor_two_axis it points (sun_B, valid; its boresight is b)"),
          text(&AcquisitionSpec::horizon_sensor, "horizon_sensor", required, "The horizon_sensor it holds on nadir (nadir_B, valid, earth_present)"),
          input(&AcquisitionSpec::sun_present, "sun_present", "a signal in 1", "The flag that ends the Sun search (default: <sun_sensor>.valid; e.g. a slit sensor's present)"),
          quantity(&AcquisitionSpec::natural_frequency, "natural_frequency", dim::rate, 0.1, Range::positive(), "w_n of the pointing loops"),
          quantity(&AcquisitionSpec::damping, "damping", dim::none, 0.7, Range::positive(), "zeta"),
          optional_quantity(&AcquisitionSpec::integral_time, "integral_time", dim::time, Range::positive(), "T_i of nadir hold (default 10 x 2 pi / w_n)"),
          quantity(&AcquisitionSpec::max_torque, "max_torque", dim::torque, 0.05, Range::positive(), "|torque_B| limit (scaled, direction kept)"),
          quantity(&AcquisitionSpec::damped_rate, "damped_rate", dim::angular_rate, 0.1 * kPi / 180, Range::positive(), "Rate damping ends below this |w|"),
          quantity(&AcquisitionSpec::sun_search_rate, "sun_search_rate", dim::angular_rate, 0.5 * kPi / 180, Range::positive(), "w_s of the Sun search"),
          optional_vec3(&AcquisitionSpec::search_axis, "search_axis", dim::none, "Body axis of the Sun search (default: b x d, d the horizon boresight; not along b)"),
          quantity(&AcquisitionSpec::capture_angle, "capture_angle", dim::angle, 2 * kPi / 180, Range::positive(), "Sun pointing done within this angle ..."),
          quantity(&AcquisitionSpec::settled_rate, "settled_rate", dim::angular_rate, 0.05 * kPi / 180, Range::positive(), "... and below this |w|"),
          quantity(&AcquisitionSpec::earth_search_rate, "earth_search_rate", dim::angular_rate, 0.5 * kPi / 180, Range::positive(), "w_e about the Sun line"),
          optional_quantity(&AcquisitionSpec::earth_capture_angle, "earth_capture_angle", dim::angle, Range::positive(),
                            "Earth search ends only with the measured nadir within this of the boresight too (default: earth_present alone)"),
          // ---- yaw from the Sun in nadir hold (issue 13)
          optional_section(&AcquisitionSpec::yaw_steering, "yaw_steering", sun_earth_yaw_table(),
                           "Steer the yaw in nadir hold from the Sun (default: yaw rate damped only)"),
          choice(&AcquisitionSpec::initial_mode, "initial_mode", {"rate_damping", "sun_search", "sun_pointing", "earth_search", "nadir_hold"},
                 "rate_damping", "The mode at t = 0 (e.g. nadir_hold for a start in the operational attitude)"),
      }};
  return t;
}

struct CmgSteeringSpec {
  std::string name, law = "sr_inverse", delta_selector = "rhombus_area";
  std::string numbering = "counterclockwise";  // three_parallel (issue 15)
  double tau = 1.0;
  std::optional<double> period;
  std::vector<std::string> cmgs;
  std::vector<double> weights;
  double k0 = 0.01, mu = 10.0, dither_amplitude = 0.01, dither_frequency = 0.5 * 3.14159265358979323846, det_min = 1e-14;
  bool scale_to_limit = true;
  InputSpec torque, angles, rate;
  // ---- DGCMG / VSCMG steering (issue 15)
  double inner_limit = 80.0 * 3.14159265358979323846 / 180.0, inner_gain = 0.0, wheel_weight = 2.0, gimbal_weight = 1.0;
  InputSpec inner_angles, rotor_speeds;
  // ---- VSCMG null motion and failures (review)
  double null_gain = 0.0;
  std::optional<double> speed_reference;
};
const FieldTable<CmgSteeringSpec>& cmg_steering_table() {
  static const FieldTable<CmgSteeringSpec> t{
      "cmg_steering",
      "CMG steering (issue 15; control/cmg_steering.hpp): a body torque command into gimbal-rate commands for the listed CMGs (equal G "
      "and rate limit). The CMGs realise u = -dh/dt = G A lambda (the wheel distribution's convention: w x h belongs on the command "
      "side, attitude_pd gyroscopic_compensation with truth.h_cmg_B); with `rate` wired the law solves A lambda = u/G + w x g, so that "
      "-dh/dt - w x h = u. Outputs rates (one per CMG), gram_determinant det(A A^T), determinant (the law's own), singular, scale.",
      {
          component_name<CmgSteeringSpec>(),
          module_period<CmgSteeringSpec>(),
          name_list(&CmgSteeringSpec::cmgs, "cmgs", "The CMGs, in the order of the output"),
          choice(&CmgSteeringSpec::law, "law", {"pseudo_inverse", "sr_inverse", "weighted", "pair", "parallel", "two_pair", "three_parallel", "vscmg"}, "sr_inverse",
                 "pseudo_inverse: A^T (A A^T)^-1 (zero rates below det_min); sr_inverse: A^T (A A^T + k E(t))^-1, k = k0 exp(-mu det(A A^T)) "
                 "with dither; weighted: W A^T (A W A^T)^-1; pair: Cramer's rule (5.6) for two CMGs with gimbals along +z, g_ref = +x; "
                 "parallel: (5.10) for n CMGs with gimbals along +z, g_ref = +x (the x, y torque); two_pair: the tuning law (5.15) for the "
                 "two-pair system of Fig. 5.48 (CMGs 1, 2 with gimbals along +z, 3, 4 along -y, all g_ref = +x) with a Delta* selector; "
                 "three_parallel: (5.12) for three CMGs with gimbals along +z, g_ref = +x, the x, y torque and the outer two held "
                 "symmetric about the middle vector (tau; outputs symmetry, middle); vscmg: variable-speed CMGs (every CMG with a "
                 "rotor of one inertia), the weighted minimum-norm gimbal rates and wheel accelerations, the wheel weight W_s = "
                 "wheel_weight exp(-mu delta), delta = det(D D^T)/G^6 (outputs wheel_accels, wheel_weight; determinant = delta). "
                 "With double-gimbal CMGs (every CMG with an inner_gimbal) pseudo_inverse and sr_inverse steer both gimbals over the "
                 "stacked 3 x 2n Jacobian with the inner-gimbal lock guard (outputs inner_rates, lock_limited, lock_measure, torque_error)"),
          choice(&CmgSteeringSpec::numbering, "numbering", {"counterclockwise", "clockwise"}, "counterclockwise",
                 "three_parallel: how the CMGs are numbered about +z; the printed sign of (5.12) regulates counterclockwise numbering, "
                 "clockwise (the book's beta1 > beta2 > beta3) flips it (digest A5)"),
          choice(&CmgSteeringSpec::delta_selector, "delta_selector", {"rhombus_area", "gram", "w_volume", "equal_modulus"}, "rhombus_area",
                 "two_pair: Delta* maximising min(f1, f2) (5.16), the Gram determinant, the W volume, or equal moduli (5.21; the "
                 "rhombus-area rule where it is not admissible)"),
          quantity(&CmgSteeringSpec::tau, "tau", dim::time, 1.0, Range::positive(), "two_pair: the tuning time constant, tau Delta' + Delta = Delta*; three_parallel: the symmetry regulation's, f' = -f/tau"),
          quantity(&CmgSteeringSpec::k0, "k0", dim::none, 0.01, Range::non_negative(), "sr_inverse: k0"),
          quantity(&CmgSteeringSpec::mu, "mu", dim::none, 10.0, Range::non_negative(), "sr_inverse: mu (k = k0 exp(-mu det(A A^T))); vscmg: the wheel weight's exponent, W_s = wheel_weight exp(-mu delta)"),
          quantity(&CmgSteeringSpec::dither_amplitude, "dither_amplitude", dim::none, 0.01, Range::closed(0.0, 0.49),
                   "sr_inverse: e0 of the dither E(t) (< 0.5 keeps E positive definite)"),
          quantity(&CmgSteeringSpec::dither_frequency, "dither_frequency", dim::angular_rate, 0.5 * 3.14159265358979323846, Range::non_negative(),
                   "sr_inverse: the dither's frequency w"),
          quantity_list(&CmgSteeringSpec::weights, "weights", dim::none, Range::non_negative(), "weighted: w_i per CMG (0 locks a gimbal)"),
          quantity(&CmgSteeringSpec::det_min, "det_min", dim::none, 1e-14, Range::non_negative(),
                   "Below this determinant the pseudo-inverse, weighted, pair and parallel laws give zero rates"),
          boolean(&CmgSteeringSpec::scale_to_limit, "scale_to_limit", true,
                  "Scale every rate by one factor into the rate limit (torque direction kept); otherwise each CMG clips its own"),
          input(&CmgSteeringSpec::torque, "torque", "N m, body axes, e.g. pd.torque_B", "Commanded body torque"),
          input(&CmgSteeringSpec::angles, "angles", "rad, every CMG of the model (truth.cmg_angles)", "The gimbal angles"),
          input(&CmgSteeringSpec::rate, "rate", "rad/s, body axes", "Body rate: the law then also cancels w x h (optional)"),
          // ---- DGCMG / VSCMG steering (issue 15)
          quantity(&CmgSteeringSpec::inner_limit, "inner_limit", dim::angle, 80.0 * 3.14159265358979323846 / 180.0, Range::closed(0.0, 1.5690308719),
                   "Double gimbals: the lock guard's hard limit, |inner angle| <= this over the held period (0: off; below 89.9 deg)"),
          quantity(&CmgSteeringSpec::inner_gain, "inner_gain", dim::rate, 0.0, Range::non_negative(),
                   "Double gimbals: the null motion's gain, inner' = -inner_gain inner projected into the Jacobian's null space (0: off)"),
          quantity(&CmgSteeringSpec::wheel_weight, "wheel_weight", dim::none, 2.0, Range::non_negative(), "vscmg: W_s0, the wheel modes' weight at delta = 0"),
          quantity(&CmgSteeringSpec::gimbal_weight, "gimbal_weight", dim::none, 1.0, Range::positive(), "vscmg: W_g, the gimbal modes' weight"),
          input(&CmgSteeringSpec::inner_angles, "inner_angles", "rad, every CMG of the model (truth.cmg_inner_angles)",
                "Double gimbals: the inner gimbal angles (required with double-gimbal CMGs)"),
          input(&CmgSteeringSpec::rotor_speeds, "rotor_speeds", "rad/s, every CMG of the model (truth.cmg_rotor_speeds)",
                "vscmg: the rotor speeds (required with law: vscmg)"),
          // ---- VSCMG null motion and failures (review)
          quantity(&CmgSteeringSpec::null_gain, "null_gain", dim::rate, 0.0, Range::non_negative(),
                   "vscmg: the null motion's gain k: the preferred rotor accelerations -k (Omega - speed_reference), projected by "
                   "I - W Q^T (Q W Q^T)^-1 Q so that the body torque is unchanged, bring the rotor speeds back (0: off; docs/cmg.md)"),
          optional_quantity(&CmgSteeringSpec::speed_reference, "speed_reference", dim::angular_rate, Range{},
                            "vscmg with null_gain > 0: the rotor speed Omega_ref the null motion returns to (default: each rotor's "
                            "speed_reference)"),
      }};
  return t;
}

struct CurveSpec {
  std::string name, reference = "inertial", axis = "x";
  std::optional<double> period, acceleration, torque;
  double target = 0, step_time = 0, angle_deadband = 0, rate_deadband = 0;
  InputSpec attitude, rate, position, velocity;
  InputSpec enable;  // ---- hand-over inputs (review)
};
const FieldTable<CurveSpec>& curve_table() {
  static const FieldTable<CurveSpec> t{
      "switching_curve",
      "The time-optimal switching-curve law (book §3.5, F8; control/jet_slew.hpp) about one body axis, sampled: torque "
      "-sign(s), s = (phi - phi_n) + phi'|phi'|/(2 eps), zero inside the dead band. Outputs state (-1/0/+1: wire "
      "level thrusters to <name>.state as to a relay's), curve (s), angle.",
      table_rows<CurveSpec>({
          component_name<CurveSpec>(),
          module_period<CurveSpec>(),
          single_axis_channel<CurveSpec>(),
          optional_quantity(&CurveSpec::acceleration, "acceleration", dim::angular_acceleration, Range::positive(),
                            "eps = M/J of the jets about the axis (or give torque)"),
          optional_quantity(&CurveSpec::torque, "torque", dim::torque, Range::positive(),
                            "M of the jets about the axis: eps = M / J_axis (the rotors free)"),
          quantity(&CurveSpec::target, "target", dim::angle, 0.0, Range{}, "phi_n"),
          quantity(&CurveSpec::step_time, "step_time", dim::time, 0.0, Range::non_negative(), "When phi_n is commanded (before: 0)"),
          quantity(&CurveSpec::angle_deadband, "angle_deadband", dim::angle, 0.0, Range::non_negative(), "|phi - phi_n| within this ..."),
          quantity(&CurveSpec::rate_deadband, "rate_deadband", dim::angular_rate, 0.0, Range::non_negative(), "... and |phi'| within this: no torque"),
          single_axis_measurements<CurveSpec>(),
          orbital_reference_inputs<CurveSpec>(),
          // ---- hand-over inputs (review)
          input(&CurveSpec::enable, "enable", "1 value in 1, e.g. a jet_unloading's state[0]",
                "Optional: the state is 0 at every tick where |enable| <= 0.5 (the jets cannot fire while another loop holds the "
                "axis, and stop at the first tick the enable falls); unwired: always enabled (docs/unloading.md)"),
      }),
      [](const Node& node, CurveSpec& s) {
        if (s.acceleration.has_value() == s.torque.has_value())
          node.fail("one of acceleration and torque", s.acceleration ? "both" : "neither");
      }};
  return t;
}

struct ClockSpec {
  double base_period = 0.1;
  bool renormalize = true;
};
const FieldTable<ClockSpec>& clock_table() {
  static const FieldTable<ClockSpec> t{
      "clock",
      "The flight-software clock: every sensor and module runs at a whole multiple of base_period.",
      {
          quantity(&ClockSpec::base_period, "base_period", dim::time, 0.1, Range::positive(), "Base tick"),
          boolean(&ClockSpec::renormalize, "renormalize_attitude", true, "Re-normalise the attitude at every tick"),
      }};
  return t;
}

struct ExtraSpec {
  ClockSpec clock;
  bool energy = true;
  long long seed = 1;
};
const FieldTable<ExtraSpec>& extra_table() {
  static const FieldTable<ExtraSpec> t{
      "spacecraft_extra",
      "",
      {
          section(&ExtraSpec::clock, "clock", clock_table(), "Flight-software clock"),
          boolean(&ExtraSpec::energy, "energy_accounting", true, "Integrate each wheel's electrical energy, motor and friction work"),
          integer(&ExtraSpec::seed, "seed", 1LL, Range::non_negative(),
                  "Seed of the sensors' random streams (Philox; stream = run index, sensor's position in `sensors`): the same seed gives "
                  "bit-identical sensor outputs"),
      }};
  return t;
}

// ---- documentation of the typed lists and of the kind ---------------------------------------------

class TypedListDoc final : public TableDoc {
 public:
  TypedListDoc(std::string name, std::string description, std::vector<const TableDoc*> types)
      : name_(std::move(name)), description_(std::move(description)), types_(std::move(types)) {}
  const std::string& name() const override { return name_; }
  const std::string& description() const override { return description_; }
  std::vector<FieldDoc> field_docs() const override {
    std::vector<FieldDoc> out;
    for (const TableDoc* t : types_)
      out.push_back(FieldDoc{"type: " + t->name(), "section", "", "", "", t->description().substr(0, t->description().find(". ") + 1), t});
    return out;
  }
  std::vector<std::string> keys() const override { return {}; }

 private:
  std::string name_, description_;
  std::vector<const TableDoc*> types_;
};

const TypedListDoc& actuators_doc() {
  static const TypedListDoc d{"actuators", "State and force/torque components; each element picks its keys by `type:`.",
                                {&wheel_table(), &constant_torque_table(), &thruster_table(), &thruster_set_table(), &tank_table(), &magnetorquer_table(), &cmg_table(), &cmg_cluster_table(), &solar_array_table()}};
  return d;
}
const TypedListDoc& sensors_doc() {
  static const TypedListDoc d{"sensors",
                              "Sampled sensors; each element picks its keys by `type:`. Its position in the list is the index of its random "
                              "stream (with the top-level `seed`).",
                              {&truth_table(), &rate_gyro_table(), &magnetometer_table(), &sun_two_axis_table(), &sun_slit_table(),
                               &star_tracker_table(), &horizon_table(), &tachometer_table(), &sun_coordinator_table() /* issue 13 */}};
  return d;
}
const TypedListDoc& fsw_doc() {
  static const TypedListDoc d{"flight_software",
                              "Flight-software modules, run in list order within a tick; each element picks its keys by `type:`.",
                              {&attitude_pd_table(), &axis_pd_table(), &tacho_table(), &dist_table(), &relay_table(), &profile_table(), &mekf_table(), &alloc_table(), &curve_table(),
                               &bdot_table(), &magnetic_unloading_table(), &meteor_table(), &cmg_steering_table(), &jet_unloading_table(),
                               &three_magnet_table(), &gravity_unloading_table(), &solar_array_tracking_table(),
                               &earth_acquisition_table() /* issue 13 */, &axis_select_table() /* issue 16, F18 */}};
  return d;
}

const std::vector<std::string>& sensor_types() {
  static const std::vector<std::string> t{"truth",        "rate_gyro",      "magnetometer", "sun_sensor_two_axis",
                                          "sun_sensor_slit", "star_tracker", "horizon_sensor", "wheel_tachometer",
                                          "sun_coordinator" /* issue 13 */};
  return t;
}

const std::vector<std::string>& list_keys() {
  static const std::vector<std::string> k{"actuators", "sensors", "flight_software"};
  return k;
}

class SpacecraftKindDoc final : public TableDoc {
 public:
  const std::string& name() const override { return name_; }
  const std::string& description() const override { return description_; }
  std::vector<FieldDoc> field_docs() const override {
    std::vector<FieldDoc> out = orbit_attitude_kind().table->field_docs();
    for (const FieldDoc& f : extra_table().field_docs()) out.push_back(f);
    out.push_back(FieldDoc{"actuators", "list", "", "", "empty", "Actuators (reaction_wheel, constant_torque, thruster, propellant_tank, magnetorquer, cmg, solar_array)", &actuators_doc()});
    out.push_back(FieldDoc{"sensors", "list", "", "", "empty",
                           "Sensors (truth, rate_gyro, magnetometer, sun_sensor_two_axis, sun_sensor_slit, star_tracker, horizon_sensor, "
                           "wheel_tachometer, sun_coordinator)",
                           &sensors_doc()});
    out.push_back(FieldDoc{"flight_software", "list", "", "", "empty", "Flight-software modules in tick order", &fsw_doc()});
    return out;
  }
  std::vector<std::string> keys() const override {
    std::vector<std::string> k = orbit_attitude_kind().table->keys();
    for (const std::string& s : extra_table().keys()) k.push_back(s);
    for (const std::string& s : list_keys()) k.push_back(s);
    return k;
  }

 private:
  std::string name_ = "spacecraft";
  std::string description_ =
      "Top-level keys of kind `spacecraft`: the keys of `orbit_attitude` (the body, its orbit, environment and "
      "disturbances; attitude.mode must be free) and the assembly: clock, actuators, sensors, flight_software.";
};
const SpacecraftKindDoc& kind_doc() {
  static const SpacecraftKindDoc d;
  return d;
}

// ---- assembly: slots, wiring ---------------------------------------------------------------------

struct Element {
  std::string type;
  Node node;
};

class Assembler {
 public:
  explicit Assembler(sc::SpacecraftModel& m) : m_(m) {}

  void declare_name(const std::string& name, const Node& element) {
    const Node n = element.child("name");
    if (name.empty() || name.find('.') != std::string::npos || name.find('[') != std::string::npos)
      n.fail("a name without '.', '[' (it prefixes the component's signals)", "'" + name + "'");
    if (const auto it = names_.find(name); it != names_.end())
      n.fail("a name used once", "'" + name + "', already the name of the element at line " + std::to_string(it->second));
    names_[name] = element.line();
  }

  std::size_t add_slot(const std::string& comp, const std::string& port, const std::string& unit, const std::string& frame,
                       std::size_t size, int producer_order) {
    sc::Slot s{comp + "." + port, unit, frame, m_.bus_size, size, producer_order};
    m_.bus_size += size;
    m_.slots.push_back(s);
    return s.offset;
  }

  /// Resolves an input against the slots. expected_size 0: any size.
  sc::SignalRef resolve(const InputSpec& in, const Node& element, const std::string& key, const std::string& unit,
                        const std::string& frame, std::size_t expected_size, int reader_order, bool required) {
    if (in.signal.empty()) {
      if (required) element.fail("an input `" + key + "` wired to a signal (" + unit + ")", "no `" + key + "` key");
      return {};
    }
    const Node& n = *in.node;
    std::string name = in.signal;
    std::optional<std::size_t> index;
    if (const auto lb = name.find('['); lb != std::string::npos) {
      const auto rb = name.find(']', lb);
      if (rb != name.size() - 1) n.fail("component.port or component.port[i]", "'" + in.signal + "'");
      const std::string idx = name.substr(lb + 1, rb - lb - 1);
      if (idx.empty() || idx.size() > 6 || idx.find_first_not_of("0123456789") != std::string::npos)
        n.fail("an index of digits in component.port[i]", "'" + in.signal + "'");
      index = static_cast<std::size_t>(std::stoul(idx));
      name = name.substr(0, lb);
    }
    const std::string comp = name.substr(0, name.find('.'));
    const sc::Slot* slot = nullptr;
    std::vector<std::string> ports;
    for (const sc::Slot& s : m_.slots) {
      if (s.name == name) slot = &s;
      if (s.name.substr(0, s.name.find('.')) == comp) ports.push_back(s.name);
    }
    if (slot == nullptr) {
      if (ports.empty()) {
        std::vector<std::string> comps;
        for (const auto& [c, line] : names_) comps.push_back(c);
        const auto hint = closest_match(comp, comps);
        n.fail("a signal of a component with outputs" + (hint ? " (did you mean '" + *hint + "'?)" : std::string()),
               "'" + in.signal + "' (no component '" + comp + "' has outputs)");
      }
      std::string list;
      for (const auto& p : ports) list += (list.empty() ? "" : ", ") + p;
      n.fail("one of " + list, "'" + in.signal + "'");
    }
    std::size_t offset = slot->offset, size = slot->size;
    std::string got_frame = slot->frame;
    if (index) {
      if (*index >= slot->size) n.fail("an index below " + std::to_string(slot->size) + " for " + slot->name, "'" + in.signal + "'");
      offset += *index;
      size = 1;
      got_frame = "";
    }
    if (slot->unit != unit) n.fail("a signal in " + unit + " for `" + key + "`", "'" + in.signal + "' in " + slot->unit);
    if (expected_size != 0 && size != expected_size)
      n.fail("a signal of " + std::to_string(expected_size) + " value(s) for `" + key + "`", "'" + in.signal + "' with " + std::to_string(size));
    if (got_frame != frame)
      n.fail("a signal in frame '" + frame + "' for `" + key + "`", "'" + in.signal + "' in frame '" + got_frame + "'");
    if (!in.delayed && slot->producer_order >= reader_order)
      n.fail("a signal computed earlier in the tick, or {signal: " + in.signal + ", delay: one_tick}",
             "'" + in.signal + "', which '" + comp + "' computes " + (slot->producer_order == reader_order ? "in this module" : "later in the tick"));
    if (in.delayed) m_.any_delayed_input = true;
    return {offset, size, in.delayed};
  }

  int every_ticks(const std::optional<double>& period, const Node& element) const {
    if (!period) return 1;
    const double n = std::round(*period / m_.base_period_s);
    if (n < 1 || std::abs(n * m_.base_period_s - *period) > 1e-9 * *period || n > 1e9)
      element.child("period").fail("a whole multiple of clock.base_period = " + format_number(m_.base_period_s) + " s",
                                   format_number(*period) + " s");
    return static_cast<int>(n);
  }

 private:
  sc::SpacecraftModel& m_;
  std::map<std::string, int> names_;
};

// ---- sensors with error models: spec -> model -------------------------------------------------------

/// The chain's field names (as the models' validate() writes them) and their scenario keys.
std::string key_of_chain_field(const std::string& field) {
  static const std::pair<const char*, const char*> map[] = {
      {"white_sigma", "noise"},     {"gm_sigma", "markov_sigma"},   {"gm_tau", "markov_tau"},  {"rw_density", "random_walk"},
      {"scale_factor", "scale_factor"}, {"loss_limit", "loss_limit"}, {"linear_limit", "saturation"}, {"lsb", "lsb"},
      {"range", "range"},           {"bias", "bias"},               {"mounting", "mounting"},  {"misalignment", "misalignment"},
      {"delay", "delay"},           {"period", "period"},           {"faults", "faults"},      {"axes", "axes"},
      {"frame", "natural_frequency"}, {"zones", "variant"},         {"slots", "slots"},
  };
  for (const auto& [f, k] : map)
    if (field.rfind(f, 0) == 0) return k;
  return "";
}

/// Runs a model's validate(); its message "who: field must be ..." is reported on the key of that
/// field (FILE:LINE: sensors[i].key: expected ...), or on the element when no key matches.
template <class P>
void validate_sensor(const P& params, const Node& element) {
  try {
    models::sensors::validate(params);
  } catch (const std::invalid_argument& err) {
    const std::string what = err.what();
    const auto colon = what.find(": ");
    const std::string rest = colon == std::string::npos ? what : what.substr(colon + 2);
    const auto must = rest.find(" must be ");
    const std::string field = must == std::string::npos ? "" : rest.substr(0, must);
    const std::string key = key_of_chain_field(field);
    const std::string expected = must == std::string::npos ? rest : field + " " + rest.substr(must + 9);
    if (!key.empty() && element.has(key)) element.child(key).fail(expected, what);
    element.fail("consistent sensor parameters", what);
  }
}

/// The chain of a sensor from its keys: period (a multiple of the base period), delay (whole
/// periods), mounting, and every error term. `c` holds the model's defaults (a preset's).
void read_chain(const ChainSpec& s, const Node& e, Assembler& as, double base_period_s, int axes, models::sensors::OutputChainParams& c,
                sc::SensorCommon& common) {
  common.every_ticks = as.every_ticks(s.period, e);
  c.axes = axes;
  c.period_s = common.every_ticks * base_period_s;
  if (s.delay) {
    const double n = std::round(*s.delay / c.period_s);
    if (std::abs(n * c.period_s - *s.delay) > 1e-9 * std::max(*s.delay, c.period_s) || n > models::sensors::kMaxDelaySamples)
      e.child("delay").fail("a whole number (0 to " + std::to_string(models::sensors::kMaxDelaySamples) + ") of sample periods of " +
                                format_number(c.period_s) + " s",
                            format_number(*s.delay) + " s");
    c.delay_samples = static_cast<int>(n);
  }
  if (s.mounting) c.C_SB = *s.mounting;
  if (s.misalignment) c.misalignment = *s.misalignment;
  if (s.bias) c.bias = *s.bias;
  if (s.noise && s.noise_density) e.child("noise_density").fail("one of noise and noise_density", "both");
  if (s.noise) c.white_sigma = *s.noise;
  if (s.noise_density) c.white_sigma = *s.noise_density / std::sqrt(c.period_s);
  if (s.markov_sigma) c.gm_sigma = *s.markov_sigma;
  if (s.markov_tau) c.gm_tau_s = *s.markov_tau;
  if (s.random_walk) c.rw_density = *s.random_walk;
  if (s.scale_factor) c.scale_factor = *s.scale_factor;
  if (s.lsb) c.lsb = *s.lsb;
  if (s.range) c.range = *s.range;
  if (s.saturation) c.linear_limit = *s.saturation;
  if (s.loss_limit) c.loss_limit = *s.loss_limit;
  if (s.faults.size() > static_cast<std::size_t>(models::sensors::kMaxFaults))
    e.child("faults").fail("at most " + std::to_string(models::sensors::kMaxFaults) + " faults", std::to_string(s.faults.size()));
  c.fault_count = static_cast<int>(s.faults.size());
  for (std::size_t j = 0; j < s.faults.size(); ++j) {
    const FaultSpec& f = s.faults[j];
    models::sensors::FaultParams& p = c.faults[j];
    p.kind = f.type == "stuck" ? models::sensors::FaultKind::Stuck
             : f.type == "off" ? models::sensors::FaultKind::Off
             : f.type == "spike" ? models::sensors::FaultKind::Spike
                                 : models::sensors::FaultKind::BiasDrift;
    p.start_s = f.start;
    p.duration_s = f.duration.value_or(models::sensors::kInf);
    p.value = f.value;
  }
}

/// Reads one sensor element of a type with an error model into the model's arrays and declares
/// its output slots. `index`: its position in `sensors:` (its random stream).
void read_model_sensor(const Element& e, std::uint32_t index, sc::SpacecraftModel& m, Assembler& as,
                       const std::map<std::string, std::size_t>& wheel_index, double initial_altitude_m) {
  namespace sen = models::sensors;
  const double T0 = m.base_period_s;
  const double R_earth = m.base.environment.body.radius_m;
  if (e.type == "rate_gyro") {
    const RateGyroSpec s = rate_gyro_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::RateGyroSensor g;
    g.c.stream_index = index;
    g.params.name = s.name;
    read_chain(s, e.node, as, T0, static_cast<int>(s.axes), g.params.chain, g.c);
    g.params.frame_dynamics = s.frame_dynamics;
    // J and G are placeholders: with k1 = 1 the calibrated readout depends on nu and xi only
    g.params.frame = sen::frame_for_bandwidth(s.nu, s.xi, 1e-5, 1e-3);
    validate_sensor(g.params, e.node);
    g.out_rate_S = as.add_slot(s.name, "rate_S", "rad/s", "S", static_cast<std::size_t>(s.axes), -1);
    if (s.axes == 3) g.out_rate_B = as.add_slot(s.name, "rate_B", "rad/s", "B", 3, -1);
    g.c.out_valid = as.add_slot(s.name, "valid", "1", "", 1, -1);
    m.sensors.rate_gyros.push_back(g);
  } else if (e.type == "magnetometer") {
    const MagnetometerSpec s = magnetometer_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::MagnetometerSensor g;
    g.c.stream_index = index;
    g.params.name = s.name;
    read_chain(s, e.node, as, T0, static_cast<int>(s.axes), g.params.chain, g.c);
    // ---- magnetorquer interference (issue 13): each listed coil a dipole at its offset
    if (s.torquers.size() > static_cast<std::size_t>(sen::kMaxTorquers))
      e.node.child("torquers").fail("at most " + std::to_string(sen::kMaxTorquers) + " coils", std::to_string(s.torquers.size()));
    for (std::size_t j = 0; j < s.torquers.size(); ++j) {
      const MagTorquerSpec& ts = s.torquers[j];
      const Node where = e.node.child("torquers").elements()[j];
      std::size_t mi = SIZE_MAX, ci = SIZE_MAX;
      for (std::size_t a = 0; a < m.magnetorquers.size(); ++a)
        if (m.magnetorquers[a].name == ts.magnetorquer) mi = a;
      if (mi == SIZE_MAX) where.child("magnetorquer").fail("the name of a magnetorquer in `actuators`", "'" + ts.magnetorquer + "'");
      const auto& coils = m.magnetorquers[mi].coils.coils;
      for (std::size_t c = 0; c < coils.size(); ++c)
        if (coils[c].name == ts.coil) ci = c;
      if (ci == SIZE_MAX) where.child("coil").fail("the name of a coil of '" + ts.magnetorquer + "'", "'" + ts.coil + "'");
      g.torquer_coils[j] = {mi, ci};
      g.params.torquer_position_B[j] = ts.position;
    }
    g.params.torquer_count = static_cast<int>(s.torquers.size());
    // ---- magnetometer coupling matrix (issue 13): one form or the other, each magnetorquer once
    if (!s.coupling.empty() && !s.torquers.empty())
      e.node.child("torquer_coupling").fail("either `torquers` (point dipoles) or `torquer_coupling` (matrices), not both", "both");
    for (std::size_t j = 0; j < s.coupling.size(); ++j) {
      const Node where = e.node.child("torquer_coupling").elements()[j];
      std::size_t mi = SIZE_MAX;
      for (std::size_t a = 0; a < m.magnetorquers.size(); ++a)
        if (m.magnetorquers[a].name == s.coupling[j].magnetorquer) mi = a;
      if (mi == SIZE_MAX) where.child("magnetorquer").fail("the name of a magnetorquer in `actuators`", "'" + s.coupling[j].magnetorquer + "'");
      for (const auto& c : g.coupling)
        if (c.magnetorquer == mi) where.child("magnetorquer").fail("a magnetorquer not listed before in torquer_coupling", "'" + s.coupling[j].magnetorquer + "' again");
      if (!s.coupling[j].matrix.allFinite()) where.child("matrix").fail("finite elements (T/(A m^2))");
      g.coupling.push_back({mi, s.coupling[j].matrix});
    }
    validate_sensor(g.params, e.node);
    g.out_B_S = as.add_slot(s.name, "B_S", "T", "S", static_cast<std::size_t>(s.axes), -1);
    if (s.axes == 3) g.out_B_B = as.add_slot(s.name, "B_B", "T", "B", 3, -1);
    g.c.out_valid = as.add_slot(s.name, "valid", "1", "", 1, -1);
    m.sensors.magnetometers.push_back(g);
  } else if (e.type == "sun_sensor_two_axis") {
    const SunTwoAxisSpec s = sun_two_axis_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::TwoAxisSunSensor g;
    g.c.stream_index = index;
    g.params.name = s.name;
    g.params.half_fov_x_rad = s.half_x;
    g.params.half_fov_y_rad = s.half_y;
    g.params.earth_radius_m = R_earth;
    read_chain(s, e.node, as, T0, 2, g.params.chain, g.c);
    validate_sensor(g.params, e.node);
    g.out_angles = as.add_slot(s.name, "angles", "rad", "", 2, -1);
    g.out_sun_B = as.add_slot(s.name, "sun_B", "1", "B", 3, -1);
    g.c.out_valid = as.add_slot(s.name, "valid", "1", "", 1, -1);
    m.sensors.sun_two_axis.push_back(g);
  } else if (e.type == "sun_sensor_slit") {
    const SunSlitSpec s = sun_slit_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::SlitSunSensor g;
    g.c.stream_index = index;
    g.params = s.variant == "geo" ? sen::slit_sun_sensor_geo_preset(s.name, Mat3::Identity(), T0)
                                  : sen::slit_sun_sensor_small_spacecraft_preset(s.name, Mat3::Identity(), T0);
    g.params.earth_radius_m = R_earth;
    read_chain(s, e.node, as, T0, 2, g.params.chain, g.c);
    validate_sensor(g.params, e.node);
    g.out_angles = as.add_slot(s.name, "angles", "rad", "", 2, -1);
    g.out_zones = as.add_slot(s.name, "zones", "1", "", 1, -1);
    g.out_present = as.add_slot(s.name, "sun_present", "1", "", 1, -1);
    g.out_all_zones = as.add_slot(s.name, "all_zones_lit", "1", "", 1, -1);
    g.c.out_valid = as.add_slot(s.name, "valid", "1", "", 1, -1);
    m.sensors.sun_slit.push_back(g);
  } else if (e.type == "star_tracker") {
    const StarTrackerSpec s = star_tracker_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::StarTrackerSensor g;
    g.c.stream_index = index;
    g.params.name = s.name;
    g.params.max_rate_rad_s = s.max_rate;
    g.params.sun_exclusion_rad = s.sun_excl;
    g.params.earth_exclusion_rad = s.earth_excl;
    g.params.moon_exclusion_rad = s.moon_excl;
    g.params.earth_radius_m = R_earth;
    read_chain(s, e.node, as, T0, 3, g.params.chain, g.c);
    validate_sensor(g.params, e.node);
    g.out_q_BI = as.add_slot(s.name, "q_BI", "1", "BI", 4, -1);
    g.c.out_valid = as.add_slot(s.name, "valid", "1", "", 1, -1);
    m.sensors.star_trackers.push_back(g);
  } else if (e.type == "horizon_sensor") {
    const HorizonSpec s = horizon_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::HorizonSensor g;
    g.c.stream_index = index;
    const double h_min = s.h_min.value_or(0.8 * initial_altitude_m), h_max = s.h_max.value_or(1.2 * initial_altitude_m);
    if (!(h_min < h_max)) e.node.fail("min_altitude < max_altitude", format_number(h_min) + " m, " + format_number(h_max) + " m");
    try {
      g.params = sen::chord_horizon_sensor_preset(s.name, static_cast<int>(s.chords), h_min, h_max, s.margin, s.accuracy, T0, R_earth);
    } catch (const std::invalid_argument& err) {
      e.node.fail("a chord sensor that can be designed for these altitudes", err.what());
    }
    g.params.chain.C_SB = sen::nadir_pointing_mounting();
    g.params.estimator = s.estimator == "least_squares" ? sen::HorizonEstimator::LeastSquares : sen::HorizonEstimator::Auto;
    g.params.exclude_saturated = s.exclude_saturated;
    g.params.min_chords = static_cast<int>(s.min_chords);
    read_chain(s, e.node, as, T0, 2, g.params.chain, g.c);
    validate_sensor(g.params, e.node);
    g.out_roll_pitch = as.add_slot(s.name, "roll_pitch", "rad", "", 2, -1);
    g.out_nadir_B = as.add_slot(s.name, "nadir_B", "1", "B", 3, -1);
    g.out_earth_present = as.add_slot(s.name, "earth_present", "1", "", 1, -1);
    g.out_sun_present = as.add_slot(s.name, "sun_present", "1", "", 1, -1);
    g.out_chords_used = as.add_slot(s.name, "chords_used", "1", "", 1, -1);
    g.out_earth_radius = as.add_slot(s.name, "earth_radius", "rad", "", 1, -1);
    g.c.out_valid = as.add_slot(s.name, "valid", "1", "", 1, -1);
    m.sensors.horizon_sensors.push_back(g);
  } else if (e.type == "sun_coordinator") {  // ---- sun coordinator (issue 13)
    const SunCoordinatorSpec s = sun_coordinator_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::SunCoordinatorSensor g;
    g.c.stream_index = index;
    g.params = sen::sun_coordinator_preset(s.name, Mat3::Identity(), T0);
    read_chain(s, e.node, as, T0, 2, g.params.chain, g.c);
    g.params.C_GB = g.params.chain.C_SB;  // `mounting` is the gimbal base; the chain's input is the angles
    g.params.chain.C_SB = Mat3::Identity();
    for (sen::GimbalAxisParams* a : {&g.params.outer, &g.params.inner}) {
      a->step_rad = s.motor_step / s.gear_ratio;
      a->max_step_rate_hz = s.max_step_rate;
    }
    auto check_range = [&](double lo, double hi, double init, const std::string& axis) {
      if (!(lo < hi)) e.node.child(axis + "_max").fail(axis + "_max > " + axis + "_min", format_number(hi) + " rad <= " + format_number(lo) + " rad");
      if (init < lo || init > hi) e.node.child(axis + "_initial").fail("an angle within [" + axis + "_min, " + axis + "_max]", format_number(init) + " rad");
    };
    check_range(s.outer_min, s.outer_max, s.outer_initial, "outer");
    check_range(s.inner_min, s.inner_max, s.inner_initial, "inner");
    g.params.outer.min_rad = s.outer_min;
    g.params.outer.max_rad = s.outer_max;
    g.params.outer.initial_rad = s.outer_initial;
    g.params.inner.min_rad = s.inner_min;
    g.params.inner.max_rad = s.inner_max;
    g.params.inner.initial_rad = s.inner_initial;
    g.params.loop_gain_1_s = s.loop_gain;
    if (!(s.loop_gain * g.params.chain.period_s < 2.0))
      e.node.child("loop_gain").fail("below 2 / period = " + format_number(2.0 / g.params.chain.period_s) + " 1/s (the sampled loop's stability)",
                                     format_number(s.loop_gain) + " 1/s");
    g.params.head_half_fov_rad = s.head_half_fov;
    g.params.head_noise_rad = s.head_noise;
    if (!(s.track_threshold < s.head_half_fov)) e.node.child("track_threshold").fail("below head_half_fov", format_number(s.track_threshold) + " rad");
    g.params.track_threshold_rad = s.track_threshold;
    g.params.track_samples = static_cast<int>(s.track_samples);
    g.params.hold_s = s.hold_time;
    g.params.scan_lane_rad = s.scan_lane.value_or(1.8 * s.head_half_fov);
    if (g.params.scan_lane_rad > 2.0 * s.head_half_fov)
      e.node.child("scan_lane").fail("at most 2 head_half_fov (" + format_number(2.0 * s.head_half_fov) + " rad): wider lanes leave gaps", format_number(g.params.scan_lane_rad) + " rad");
    g.params.coarse_half_fov_rad = s.coarse_half_fov;
    if (!(s.coarse_lsb < s.head_half_fov)) e.node.child("coarse_lsb").fail("below head_half_fov (the slew must end with the Sun in the head)", format_number(s.coarse_lsb) + " rad");
    g.params.coarse_lsb_rad = s.coarse_lsb;
    g.params.earth_radius_m = R_earth;
    validate_sensor(g.params, e.node);
    g.out_angles = as.add_slot(s.name, "angles", "rad", "", 2, -1);
    g.out_sun_B = as.add_slot(s.name, "sun_B", "1", "B", 3, -1);
    g.out_mode = as.add_slot(s.name, "mode", "1", "", 1, -1);
    g.out_gimbal = as.add_slot(s.name, "gimbal", "rad", "", 2, -1);
    g.out_head_error = as.add_slot(s.name, "head_error", "rad", "", 2, -1);
    g.out_tracking_error = as.add_slot(s.name, "tracking_error", "rad", "", 1, -1);
    g.c.out_valid = as.add_slot(s.name, "valid", "1", "", 1, -1);
    m.sensors.sun_coordinators.push_back(g);
  } else {  // wheel_tachometer
    const TachometerSpec s = tachometer_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::WheelTachometerSensor g;
    g.c.stream_index = index;
    g.params.name = s.name;
    const auto wi = wheel_index.find(s.wheel);
    if (wi == wheel_index.end()) e.node.child("wheel").fail("the name of a reaction wheel in `actuators`", "'" + s.wheel + "'");
    g.wheel = wi->second;
    g.params.slots = static_cast<int>(s.slots);
    g.params.quadrature = s.quadrature;
    read_chain(s, e.node, as, T0, 1, g.params.chain, g.c);
    validate_sensor(g.params, e.node);
    g.out_speed = as.add_slot(s.name, "speed", "rad/s", "", 1, -1);
    g.c.out_valid = as.add_slot(s.name, "valid", "1", "", 1, -1);
    m.sensors.tachometers.push_back(g);
  }
}

sc::Reference reference_of(const std::string& s) { return s == "inertial" ? sc::Reference::Inertial : sc::Reference::OrbitalBookA; }
int axis_of(const std::string& s) { return s == "x" ? 0 : (s == "y" ? 1 : 2); }

std::vector<Element> typed_elements(const Node& root, const std::string& key, const std::vector<std::string>& types) {
  std::vector<Element> out;
  const auto list = root.find(key);
  if (!list || list->is_null()) return out;
  for (const Node& e : list->elements("a list of components")) {
    e.require_map("keys of a component");
    const std::string type = e.child("type", "a component type (" + [&] {
                                std::string s;
                                for (const auto& t : types) s += (s.empty() ? "" : ", ") + t;
                                return s;
                              }() + ")")
                                 .as_choice(types);
    out.push_back({type, e.with_known_keys({"type"})});
  }
  return out;
}

}  // namespace

SpacecraftSetup read_spacecraft_setup(const Node& root, double run_end_s) {
  std::vector<std::string> extra_keys = extra_table().keys();
  for (const std::string& k : list_keys()) extra_keys.push_back(k);
  const OrbitAttitudeSetup oa = read_orbit_attitude_setup(root.with_known_keys(extra_keys), run_end_s);
  if (oa.model.held_C_BA) root.child("attitude").child("mode").fail("mode: free (the actuators hold the attitude)", "held");
  std::vector<std::string> known = orbit_attitude_kind().table->keys();
  for (const std::string& k : list_keys()) known.push_back(k);
  const ExtraSpec extra = extra_table().read(root.with_known_keys(known));

  SpacecraftSetup out;
  sc::SpacecraftModel& m = out.model;
  m.base = oa.model;
  m.base_period_s = extra.clock.base_period;
  m.renormalize_at_tick = extra.clock.renormalize;
  m.energy_accounting = extra.energy;
  out.orbit = oa.orbit;
  if (const std::optional<Mat3> C_BA = initial_attitude_book_a(oa)) {
    const Mat3 C_BI = *C_BA * models::orbit::book_a_from_inertial(oa.orbit.r_I, oa.orbit.v_I);
    out.q_BI = math::quat_from_dcm(C_BI);
    out.w_B = C_BI * models::orbit::orbital_frame_rate_I(oa.orbit.r_I, oa.orbit.v_I) + oa.w_rel_B;
  } else {
    out.q_BI = math::quat_from_dcm(oa.C_BR);
    out.w_B = oa.w_rel_B;
  }

  Assembler as(m);
  const std::vector<Element> all_actuators = typed_elements(root, "actuators", {"reaction_wheel", "constant_torque", "thruster", "thruster_set", "propellant_tank", "magnetorquer", "cmg", "cmg_cluster", "solar_array"});
  std::vector<Element> actuators;  // the wheels, in order
  std::vector<Element> thruster_elements;
  std::vector<Element> magnetorquer_elements;
  std::vector<Element> cmg_elements;
  std::vector<Element> array_elements;  // solar arrays (issue 16)
  std::map<std::string, std::size_t> tank_index;
  std::vector<std::pair<TankSpec, Node>> placed_tanks;  // issue 14: variable mass properties
  for (const Element& e : all_actuators) {
    if (e.type == "solar_array") {
      array_elements.push_back(e);
      continue;
    }
    if (e.type == "cmg" || e.type == "cmg_cluster") {
      cmg_elements.push_back(e);
      continue;
    }
    if (e.type == "magnetorquer") {
      magnetorquer_elements.push_back(e);
      continue;
    }
    if (e.type == "reaction_wheel") {
      actuators.push_back(e);
      continue;
    }
    if (e.type == "thruster" || e.type == "thruster_set") {
      thruster_elements.push_back(e);
      continue;
    }
    if (e.type == "propellant_tank") {
      const TankSpec s = tank_table().read(e.node);
      as.declare_name(s.name, e.node);
      tank_index[s.name] = m.tanks.size();
      m.tanks.push_back({s.name, s.propellant});
      placed_tanks.push_back({s, e.node});  // issue 14: variable mass properties
      continue;
    }
    const ConstantTorqueSpec s = constant_torque_table().read(e.node);
    as.declare_name(s.name, e.node);
    m.constant_torques.push_back({s.name, s.torque_B, s.torque_I});
  }
  m.variable_mass = variable_mass_of(placed_tanks, m.base);  // ---- issue 14: tanks placed in the body
  const std::vector<Element> sensors = typed_elements(root, "sensors", sensor_types());
  const std::vector<Element> fsw = typed_elements(root, "flight_software", {"attitude_pd", "axis_pd", "tachometric", "wheel_distribution", "relay", "command_profile", "mekf", "thruster_allocation", "switching_curve",
                                                                              "bdot", "magnetic_unloading", "meteor_relay", "cmg_steering", "jet_unloading",
                                                                              "three_magnet", "gravity_unloading", "solar_array_tracking",
                                                                              "earth_acquisition" /* issue 13 */, "axis_select" /* issue 16, F18 */});

  // actuators: parameters now, wiring after every slot exists
  std::vector<WheelSpec> wheel_specs;
  std::map<std::string, std::size_t> wheel_index;
  for (const Element& e : actuators) {
    const WheelSpec s = wheel_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::WheelComponent w;
    try {
      w.params = s.preset.empty() ? act::ReactionWheelParams{} : act::wheel_preset(s.preset);
    } catch (const std::invalid_argument& err) {
      e.node.child("preset").fail("a preset (" + preset_choices() + ")", "'" + s.preset + "'");
    }
    auto& p = w.params;
    p.name = s.name;
    p.axis_B = s.axis;
    if (!(s.axis.norm() > 0)) e.node.child("axis").fail("a non-zero vector");
    if (s.inertia) p.inertia_kgm2 = *s.inertia;
    if (!(p.inertia_kgm2 > 0)) e.node.fail("an `inertia` (or a preset)", "none");
    if (s.max_speed && s.max_momentum) e.node.child("max_momentum").fail("one of max_speed and max_momentum", "both");
    if (s.max_speed) p.max_speed_rad_s = *s.max_speed;
    if (s.max_momentum) p.max_speed_rad_s = *s.max_momentum / p.inertia_kgm2;
    if (s.inertia && s.preset.size() && !s.max_speed && !s.max_momentum) {
      // a preset's momentum stays the book's figure when only the inertia is overridden
      p.max_speed_rad_s = act::wheel_preset(s.preset).max_momentum_Nms() / p.inertia_kgm2;
    }
    if (s.max_torque) p.drive.max_torque_Nm = *s.max_torque;
    if (s.threshold) p.drive.threshold_Nm = *s.threshold;
    p.drive.gain = s.gain;
    p.drive.lag_s = s.lag;
    p.drive.curve = s.curve == "linear" ? act::TorqueSpeedCurve::Linear : s.curve == "table" ? act::TorqueSpeedCurve::Table : act::TorqueSpeedCurve::None;
    p.drive.knee_speed_rad_s = s.knee;
    p.drive.table_speed_rad_s = s.table_speeds;
    p.drive.table_factor = s.table_factors;
    p.mode = s.mode == "speed" ? act::WheelCommandMode::Speed : act::WheelCommandMode::Torque;
    p.drive.speed_loop_gain_Nm_s = s.speed_gain;
    p.friction = {s.friction.coulomb, s.friction.stat, s.friction.stribeck, s.friction.viscous};
    p.cogging = {s.cogging.amplitude, static_cast<int>(s.cogging.pole_pairs)};
    p.imbalance.static_kg_m = s.imbalance.stat;
    p.imbalance.dynamic_kg_m2 = s.imbalance.dyn;
    p.imbalance.position_B = s.imbalance.position;
    p.power = {s.power.motor, s.power.drive, s.power.idle, s.power.regen};
    w.initial_speed_rad_s = s.initial_speed;
    w.failure.mode = s.failure.mode == "no_torque"       ? sc::WheelFailureMode::NoTorque
                     : s.failure.mode == "stuck_command" ? sc::WheelFailureMode::StuckCommand
                     : s.failure.mode == "seized"        ? sc::WheelFailureMode::Seized
                                                         : sc::WheelFailureMode::None;
    w.failure.time_s = s.failure.time;
    try {
      act::validate(p);
    } catch (const std::invalid_argument& err) {
      e.node.fail("consistent wheel parameters", err.what());
    }
    if (std::abs(s.initial_speed) > p.max_speed_rad_s)
      e.node.child("initial_speed").fail("a speed within max_speed = " + format_number(p.max_speed_rad_s) + " rad/s", format_number(s.initial_speed) + " rad/s");
    wheel_index[s.name] = m.wheels.size();
    m.wheels.push_back(w);
    wheel_specs.push_back(s);
  }
  const std::size_t n_wheels = m.wheels.size();

  // thrusters, listed one by one or expanded from a thruster_set; thruster_nodes[k] is where member
  // k was written and thruster_command_keys[k] the key its command came from (messages)
  std::vector<ThrusterSpec> thruster_specs;
  std::vector<Node> thruster_nodes;
  std::vector<std::string> thruster_command_keys;
  std::vector<std::pair<ThrusterSpec, Element>> thruster_members;
  for (const Element& e : thruster_elements) {
    if (e.type == "thruster") {
      thruster_members.push_back({thruster_table().read(e.node), e});
      thruster_command_keys.push_back("command");
      continue;
    }
    const ThrusterSetSpec set = thruster_set_table().read(e.node);
    as.declare_name(set.name, e.node);
    for (auto& [spec, key] : thruster_set_members(set, e.node)) {
      thruster_members.push_back({spec, e});
      thruster_command_keys.push_back(key);
    }
  }
  for (const auto& [s, e] : thruster_members) {
    as.declare_name(s.name, e.node);
    sc::ThrusterComponent th;
    auto& p = th.params;
    p.name = s.name;
    p.position_B = s.position;
    if (!(s.direction.norm() > 0)) e.node.child("direction").fail("a non-zero vector");
    th.nominal_direction_B = s.direction.normalized();
    th.nominal_thrust_N = s.thrust;
    // the thruster as built: its direction turned by the misalignment, its thrust scaled
    const double angle = s.misalignment.norm();
    p.direction_B = angle > 0 ? Vec3(Eigen::AngleAxisd(angle, s.misalignment / angle) * th.nominal_direction_B).normalized() : th.nominal_direction_B;
    p.thrust_N = s.thrust * (1.0 + s.thrust_error);
    if (s.isp && s.exhaust_velocity) e.node.child("exhaust_velocity").fail("one of isp and exhaust_velocity", "both");
    std::optional<double> isp = s.isp;
    if (!s.propellant.empty()) {
      try {
        const act::PropellantPreset pre = act::propellant_preset(s.propellant);
        if (!s.isp && !s.exhaust_velocity) isp = pre.isp_nominal_s;
      } catch (const std::invalid_argument& err) {
        e.node.child("propellant").fail("a propellant of book §1.10", err.what());
      }
    }
    if (!isp && !s.exhaust_velocity) e.node.fail("an `isp` [s], an `exhaust_velocity` [m/s] or a `propellant`", "none of them");
    p.isp_gravity_m_s2 = s.isp_g;
    p.isp_s = isp ? *isp : act::isp_seconds_from_exhaust_velocity(*s.exhaust_velocity, s.isp_g);
    p.opening_delay_s = s.opening_delay;
    p.closing_delay_s = s.closing_delay;
    p.min_on_s = s.min_on;
    p.max_on_s = s.max_on;
    if (s.max_on > 0 && s.max_on < s.min_on) e.node.child("max_on").fail("max_on >= min_on (or 0: no limit)", format_number(s.max_on) + " s");
    const auto ti = tank_index.find(s.tank);
    if (ti == tank_index.end()) {
      std::vector<std::string> names;
      for (const auto& [n, i] : tank_index) names.push_back(n);
      const auto hint = closest_match(s.tank, names);
      e.node.child("tank").fail("the name of a propellant_tank in `actuators`" + (hint ? " (did you mean '" + *hint + "'?)" : std::string()),
                                "'" + s.tank + "'");
    }
    th.tank = ti->second;
    th.command_kind = s.command_kind == "on_time" ? sc::ThrusterCommandKind::OnTime : sc::ThrusterCommandKind::Level;
    th.fire_when = s.fire_when == "negative" ? -1 : 1;
    th.failure.mode = s.failure.mode == "off" ? sc::ThrusterFailureMode::Off
                      : s.failure.mode == "stuck_on" ? sc::ThrusterFailureMode::StuckOn
                                                     : sc::ThrusterFailureMode::None;
    th.failure.time_s = s.failure.time;
    th.ramp = thruster_ramp_of(s.ramp, s.name, e.node);
    try {
      act::validate(p);
    } catch (const std::invalid_argument& err) {
      e.node.fail("consistent thruster parameters", err.what());
    }
    m.thrusters.push_back(th);
    thruster_specs.push_back(s);
    thruster_nodes.push_back(e.node);
  }

  // magnetorquers (issue 16): coils from the list (or three on the body axes), limits from the coil,
  // the magnetorquer's max_dipole or a preset, checked by the model's validate()
  std::vector<MagnetorquerSpec> magnetorquer_specs;
  for (const Element& e : magnetorquer_elements) {
    const MagnetorquerSpec s = magnetorquer_table().read(e.node);
    as.declare_name(s.name, e.node);
    if (!s.preset.empty() && s.max_dipole) e.node.child("max_dipole").fail("one of preset and max_dipole", "both");
    sc::MagnetorquerComponent q;
    q.name = s.name;
    q.coils.residual_dipole_B_Am2 = s.residual;
    std::vector<CoilSpec> coils = s.coils;
    const bool listed = !coils.empty();
    if (!listed) {
      for (int i = 0; i < 3; ++i) {
        CoilSpec c;
        c.name = std::string(1, "xyz"[i]);
        c.axis = Eigen::Vector3d::Unit(i);
        coils.push_back(c);
      }
    }
    for (std::size_t i = 0; i < coils.size(); ++i) {
      const CoilSpec& c = coils[i];
      const Node where = listed ? e.node.child("coils").elements()[i] : e.node;
      const std::string preset = c.preset.empty() ? s.preset : c.preset;
      act::MagnetorquerCoil coil;
      if (!preset.empty()) {
        try {
          coil = act::magnetorquer_preset(preset, c.axis);
        } catch (const std::invalid_argument&) {
          (c.preset.empty() ? e.node : where).child("preset").fail("a preset (" + magnetorquer_preset_choices() + ")", "'" + preset + "'");
        }
      }
      coil.name = !c.name.empty() ? c.name : "c" + std::to_string(i);
      if (!(c.axis.norm() > 0)) where.child("axis").fail("a non-zero vector");
      coil.axis_B = c.axis;
      if (c.max_dipole) {
        coil.max_dipole_Am2 = *c.max_dipole;
      } else if (preset.empty()) {
        if (!s.max_dipole) (listed ? where : e.node).fail("a `max_dipole` [A m^2] or a `preset` for every coil", "neither");
        coil.max_dipole_Am2 = *s.max_dipole;
      }
      coil.max_power_W = c.max_power.value_or(s.max_power);
      q.coils.coils.push_back(coil);
    }
    q.command_kind = s.command_kind == "per_coil" ? sc::MagnetorquerCommandKind::PerCoil : sc::MagnetorquerCommandKind::DipoleB;
    try {
      act::validate(q.coils);
    } catch (const std::invalid_argument& err) {
      e.node.fail("consistent magnetorquer coils", err.what());
    }
    m.magnetorquers.push_back(q);
    magnetorquer_specs.push_back(s);
  }

  // CMGs (issue 15): G and the rate limit from the keys or the gyrodyne preset, the axes checked by
  // the model's validate() (unit within 1e-6 is normalised here; g_ref perpendicular to h)
  std::vector<CmgSpec> cmg_specs;
  std::map<std::string, std::size_t> cmg_index;
  // CMGs listed one by one or expanded from a cmg_cluster; cmg_nodes[k] is where member k was written
  std::vector<std::pair<CmgSpec, Element>> cmg_members;
  for (const Element& e : cmg_elements) {
    if (e.type == "cmg") {
      cmg_members.push_back({cmg_table().read(e.node), e});
      continue;
    }
    const CmgClusterSpec cl = cmg_cluster_table().read(e.node);
    as.declare_name(cl.name, e.node);
    const control::CmgCluster preset = control::named_cmg_cluster(cl.layout, cl.momentum, cl.rate_limit.value_or(act::CmgParams{}.gimbal_rate_limit_rad_s));
    const auto n = static_cast<std::size_t>(preset.size());
    if (!cl.initial_angles.empty() && cl.initial_angles.size() != n)
      e.node.child("initial_angles").fail("one angle per member (" + std::to_string(n) + " for " + cl.layout + ")", std::to_string(cl.initial_angles.size()));
    if (cl.command.signal.find('[') != std::string::npos)
      cl.command.node->fail("a signal of " + std::to_string(n) + " values without an index (member i reads its i-th value)", "'" + cl.command.signal + "'");
    for (std::size_t i = 0; i < n; ++i) {
      CmgSpec s;
      s.name = cl.name + "_" + std::to_string(i + 1);
      s.momentum = cl.momentum;
      s.rate_limit = cl.rate_limit;
      s.gimbal_axis = preset.gimbal_axes_B.col(static_cast<Eigen::Index>(i));
      s.spin_ref = preset.spin_refs_B.col(static_cast<Eigen::Index>(i));
      s.initial_angle = cl.initial_angles.empty() ? 0.0 : cl.initial_angles[i];
      s.command = cl.command;
      if (!cl.command.signal.empty()) s.command.signal = cl.command.signal + "[" + std::to_string(i) + "]";
      cmg_members.push_back({s, e});
    }
  }
  std::vector<Node> cmg_nodes;
  for (const auto& [s, e] : cmg_members) {
    as.declare_name(s.name, e.node);
    sc::CmgComponent c;
    c.name = s.name;
    if (!s.preset.empty()) {
      if (s.preset != "gyrodyne") e.node.child("preset").fail("a preset (gyrodyne)", "'" + s.preset + "'");
      c.params = act::gyrodyne_preset();
    } else if (!s.momentum && !(s.rotor.inertia > 0)) {
      e.node.fail("a `momentum` (or preset: gyrodyne)", "neither");
    }
    if (s.rotor.inertia > 0 && !s.momentum && s.preset.empty()) c.params.momentum_Nms = s.rotor.inertia * std::abs(s.rotor.speed_reference);  // issue 15
    if (s.momentum) c.params.momentum_Nms = *s.momentum;
    if (s.rate_limit) c.params.gimbal_rate_limit_rad_s = *s.rate_limit;
    if (!(s.gimbal_axis.norm() > 0)) e.node.child("gimbal_axis").fail("a non-zero vector");
    if (!(s.spin_ref.norm() > 0)) e.node.child("spin_ref").fail("a non-zero vector");
    c.params.gimbal_axis_B = s.gimbal_axis.normalized();
    c.params.spin_ref_B = s.spin_ref.normalized();
    if (std::abs(c.params.gimbal_axis_B.dot(c.params.spin_ref_B)) > 1e-9)
      e.node.child("spin_ref").fail("a direction perpendicular to gimbal_axis",
                                    "an angle of " + format_number(std::acos(std::clamp(c.params.gimbal_axis_B.dot(c.params.spin_ref_B), -1.0, 1.0)) * 180.0 / 3.14159265358979323846) + " deg");
    c.initial_angle_rad = s.initial_angle;
    // ---- gimbal dynamics and failures (issue 15)
    c.params.gimbal_inertia_kgm2 = s.gimbal_inertia;
    c.drive = s.drive.model == "rate_loop" ? sc::CmgDriveModel::RateLoop : s.drive.model == "book" ? sc::CmgDriveModel::Book : sc::CmgDriveModel::Ideal;
    c.rate_loop_s = s.drive.time_constant;
    c.drive_params = {s.drive.T2, s.drive.T3, s.drive.k, s.drive.z_max, s.drive.d1, s.drive.h, s.drive.d2, s.drive.rho, s.drive.backlash};
    if (c.drive != sc::CmgDriveModel::Ideal && !(s.gimbal_inertia > 0))
      e.node.child("drive").fail("a gimbal_inertia > 0 with drive model " + s.drive.model);
    if (c.drive == sc::CmgDriveModel::Ideal && s.gimbal_inertia > 0)
      e.node.child("gimbal_inertia").fail("a drive model (rate_loop or book) with a gimbal inertia");
    c.failure.mode = s.failure.mode == "stop" ? sc::CmgFailureMode::Stop : s.failure.mode == "free_wheel" ? sc::CmgFailureMode::FreeWheel : sc::CmgFailureMode::None;
    if (s.failure.mode == "rotor_loss") {  // ---- VSCMG null motion and failures (review)
      c.failure.mode = sc::CmgFailureMode::RotorLoss;
      if (!(s.rotor.inertia > 0)) e.node.child("failure").child("mode").fail("a rotor (rotor.inertia > 0) for mode: rotor_loss", "a constant-speed CMG");
    }
    if (c.failure.mode == sc::CmgFailureMode::FreeWheel && c.drive == sc::CmgDriveModel::Ideal)
      e.node.child("failure").fail("a gimbal_inertia and a drive model (rate_loop or book) for mode: free_wheel");
    c.failure.time_s = s.failure.time;
    c.failure.brake_coeff = s.failure.brake;
    c.failure.brake_activation_rad_s = s.failure.brake_activation;
    c.rotor = {s.rotor.inertia, s.rotor.initial_speed, s.rotor.speed_reference, s.rotor.gain, s.rotor.max_torque};
    if (s.rotor.inertia > 0 && !(s.rotor.max_torque > 0)) e.node.child("rotor").fail("a max_torque > 0 with a rotor inertia");
    if (s.rotor.inertia > 0 && !(c.params.momentum_Nms > 0))
      e.node.child("rotor").fail("a nonzero speed_reference (or a `momentum`): the nominal G of the steering laws");
    // ---- double gimbal (issue 15, G29)
    if (s.inner_gimbal.axis.norm() > 0) {
      c.inner.present = true;
      c.inner.axis0_B = s.inner_gimbal.axis.normalized();
      c.inner.initial_angle_rad = s.inner_gimbal.initial_angle;
      if (std::abs(c.inner.axis0_B.dot(c.params.gimbal_axis_B)) > 1e-9 || std::abs(c.inner.axis0_B.dot(c.params.spin_ref_B)) > 1e-9)
        e.node.child("inner_gimbal").child("axis").fail("a direction perpendicular to gimbal_axis and spin_ref");
      // ---- DGCMG drives and failures (review): rate_loop and stop on either gimbal (the model checks the numbers again)
      const Node ig = e.node.child("inner_gimbal");
      const CmgInnerGimbalSpec& is = s.inner_gimbal;
      if (s.rotor.inertia > 0) e.node.child("rotor").fail("no rotor with a double gimbal (a constant G)");
      if (c.drive == sc::CmgDriveModel::Book)
        e.node.child("drive").child("model").fail("ideal or rate_loop with an inner_gimbal (the book gives no double-gimbal drive data, docs/cmg.md)", "book");
      if (c.failure.mode == sc::CmgFailureMode::FreeWheel) e.node.child("failure").child("mode").fail("none or stop with an inner_gimbal", "free_wheel");
      if (is.drive.model == "book")
        ig.child("drive").child("model").fail("ideal or rate_loop for an inner gimbal (the book gives no double-gimbal drive data, docs/cmg.md)", "book");
      c.inner.drive = is.drive.model == "rate_loop" ? sc::CmgDriveModel::RateLoop : sc::CmgDriveModel::Ideal;
      c.inner.rate_loop_s = is.drive.time_constant;
      c.inner.inertia_kgm2 = is.gimbal_inertia;
      if (c.inner.drive == sc::CmgDriveModel::RateLoop && !(is.gimbal_inertia > 0))
        ig.child("drive").fail("a gimbal_inertia > 0 in inner_gimbal (I_i, the inner gimbal with the rotor about its axis) with drive model rate_loop");
      if (c.inner.drive == sc::CmgDriveModel::Ideal && is.gimbal_inertia > 0)
        ig.child("gimbal_inertia").fail("drive: {model: rate_loop} in inner_gimbal with a gimbal inertia");
      if (is.failure.mode == "free_wheel") ig.child("failure").child("mode").fail("none or stop for an inner gimbal", "free_wheel");
      if (is.failure.brake != 0 || is.failure.brake_activation != 0)
        ig.child("failure").child(is.failure.brake != 0 ? "brake" : "brake_activation").fail("no brake for an inner gimbal (free_wheel only, not offered)");
      c.inner.failure.mode = is.failure.mode == "stop" ? sc::CmgFailureMode::Stop : sc::CmgFailureMode::None;
      c.inner.failure.time_s = is.failure.time;
    }
    // ---- rotor suspension (issue 15, G17/G18): the model's validate_cmg_suspension checks the numbers again
    if (s.suspension.model != "rigid") {
      const Node sn = e.node.child("suspension");
      const CmgSuspensionSpec& sp = s.suspension;
      auto& su = c.suspension;
      const bool elastic = sp.model == "elastic";
      su.model = elastic ? sc::CmgComponent::SuspensionModel::Elastic : sc::CmgComponent::SuspensionModel::EmBearing;
      if (!sp.stiffness) sn.fail("a `stiffness` (N m/rad) for model " + sp.model);
      su.stiffness_Nm_rad = *sp.stiffness;
      if (elastic && !sp.transverse_inertia) sn.fail("a `transverse_inertia` (the rotor's I3, kg m^2) for model elastic");
      if (!elastic && sp.transverse_inertia) sn.child("transverse_inertia").fail("no transverse_inertia for model em_bearing (its model (5.2) takes I3 -> 0)");
      if (!elastic && sp.damping != 0) sn.child("damping").fail("no damping for model em_bearing (its regulator W damps)");
      if (elastic && (sp.derivative_time != 0 || sp.integral_time != 0))
        sn.child(sp.derivative_time != 0 ? "derivative_time" : "integral_time").fail("no regulator time for model elastic (em_bearing only)");
      if (!elastic && !sp.initial_tilt_rate.empty()) sn.child("initial_tilt_rate").fail("no initial_tilt_rate for model em_bearing (no tilt-rate state)");
      su.transverse_inertia_kgm2 = sp.transverse_inertia.value_or(0.0);
      su.damping_Nms_rad = sp.damping;
      su.bearing.T_s = sp.derivative_time;
      su.bearing.T0_s = sp.integral_time;
      if (!sp.initial_tilt.empty() && sp.initial_tilt.size() != 2) sn.child("initial_tilt").fail("two angles [alpha1, alpha2]", std::to_string(sp.initial_tilt.size()) + " values");
      if (!sp.initial_tilt_rate.empty() && sp.initial_tilt_rate.size() != 2)
        sn.child("initial_tilt_rate").fail("two rates [alpha1', alpha2']", std::to_string(sp.initial_tilt_rate.size()) + " values");
      for (std::size_t j = 0; j < 2; ++j) {
        if (!sp.initial_tilt.empty()) su.initial_tilt_rad[j] = sp.initial_tilt[j];
        if (!sp.initial_tilt_rate.empty()) su.initial_tilt_rate_rad_s[j] = sp.initial_tilt_rate[j];
      }
      if (c.inner.present) sn.fail("a single-gimbal CMG (no inner_gimbal) for a suspended rotor");
      if (s.rotor.inertia > 0) sn.fail("a constant-speed rotor (no `rotor` section) for a suspended rotor");
    } else if (e.node.find("suspension")) {
      const CmgSuspensionSpec& sp = s.suspension;
      if (sp.stiffness || sp.transverse_inertia || sp.damping != 0 || sp.derivative_time != 0 || sp.integral_time != 0 || !sp.initial_tilt.empty() ||
          !sp.initial_tilt_rate.empty())
        e.node.child("suspension").fail("model: elastic or em_bearing with suspension parameters", "model rigid");
    }
    cmg_index[s.name] = m.cmgs.size();
    m.cmgs.push_back(c);
    cmg_specs.push_back(s);
    cmg_nodes.push_back(e.node);
  }
  const std::size_t n_cmgs = m.cmgs.size();

  // ---- solar arrays (issue 16): the drive's parameters; the model's validate() checks the rest
  std::vector<SolarArraySpec> array_specs;
  std::map<std::string, std::size_t> array_index;
  for (const Element& e : array_elements) {
    const SolarArraySpec s = solar_array_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::SolarArrayComponent c;
    c.name = s.name;
    auto& p = c.params;
    if (!(s.hinge_axis.norm() > 0)) e.node.child("hinge_axis").fail("a non-zero vector");
    if (!(s.normal.norm() > 0)) e.node.child("normal").fail("a non-zero vector");
    p.array.hinge_axis_B = s.hinge_axis.normalized();
    if (std::abs(p.array.hinge_axis_B.dot(s.normal.normalized())) > 1e-9) e.node.child("normal").fail("a direction perpendicular to hinge_axis");
    c.mount = {p.array.hinge_axis_B, s.normal.normalized()};
    p.array.hinge_point_B = s.hinge_point;
    p.array.mass_kg = s.mass;
    if (p.array.hinge_axis_B.cross(s.cm_offset).norm() > 1e-9 * std::max(1.0, s.cm_offset.norm()))
      e.node.child("cm_offset").fail("an offset along hinge_axis (the assembly models arrays whose centre of mass is on the hinge line)");
    p.array.cm_offset_A = s.cm_offset;
    p.array.inertia_cm_A << s.moments.x(), s.products.x(), s.products.y(), s.products.x(), s.moments.y(), s.products.z(), s.products.y(),
        s.products.z(), s.moments.z();
    p.gear.ratio = s.gear_ratio;
    p.gear.output_reverses = s.output_reverses;
    p.gear.stiffness_Nm_rad = s.stiffness;
    p.gear.damping_Nms_rad = s.damping;
    p.gear.backlash_rad = s.backlash;
    p.rotor_inertia_kgm2 = s.rotor_inertia;
    p.shaft_flywheel_inertia_kgm2 = s.shaft_flywheel;
    try {
      if (s.compensate) {
        if (s.shaft_flywheel > 0) e.node.child("shaft_flywheel_inertia").fail("no shaft_flywheel_inertia with compensating_shaft_flywheel: true");
        p.shaft_flywheel_inertia_kgm2 = act::shaft_flywheel_for_compensation(act::array_inertia_about_hinge_axis(p.array), s.gear_ratio, s.rotor_inertia);
      }
    } catch (const std::invalid_argument& err) {
      e.node.child("compensating_shaft_flywheel").fail("a rotor lighter than J_a/i and a valid array", err.what());
    }
    p.flywheel_inertia_kgm2 = s.flywheel;
    p.hinge_viscous_Nms_rad = s.hinge_friction;
    p.motor_viscous_Nms_rad = s.motor_friction;
    p.flywheel_viscous_Nms_rad = s.flywheel_friction;
    if (s.drum) {
      if (!(s.drum->max_angle > s.drum->min_angle)) e.node.child("cable_drum").child("max_angle").fail("max_angle > min_angle");
      p.drum = {true, s.drum->min_angle, s.drum->max_angle, s.drum->stop_stiffness, s.drum->stop_damping, s.drum->limit_switch, s.drum->switch_margin};
      if (s.drum->limit_switch && !(2 * s.drum->switch_margin < s.drum->max_angle - s.drum->min_angle))
        e.node.child("cable_drum").child("switch_margin").fail("switch_margin < half the travel");
    }
    c.command_kind = s.command_kind == "motor_torque" ? sc::SolarArrayCommandKind::MotorTorque : sc::SolarArrayCommandKind::Rate;
    if (c.command_kind == sc::SolarArrayCommandKind::Rate && !(s.rate_loop_gain > 0))
      e.node.child("rate_loop_gain").fail("a rate_loop_gain > 0 for command_kind rate");
    c.rate_loop_gain_Nm_s = s.rate_loop_gain;
    if (s.max_motor_torque) c.max_motor_torque_Nm = *s.max_motor_torque;
    if (s.flywheel_gain > 0 && s.flywheel == 0) e.node.child("flywheel_gain").fail("a flywheel_inertia > 0 with flywheel_gain");
    c.flywheel_gain_per_s = s.flywheel_gain;
    c.initial_angle_rad = s.initial_angle;
    c.area_m2 = s.area;
    c.specific_power_W_m2 = s.specific_power;
    try {
      act::validate(p);
    } catch (const std::invalid_argument& err) {
      e.node.fail("consistent solar-array parameters", err.what());
    }
    array_index[s.name] = m.solar_arrays.size();
    m.solar_arrays.push_back(c);
    array_specs.push_back(s);
  }
  const std::size_t n_arrays = m.solar_arrays.size();

  m.sensors.seed = static_cast<std::uint64_t>(extra.seed);
  const double initial_altitude_m = out.orbit.r_I.norm() - m.base.environment.body.radius_m;
  for (std::size_t i_sensor = 0; i_sensor < sensors.size(); ++i_sensor) {
    const Element& e = sensors[i_sensor];
    if (e.type != "truth") {
      read_model_sensor(e, static_cast<std::uint32_t>(i_sensor), m, as, wheel_index, initial_altitude_m);
      continue;
    }
    const TruthSpec s = truth_table().read(e.node);
    as.declare_name(s.name, e.node);
    sc::TruthSensor t;
    t.name = s.name;
    t.every_ticks = as.every_ticks(s.period, e.node);
    t.q_BI = as.add_slot(s.name, "q_BI", "1", "BI", 4, -1);
    t.w_B = as.add_slot(s.name, "w_B", "rad/s", "B", 3, -1);
    t.r_I = as.add_slot(s.name, "r_I", "m", "I", 3, -1);
    t.v_I = as.add_slot(s.name, "v_I", "m/s", "I", 3, -1);
    t.sun_B = as.add_slot(s.name, "sun_B", "1", "B", 3, -1);
    t.B_B = as.add_slot(s.name, "B_B", "T", "B", 3, -1);
    if (n_wheels > 0) t.wheel_speed = as.add_slot(s.name, "wheel_speed", "rad/s", "", n_wheels, -1);
    t.h_wheels_B = as.add_slot(s.name, "h_wheels_B", "N m s", "B", 3, -1);
    if (n_cmgs > 0) {
      t.cmg_angles = as.add_slot(s.name, "cmg_angles", "rad", "", n_cmgs, -1);
      t.h_cmg_B = as.add_slot(s.name, "h_cmg_B", "N m s", "B", 3, -1);
      // ---- DGCMG / VSCMG steering (issue 15)
      bool any_inner = false, any_rotor = false;
      for (const sc::CmgComponent& c : m.cmgs) any_inner = any_inner || c.inner.present, any_rotor = any_rotor || c.rotor.inertia_kgm2 > 0;
      if (any_inner) t.cmg_inner_angles = as.add_slot(s.name, "cmg_inner_angles", "rad", "", n_cmgs, -1);
      if (any_rotor) t.cmg_rotor_speeds = as.add_slot(s.name, "cmg_rotor_speeds", "rad/s", "", n_cmgs, -1);
    }
    if (n_arrays > 0) {  // issue 16
      t.array_angles = as.add_slot(s.name, "array_angles", "rad", "", n_arrays, -1);
      t.array_rates = as.add_slot(s.name, "array_rates", "rad/s", "", n_arrays, -1);
    }
    m.truth_sensors.push_back(t);
  }

  // modules: outputs first (in list order), so that wiring can see every slot and its producer
  std::vector<AttitudePdSpec> pd_specs;
  std::vector<AxisPdSpec> axis_specs;
  std::vector<TachoSpec> tacho_specs;
  std::vector<DistSpec> dist_specs;
  std::vector<MekfSpec> mekf_specs;
  std::vector<AllocSpec> alloc_specs;
  std::vector<CurveSpec> curve_specs;
  std::vector<BdotSpec> bdot_specs;
  std::vector<MagUnloadSpec> unload_specs;
  std::vector<JetUnloadSpec> jet_unload_specs;
  std::vector<MeteorSpec> meteor_specs;
  std::vector<CmgSteeringSpec> steer_specs;
  std::vector<ThreeMagnetSpec> three_magnet_specs;     // issue 16
  std::vector<GravityUnloadSpec> gravity_unload_specs;
  std::vector<AcquisitionSpec> acquisition_specs;  // issue 13
  std::vector<ArrayTrackingSpec> track_specs;
  std::vector<AxisSelectSpec> select_specs;  // ---- axis hand-over (issue 16, F18)
  std::vector<RelaySpec> relay_specs;
  const Mat3& J = m.base.rigid.J_B;
  int order = 0;
  std::vector<int> orders;
  for (const Element& e : fsw) {
    const int my_order = e.type == "relay" ? -1 : order++;
    orders.push_back(my_order);
    if (e.type == "attitude_pd") {
      const AttitudePdSpec s = attitude_pd_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::AttitudePdModule pd;
      pd.name = s.name;
      pd.every_ticks = as.every_ticks(s.period, e.node);
      pd.reference = reference_of(s.reference);
      pd.C_TR = math::dcm_from_angles(math::kSeq123, s.target);
      if (s.nu) {
        for (int i = 0; i < 3; ++i) {  // the book's single-axis design per body axis (digest A2, k_M = 1)
          const control::PdGains g = control::pd_gains_from_spec(J(i, i), 1.0, *s.nu, *s.xi);
          pd.kp[i] = g.k1_per_rad;
          pd.kd[i] = g.k2_s_per_rad;
        }
      } else {
        pd.kp = *s.kp;
        pd.kd = *s.kd;
      }
      pd.gyroscopic_compensation = s.gyro;
      if (s.slew) {
        pd.slew = true;
        pd.slew_axis_T = s.slew->axis;
        pd.slew_start_s = s.slew->start;
        pd.slew_profile = slew_profile_of(*s.slew);
      }
      // The feed-forward J eps of a slew acts on the body with its wheels free: the rotors' axial
      // inertia turns with the wheels, not with the body (J counts them as locked).
      pd.J_B = J;
      for (const sc::WheelComponent& w : m.wheels) pd.J_B -= w.params.inertia_kgm2 * w.params.axis_B * w.params.axis_B.transpose();
      pd.out_torque_B = as.add_slot(s.name, "torque_B", "N m", "B", 3, my_order);
      pd.out_error_B = as.add_slot(s.name, "error_B", "rad", "B", 3, my_order);
      pd.out_rate_error_B = as.add_slot(s.name, "rate_error_B", "rad/s", "B", 3, my_order);
      m.schedule.push_back({sc::ModuleType::AttitudePd, m.attitude_pds.size()});
      m.attitude_pds.push_back(pd);
      pd_specs.push_back(s);
    } else if (e.type == "axis_pd") {
      const AxisPdSpec s = axis_pd_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::AxisPdModule pd;
      pd.name = s.name;
      pd.every_ticks = as.every_ticks(s.period, e.node);
      pd.reference = reference_of(s.reference);
      pd.axis = axis_of(s.axis);
      const double I = J(pd.axis, pd.axis);
      if (s.nu) {
        const control::PdGains g = control::pd_gains_from_spec(I, 1.0, *s.nu, *s.xi);  // digest A2 step 3 with k_M = 1
        pd.k1 = g.k1_per_rad;
        pd.k2 = g.k2_s_per_rad;
      } else {
        pd.k1 = *s.k1;
        pd.k2 = *s.k2;
      }
      pd.commanded_angle_rad = s.commanded;
      pd.step_time_s = s.step_time;
      pd.out_torque = as.add_slot(s.name, "torque", "N m", "", 1, my_order);
      pd.out_torque_B = as.add_slot(s.name, "torque_B", "N m", "B", 3, my_order);
      pd.out_angle = as.add_slot(s.name, "angle", "rad", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::AxisPd, m.axis_pds.size()});
      m.axis_pds.push_back(pd);
      axis_specs.push_back(s);
    } else if (e.type == "tachometric") {
      const TachoSpec s = tacho_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::TachometricModule tm;
      tm.name = s.name;
      tm.every_ticks = as.every_ticks(s.period, e.node);
      tm.reference = reference_of(s.reference);
      tm.axis = axis_of(s.axis);
      const auto wi = wheel_index.find(s.wheel);
      if (wi == wheel_index.end()) e.node.child("wheel").fail("the name of a reaction wheel in `actuators`", "'" + s.wheel + "'");
      if (s.v) {
        // book §4.5.3 triple root (digest §2.7, corrected)
        const control::TachoGains g = control::tacho_gains_triple_root(J(tm.axis, tm.axis), m.wheels[wi->second].params.inertia_kgm2, *s.v);
        tm.k = g.k_Nm_per_rad;
        tm.T_s = g.T_s;
        tm.R_s = g.R_s;
      } else {
        tm.k = *s.k;
        tm.T_s = *s.T;
        tm.R_s = *s.R;
      }
      tm.out_torque = as.add_slot(s.name, "torque", "N m", "", 1, my_order);
      tm.out_angle = as.add_slot(s.name, "angle", "rad", "", 1, my_order);
      tm.out_integral = as.add_slot(s.name, "integral", "rad s", "", 1, my_order);
      tm.out_torque_B = as.add_slot(s.name, "torque_B", "N m", "B", 3, my_order);  // ---- hand-over inputs (review)
      if (s.hold_mode == "bumpless") tm.hold_mode = sc::TachometricModule::HoldMode::Bumpless;  // ---- bumpless hand-back (review)
      m.schedule.push_back({sc::ModuleType::Tachometric, m.tachometrics.size()});
      m.tachometrics.push_back(tm);
      tacho_specs.push_back(s);
    } else if (e.type == "wheel_distribution") {
      const DistSpec s = dist_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::DistributionModule d;
      d.name = s.name;
      d.every_ticks = as.every_ticks(s.period, e.node);
      Eigen::MatrixXd A(3, static_cast<Eigen::Index>(s.wheels.size()));
      d.limit_Nm.resize(static_cast<Eigen::Index>(s.wheels.size()));
      std::set<std::string> seen;
      for (std::size_t i = 0; i < s.wheels.size(); ++i) {
        const auto wi = wheel_index.find(s.wheels[i]);
        const Node wn = e.node.child("wheels").elements()[i];
        if (wi == wheel_index.end()) wn.fail("the name of a reaction wheel in `actuators`", "'" + s.wheels[i] + "'");
        if (!seen.insert(s.wheels[i]).second) wn.fail("each wheel once", "'" + s.wheels[i] + "' twice");
        const auto& p = m.wheels[wi->second].params;
        A.col(static_cast<Eigen::Index>(i)) = p.axis_B;
        d.limit_Nm[static_cast<Eigen::Index>(i)] = p.drive.max_torque_Nm / p.drive.gain;
      }
      const Mat3 AAt = A * A.transpose();
      if (std::abs(AAt.determinant()) < 1e-9)
        e.node.child("wheels").fail("wheels whose axes span all three body axes", "axes of rank < 3");
      d.A = A;
      d.pinv = A.transpose() * AAt.inverse();
      d.wheel_count = s.wheels.size();
      for (const std::string& wn : s.wheels) d.wheels.push_back(wheel_index.at(wn));
      d.momentum_limits = s.momentum_limits;
      d.null_gain_per_s = s.null_motion.gain;
      d.target_speed_rad_s = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.wheels.size()));
      if (d.null_gain_per_s > 0.0) {
        if (s.null_motion.target_speeds.size() != s.wheels.size())
          e.node.child("null_motion").child("target_speeds").fail("one target speed per listed wheel (" + std::to_string(s.wheels.size()) + ")",
                                                                  std::to_string(s.null_motion.target_speeds.size()) + " values");
        for (std::size_t i = 0; i < s.wheels.size(); ++i) d.target_speed_rad_s[static_cast<Eigen::Index>(i)] = s.null_motion.target_speeds[i];
      }
      if (!s.wheel_speeds.signal.empty()) {
        for (std::size_t i = 0; i < s.wheels.size(); ++i) {
          if (!std::isfinite(m.wheels[d.wheels[i]].params.max_speed_rad_s))
            e.node.child("wheels").elements()[i].fail("a wheel with a max_speed or max_momentum (wheel_speeds: the envelope and the limits need it)",
                                                      "'" + s.wheels[i] + "' without one");
        }
      }
      if ((d.momentum_limits || d.null_gain_per_s > 0.0) && s.wheel_speeds.signal.empty())
        e.node.fail("`wheel_speeds` wired (momentum_limits and null_motion read the wheel speeds)", "no wheel_speeds");
      d.out_wheel_torque = as.add_slot(s.name, "wheel_torque", "N m", "", s.wheels.size(), my_order);
      if (!s.wheel_speeds.signal.empty()) d.out_envelope_margin = as.add_slot(s.name, "envelope_margin", "N m s", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::Distribution, m.distributions.size()});
      m.distributions.push_back(d);
      dist_specs.push_back(s);
    } else if (e.type == "command_profile") {
      const ProfileSpec s = profile_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::CommandProfileModule cp;
      cp.name = s.name;
      cp.every_ticks = as.every_ticks(s.period, e.node);
      cp.initial = s.initial;
      cp.final = s.final.value_or(s.initial);
      cp.step_time_s = s.step_time;
      if (s.step_times.size() != s.step_values.size())
        e.node.child(s.step_times.empty() ? "step_values" : "step_times")
            .fail("as many step_values as step_times", std::to_string(s.step_times.size()) + " times, " + std::to_string(s.step_values.size()) + " values");
      for (std::size_t i = 0; i < s.step_times.size(); ++i) {
        const double before = i == 0 ? s.step_time : s.step_times[i - 1];
        if (!(s.step_times[i] > before))
          e.node.child("step_times").elements()[i].fail("a time after " + format_number(before) + " s (after step_time and the previous step)",
                                                        format_number(s.step_times[i]) + " s");
        cp.steps.emplace_back(s.step_times[i], s.step_values[i]);
      }
      cp.out_value = as.add_slot(s.name, "value", s.unit, "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::CommandProfile, m.command_profiles.size()});
      m.command_profiles.push_back(cp);
    } else if (e.type == "switching_curve") {
      const CurveSpec s = curve_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::SwitchingCurveModule sw;
      sw.name = s.name;
      sw.every_ticks = as.every_ticks(s.period, e.node);
      sw.reference = reference_of(s.reference);
      sw.axis = axis_of(s.axis);
      double J_axis = J(sw.axis, sw.axis);
      for (const sc::WheelComponent& w : m.wheels) J_axis -= w.params.inertia_kgm2 * w.params.axis_B[sw.axis] * w.params.axis_B[sw.axis];
      sw.law.accel_rad_s2 = s.acceleration ? *s.acceleration : *s.torque / J_axis;
      sw.law.target_rad = s.target;
      sw.law.angle_deadband_rad = s.angle_deadband;
      sw.law.rate_deadband_rad_s = s.rate_deadband;
      sw.step_time_s = s.step_time;
      sw.out_state = as.add_slot(s.name, "state", "1", "", 1, my_order);
      sw.out_curve = as.add_slot(s.name, "curve", "rad", "", 1, my_order);
      sw.out_angle = as.add_slot(s.name, "angle", "rad", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::SwitchingCurve, m.switching_curves.size()});
      m.switching_curves.push_back(sw);
      curve_specs.push_back(s);
    } else if (e.type == "thruster_allocation") {
      const AllocSpec s = alloc_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::ThrusterAllocationModule al;
      al.name = s.name;
      al.every_ticks = as.every_ticks(s.period, e.node);
      std::vector<act::ThrusterGeometry> set;
      std::set<std::string> seen;
      double min_on = 0.0;
      for (std::size_t i = 0; i < s.thrusters.size(); ++i) {
        const Node tn = e.node.child("thrusters").elements()[i];
        std::size_t idx = m.thrusters.size();
        for (std::size_t j = 0; j < m.thrusters.size(); ++j)
          if (m.thrusters[j].params.name == s.thrusters[i]) idx = j;
        if (idx == m.thrusters.size()) tn.fail("the name of a thruster in `actuators`", "'" + s.thrusters[i] + "'");
        if (!seen.insert(s.thrusters[i]).second) tn.fail("each thruster once", "'" + s.thrusters[i] + "' twice");
        const sc::ThrusterComponent& th = m.thrusters[idx];
        if (th.command_kind != sc::ThrusterCommandKind::OnTime)
          tn.fail("a thruster with command_kind: on_time (it reads its on-time from this module)", "'" + s.thrusters[i] + "'");
        set.push_back({th.params.name, th.params.position_B, th.nominal_direction_B, th.nominal_thrust_N});
        min_on = std::max(min_on, th.params.min_on_s);
        al.thrusters.push_back(idx);
      }
      if (set.size() > static_cast<std::size_t>(control::kMaxThrusters))
        e.node.child("thrusters").fail("at most " + std::to_string(control::kMaxThrusters) + " thrusters", std::to_string(set.size()));
      try {
        al.problem = control::make_allocation_problem(set, Vec3::Zero(), s.force_free ? control::AllocationAxes::TorqueAndForce
                                                                                        : control::AllocationAxes::Torque);
        control::validate_allocation_problem(al.problem);
      } catch (const std::invalid_argument& err) {
        e.node.child("thrusters").fail("thrusters that make an allocation problem", err.what());
      }
      al.pwm.period_s = al.every_ticks * m.base_period_s;
      al.pwm.min_on_time_s = min_on;
      al.pwm.max_on_time_s = s.max_on_time.value_or(al.pwm.period_s);
      if (al.pwm.max_on_time_s > al.pwm.period_s * (1 + 1e-12) || al.pwm.max_on_time_s < min_on)
        e.node.child("max_on_time").fail("a time between the thrusters' min_on (" + format_number(min_on) + " s) and the period (" +
                                             format_number(al.pwm.period_s) + " s)",
                                         format_number(al.pwm.max_on_time_s) + " s");
      if (min_on > al.pwm.period_s)
        e.node.child("thrusters").fail("thrusters whose min_on fits in the period (" + format_number(al.pwm.period_s) + " s)", format_number(min_on) + " s");
      al.pwm.rule = s.rule == "round_up" ? control::MinimumImpulseRule::RoundUp : control::MinimumImpulseRule::Drop;
      al.pwm.carry_remainder = s.carry;
      al.out_on_time = as.add_slot(s.name, "on_time", "s", "", set.size(), my_order);
      al.out_thrust = as.add_slot(s.name, "thrust", "N", "", set.size(), my_order);
      al.out_achieved_torque_B = as.add_slot(s.name, "achieved_torque_B", "N m", "B", 3, my_order);
      al.out_error = as.add_slot(s.name, "error", "N m", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::ThrusterAllocation, m.thruster_allocations.size()});
      m.thruster_allocations.push_back(al);
      alloc_specs.push_back(s);
    } else if (e.type == "mekf") {
      MekfSpec s = mekf_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::MekfModule mk;
      mk.name = s.name;
      mk.every_ticks = as.every_ticks(s.period, e.node);
      mk.dt_s = mk.every_ticks * m.base_period_s;
      const models::sensors::RateGyroParams* gyro = nullptr;
      for (const auto& g : m.sensors.rate_gyros)
        if (g.params.name == s.gyro) {
          gyro = &g.params;
          mk.gyro = static_cast<std::size_t>(&g - m.sensors.rate_gyros.data());  // the NEES's true bias (issue 13)
        }
      if (gyro == nullptr) e.node.child("gyro").fail("the name of a rate_gyro in `sensors` (listed before this module)", "'" + s.gyro + "'");
      if (gyro->chain.axes != 3) e.node.child("gyro").fail("a rate gyro with 3 axes", "'" + s.gyro + "' with " + std::to_string(gyro->chain.axes));
      const models::sensors::StarTrackerParams* st = nullptr;
      for (const auto& c : m.sensors.star_trackers)
        if (c.params.name == s.star_tracker) st = &c.params;
      // ---- vector measurements (issue 13): the Sun sensor and the magnetometer it may read
      auto sigma_of = [](const models::sensors::OutputChainParams& c, int n) {  // white noise and quantisation, worst axis
        const double w = c.white_sigma.head(n).maxCoeff(), q = c.lsb.head(n).maxCoeff();
        return std::sqrt(w * w + q * q / 12.0);
      };
      const bool use_sun = !s.sun_sensor.empty(), use_field = !s.magnetometer.empty();
      if (use_sun) {
        const models::sensors::TwoAxisSunSensorParams* ss = nullptr;
        for (const auto& c : m.sensors.sun_two_axis)
          if (c.params.name == s.sun_sensor) ss = &c.params;
        // ---- sun coordinator (issue 13): its sun_B serves as well; R adds its tracking error, taken as
        // uniform within +-track_threshold (the error it enters track with: book L665's 1')
        const models::sensors::SunCoordinatorParams* co = nullptr;
        for (const auto& c : m.sensors.sun_coordinators)
          if (c.params.name == s.sun_sensor) co = &c.params;
        if (ss == nullptr && co == nullptr)
          e.node.child("sun_sensor").fail("the name of a sun_sensor_two_axis or a sun_coordinator in `sensors`", "'" + s.sun_sensor + "'");
        mk.sigma_sun_rad = ss != nullptr ? sigma_of(ss->chain, 2)
                                         : std::sqrt(std::pow(sigma_of(co->chain, 2), 2) + co->track_threshold_rad * co->track_threshold_rad / 3.0);
        if (!(mk.sigma_sun_rad > 0)) e.node.child("sun_sensor").fail("a Sun sensor with noise (the filter's R)", "'" + s.sun_sensor + "' with none");
      }
      if (use_field) {
        const models::sensors::MagnetometerParams* mg = nullptr;
        for (const auto& c : m.sensors.magnetometers)
          if (c.params.name == s.magnetometer) mg = &c.params;
        if (mg == nullptr || mg->chain.axes != 3) e.node.child("magnetometer").fail("the name of a 3-axis magnetometer in `sensors`", "'" + s.magnetometer + "'");
        mk.sigma_field_T = sigma_of(mg->chain, 3);
        if (!(mk.sigma_field_T > 0)) e.node.child("magnetometer").fail("a magnetometer with noise (the filter's R)", "'" + s.magnetometer + "' with none");
      }
      if ((use_sun || use_field) && s.position.signal.empty()) e.node.fail("a `position` input (the orbit position of the onboard Sun and field models) with sun_sensor or magnetometer");
      if (s.star_tracker.empty() && !(use_sun && use_field))
        e.node.child("star_tracker").fail("a star_tracker, or both sun_sensor and magnetometer (the filter starts from TRIAD on them)");
      if (!s.star_tracker.empty() && st == nullptr) e.node.child("star_tracker").fail("the name of a star_tracker in `sensors`", "'" + s.star_tracker + "'");
      if (st != nullptr) {
      // white noise sigma per sample at the gyro's period T is an angle random walk sigma sqrt(T)
      mk.noise.arw_rad_sqrt_s = gyro->chain.white_sigma.maxCoeff() * std::sqrt(gyro->chain.period_s);
      mk.noise.rrw_rad_s_sqrt_s = s.rate_random_walk ? *s.rate_random_walk
                                  : gyro->chain.rw_density.maxCoeff() > 0 ? gyro->chain.rw_density.maxCoeff()
                                                                           : 1e-10;
      mk.C_SB = st->chain.C_SB;
      mk.sigma_S_rad = st->chain.white_sigma;
      if (!(mk.sigma_S_rad.minCoeff() > 0))
        e.node.child("star_tracker").fail("a star tracker with noise on every axis (the filter's R)", "'" + s.star_tracker + "' with a zero sigma");
      }
      mk.sigma_attitude0_rad = s.sigma_attitude;
      mk.sigma_bias0_rad_s = s.sigma_bias;
      if (s.rate.signal.empty()) s.rate = {s.gyro + ".rate_B", false, e.node};
      if (st != nullptr && s.measurement.signal.empty()) s.measurement = {s.star_tracker + ".q_BI", false, e.node};
      if (st != nullptr && s.measurement_valid.signal.empty()) s.measurement_valid = {s.star_tracker + ".valid", false, e.node};
      mk.out_q_BI = as.add_slot(s.name, "q_BI", "1", "BI", 4, my_order);
      mk.out_w_B = as.add_slot(s.name, "w_B", "rad/s", "B", 3, my_order);
      mk.out_bias_B = as.add_slot(s.name, "bias_B", "rad/s", "B", 3, my_order);
      mk.out_sigma_attitude_B = as.add_slot(s.name, "sigma_attitude_B", "rad", "B", 3, my_order);
      mk.out_sigma_bias_B = as.add_slot(s.name, "sigma_bias_B", "rad/s", "B", 3, my_order);
      mk.out_nis = as.add_slot(s.name, "nis", "1", "", 1, my_order);
      mk.out_valid = as.add_slot(s.name, "valid", "1", "", 1, my_order);
      if (use_sun) mk.out_nis_sun = as.add_slot(s.name, "nis_sun", "1", "", 1, my_order);      // vector measurements (issue 13)
      if (use_field) mk.out_nis_field = as.add_slot(s.name, "nis_field", "1", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::Mekf, m.mekfs.size()});
      m.mekfs.push_back(mk);
      mekf_specs.push_back(s);
    } else if (e.type == "bdot") {
      const BdotSpec s = bdot_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::BdotModule b;
      b.name = s.name;
      b.every_ticks = as.every_ticks(s.period, e.node);
      b.use_rate = s.derivative == "rate";
      if (s.gain) {
        b.params.gain_Nms = *s.gain;
      } else {
        // k = 2 omega_orb (1 + sin xi_m) J_min (Avanzini & Giulietti 2012), from the initial orbit: the
        // mean motion of its osculating semi-major axis, its inclination to the Earth's equator for
        // xi_m (the dipole's tilt neglected), the smallest principal moment of inertia
        const double mu = m.base.environment.body.mu_m3_s2;
        const Vec3 r = out.orbit.r_I, v = out.orbit.v_I;
        const double a = 1.0 / (2.0 / r.norm() - v.squaredNorm() / mu);
        if (!(a > 0)) e.node.child("gain").fail("a gain: the default needs an elliptic orbit");
        const double incl = std::acos(std::clamp(r.cross(v).normalized().dot(m.base.environment.earth.pole_I.normalized()), -1.0, 1.0));
        const double J_min = Eigen::SelfAdjointEigenSolver<Mat3>(J).eigenvalues().minCoeff();
        b.params.gain_Nms = control::bdot_gain_Nms(std::sqrt(mu / (a * a * a)), incl, J_min);
      }
      if (s.max_dipole) b.params.max_dipole_Am2 = *s.max_dipole;
      b.out_dipole_B = as.add_slot(s.name, "dipole_B", "A m^2", "B", 3, my_order);
      b.out_field_rate_B = as.add_slot(s.name, "field_rate_B", "T/s", "B", 3, my_order);
      m.schedule.push_back({sc::ModuleType::Bdot, m.bdots.size()});
      m.bdots.push_back(b);
      bdot_specs.push_back(s);
    } else if (e.type == "jet_unloading") {
      const JetUnloadSpec s = jet_unloading_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::JetUnloadingModule u;
      u.name = s.name;
      u.every_ticks = as.every_ticks(s.period, e.node);
      auto& p = u.params;
      p.scheme = s.scheme == "closed_loop"    ? control::JetUnloadingScheme::ClosedLoop
                 : s.scheme == "feed_forward" ? control::JetUnloadingScheme::FeedForward
                                              : control::JetUnloadingScheme::OpenLoop;
      p.trigger = s.trigger == "total_momentum" ? control::JetUnloadingTrigger::TotalMomentum : control::JetUnloadingTrigger::WheelMomentum;
      p.on_level_Nms = s.on_level;
      p.off_level_Nms = s.off_level;
      p.jet_torque_Nm = s.jet_torque;
      p.brake_torque_Nm = s.brake_torque;
      p.feedforward_gain = s.feedforward_gain;
      try {
        control::validate(p);
      } catch (const std::invalid_argument& err) {
        e.node.fail("consistent unloading levels and torques", err.what());
      }
      u.J_B = J;
      u.out_state = as.add_slot(s.name, "state", "1", "", 3, my_order);
      u.out_jet_torque_B = as.add_slot(s.name, "jet_torque_B", "N m", "B", 3, my_order);
      u.out_wheel_torque_B = as.add_slot(s.name, "wheel_torque_B", "N m", "B", 3, my_order);
      u.out_active = as.add_slot(s.name, "active", "1", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::JetUnloading, m.jet_unloadings.size()});
      m.jet_unloadings.push_back(u);
      jet_unload_specs.push_back(s);
    } else if (e.type == "magnetic_unloading") {
      const MagUnloadSpec s = magnetic_unloading_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::MagneticUnloadingModule u;
      u.name = s.name;
      u.every_ticks = as.every_ticks(s.period, e.node);
      u.law.gain_form = s.gain ? control::CrossProductGain::Normalised : control::CrossProductGain::Constant;
      u.law.gain = s.gain ? *s.gain : *s.constant_gain;
      if (s.max_dipole) u.law.max_dipole_Am2 = *s.max_dipole;
      u.hysteresis = s.on_level.has_value();
      if (u.hysteresis) u.levels = {*s.on_level, *s.off_level};
      u.J_B = J;
      u.out_dipole_B = as.add_slot(s.name, "dipole_B", "A m^2", "B", 3, my_order);
      u.out_torque_B = as.add_slot(s.name, "torque_B", "N m", "B", 3, my_order);
      u.out_active = as.add_slot(s.name, "active", "1", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::MagneticUnloading, m.magnetic_unloadings.size()});
      m.magnetic_unloadings.push_back(u);
      unload_specs.push_back(s);
    } else if (e.type == "meteor_relay") {
      const MeteorSpec s = meteor_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::MeteorRelayModule r;
      r.name = s.name;
      r.every_ticks = as.every_ticks(s.period, e.node);
      r.params.dipole_Am2 = s.dipole;
      r.params.field_gate_T = s.gate;
      r.params.momentum = {s.on_level, s.off_level};
      r.params.sign = s.sign == "as_printed" ? control::MeteorSign::AsPrinted : control::MeteorSign::Corrected;
      r.out_dipole_B = as.add_slot(s.name, "dipole_B", "A m^2", "B", 3, my_order);
      r.out_U = as.add_slot(s.name, "relays", "1", "", 3, my_order);
      m.schedule.push_back({sc::ModuleType::MeteorRelay, m.meteor_relays.size()});
      m.meteor_relays.push_back(r);
      meteor_specs.push_back(s);
    } else if (e.type == "three_magnet") {  // ---- unloading modules (issue 16)
      const ThreeMagnetSpec s = three_magnet_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::ThreeMagnetModule u;
      u.name = s.name;
      u.every_ticks = as.every_ticks(s.period, e.node);
      u.params.law.gain_form = s.gain ? control::CrossProductGain::Normalised : control::CrossProductGain::Constant;
      u.params.law.gain = s.gain ? *s.gain : *s.constant_gain;
      if (s.max_dipole) u.params.law.max_dipole_Am2 = *s.max_dipole;
      u.params.unloading = {s.on_level, s.off_level};
      u.params.detumbled_momentum_Nms = s.detumbled;
      u.params.use_total_momentum = s.trigger == "total_momentum";
      u.J_B = J;
      u.out_dipole_B = as.add_slot(s.name, "dipole_B", "A m^2", "B", 3, my_order);
      u.out_torque_B = as.add_slot(s.name, "torque_B", "N m", "B", 3, my_order);
      u.out_mode = as.add_slot(s.name, "mode", "1", "", 1, my_order);
      u.out_wheels_enabled = as.add_slot(s.name, "wheels_enabled", "1", "", 1, my_order);
      u.out_active = as.add_slot(s.name, "active", "1", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::ThreeMagnet, m.three_magnets.size()});
      m.three_magnets.push_back(u);
      three_magnet_specs.push_back(s);
    } else if (e.type == "gravity_unloading") {
      const GravityUnloadSpec s = gravity_unloading_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::GravityUnloadingModule g;
      g.name = s.name;
      g.every_ticks = as.every_ticks(s.period, e.node);
      // omega0: the mean motion of the initial orbit's osculating semi-major axis (as bdot's gain)
      const double mu = m.base.environment.body.mu_m3_s2;
      const double a = 1.0 / (2.0 / out.orbit.r_I.norm() - out.orbit.v_I.squaredNorm() / mu);
      if (!(a > 0)) e.node.fail("an elliptic orbit (the orbital rate w0)");
      g.request.I_B = J;
      g.request.orbital_rate_rad_s = std::sqrt(mu / (a * a * a));
      g.request.wheel_limit_Nms = s.wheel_limit;
      g.request.turn_momentum_Nms = s.turn_momentum;
      g.request.hold_time_s = s.hold_time;
      g.on_level_Nms = s.on_level;
      control::GravityUnloadingRequest check = g.request;
      check.stored_momentum_Nms = s.on_level;
      try {
        (void)control::plan_gravity_gradient_unloading(check);
      } catch (const std::invalid_argument& err) {
        e.node.fail("a manoeuvre that can be planned at |H_z| = on_level (principal axes, I_y != I_x, on_level + turn_momentum <= "
                    "wheel_limit, a hold_time long enough)",
                    err.what());
      }
      g.out_offset = as.add_slot(s.name, "offset", "rad", "T", 3, my_order);
      g.out_offset_rate = as.add_slot(s.name, "offset_rate", "rad/s", "T", 3, my_order);
      g.out_phase = as.add_slot(s.name, "phase", "1", "", 1, my_order);
      g.out_planned_offset = as.add_slot(s.name, "planned_offset", "rad", "", 1, my_order);
      g.out_planned_hold = as.add_slot(s.name, "planned_hold", "s", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::GravityUnloading, m.gravity_unloadings.size()});
      m.gravity_unloadings.push_back(g);
      gravity_unload_specs.push_back(s);
    } else if (e.type == "earth_acquisition") {  // ---- earth acquisition (issue 13)
      const AcquisitionSpec s = earth_acquisition_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::EarthAcquisitionModule a;
      a.name = s.name;
      a.every_ticks = as.every_ticks(s.period, e.node);
      bool have_gyro = false;
      for (const auto& g : m.sensors.rate_gyros)
        if (g.params.name == s.gyro) have_gyro = g.params.chain.axes == 3;
      if (!have_gyro) e.node.child("gyro").fail("the name of a 3-axis rate_gyro in `sensors`", "'" + s.gyro + "'");
      const models::sensors::TwoAxisSunSensorParams* ss = nullptr;
      for (const auto& c : m.sensors.sun_two_axis)
        if (c.params.name == s.sun_sensor) ss = &c.params;
      if (ss == nullptr) e.node.child("sun_sensor").fail("the name of a sun_sensor_two_axis in `sensors`", "'" + s.sun_sensor + "'");
      const models::sensors::ChordHorizonSensorParams* hs = nullptr;
      for (const auto& c : m.sensors.horizon_sensors)
        if (c.params.name == s.horizon_sensor) hs = &c.params;
      if (hs == nullptr) e.node.child("horizon_sensor").fail("the name of a horizon_sensor in `sensors`", "'" + s.horizon_sensor + "'");
      auto& p = a.params;
      const double wn = s.natural_frequency, Ti = s.integral_time ? *s.integral_time : 10.0 * 2.0 * kPi / wn;
      p.kp_Nm_rad = J.diagonal() * wn * wn;
      p.kd_Nms_rad = J.diagonal() * 2.0 * s.damping * wn;
      p.ki_Nm_rad_s = p.kp_Nm_rad / Ti;
      p.max_torque_Nm = s.max_torque;
      p.sun_axis_B = ss->chain.C_SB.row(2).transpose().normalized();  // the sensor's +z in body axes
      p.nadir_axis_B = hs->chain.C_SB.row(2).transpose().normalized();
      const Eigen::Vector3d a_default = p.sun_axis_B.cross(p.nadir_axis_B);
      if (!s.search_axis && a_default.norm() < 1e-3) e.node.fail("a `search_axis` (the Sun and horizon boresights are parallel)");
      const Eigen::Vector3d axis = s.search_axis ? *s.search_axis : a_default;
      if (axis.cross(p.sun_axis_B).norm() < 1e-3 * std::max(axis.norm(), 1e-300))
        e.node.child("search_axis").fail("a vector not along the Sun sensor's boresight");
      p.search_axis_B = axis.normalized();
      p.damped_rate_rad_s = s.damped_rate;
      p.sun_search_rate_rad_s = s.sun_search_rate;
      p.capture_angle_rad = s.capture_angle;
      p.settled_rate_rad_s = s.settled_rate;
      p.earth_search_rate_rad_s = s.earth_search_rate;
      if (s.earth_capture_angle) p.earth_capture_angle_rad = *s.earth_capture_angle;
      // ---- yaw from the Sun in nadir hold (issue 13): its Sun sensor, axis p and gate
      {
        static const std::vector<std::string> modes{"rate_damping", "sun_search", "sun_pointing", "earth_search", "nadir_hold"};
        for (std::size_t i = 0; i < modes.size(); ++i)
          if (modes[i] == s.initial_mode) a.initial_mode = static_cast<control::AcquisitionMode>(i);
      }
      if (s.yaw_steering) {
        const SunEarthYawSpec& y = *s.yaw_steering;
        const Node yn = e.node.child("yaw_steering");
        const models::sensors::TwoAxisSunSensorParams* ys = ss;  // the first one gives the default axis
        for (std::size_t j = 0; j < y.sun_sensors.size(); ++j) {
          const models::sensors::TwoAxisSunSensorParams* found = nullptr;
          for (const auto& c : m.sensors.sun_two_axis)
            if (c.params.name == y.sun_sensors[j]) found = &c.params;
          if (found == nullptr) yn.child("sun_sensors").elements()[j].fail("the name of a sun_sensor_two_axis in `sensors`", "'" + y.sun_sensors[j] + "'");
          if (j == 0) ys = found;
        }
        const Eigen::Vector3d d = p.nadir_axis_B;
        Eigen::Vector3d axis;
        if (y.axis) {
          if (!(y.axis->norm() > 0)) yn.child("axis").fail("a non-zero vector", "[0, 0, 0]");
          axis = y.axis->normalized();
          if (std::abs(axis.dot(d)) > 1e-6)
            yn.child("axis").fail("a body axis perpendicular to the horizon sensor's boresight [" + std::to_string(d.x()) + ", " + std::to_string(d.y()) + ", " +
                                  std::to_string(d.z()) + "]");
        } else {
          const Eigen::Vector3d b = ys->chain.C_SB.row(2).transpose().normalized();
          axis = b - b.dot(d) * d;
          if (axis.norm() < 1e-3) yn.fail("an `axis` (the yaw Sun sensor's boresight is along the horizon sensor's)");
          axis.normalize();
        }
        p.yaw.enabled = true;
        p.yaw.sun_plane_axis_B = axis;
        p.yaw.gate_rad = y.gate;
        p.yaw.yaw_error_limit_rad = y.yaw_error_limit;
      }
      try {
        control::validate(p);
      } catch (const std::invalid_argument& err) {
        e.node.fail("consistent acquisition parameters", err.what());
      }
      a.out_torque_B = as.add_slot(s.name, "torque_B", "N m", "B", 3, my_order);
      a.out_mode = as.add_slot(s.name, "mode", "1", "", 1, my_order);
      a.out_sun_error = as.add_slot(s.name, "sun_error", "rad", "", 1, my_order);
      a.out_nadir_error = as.add_slot(s.name, "nadir_error", "rad", "", 1, my_order);
      if (s.yaw_steering) {  // ---- yaw from the Sun (issue 13)
        a.out_yaw_error = as.add_slot(s.name, "yaw_error", "rad", "", 1, my_order);
        a.out_yaw_source = as.add_slot(s.name, "yaw_source", "1", "", 1, my_order);
        a.out_sun_nadir_angle = as.add_slot(s.name, "sun_nadir_angle", "rad", "", 1, my_order);
      }
      m.schedule.push_back({sc::ModuleType::EarthAcquisition, m.earth_acquisitions.size()});
      m.earth_acquisitions.push_back(a);
      acquisition_specs.push_back(s);
    } else if (e.type == "cmg_steering") {
      const CmgSteeringSpec s = cmg_steering_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::CmgSteeringModule st;
      st.name = s.name;
      st.every_ticks = as.every_ticks(s.period, e.node);
      const auto n = static_cast<Eigen::Index>(s.cmgs.size());
      if (n == 0 || n > control::kMaxCmgs) e.node.child("cmgs").fail("1 to " + std::to_string(control::kMaxCmgs) + " CMGs", std::to_string(n));
      Eigen::Matrix3Xd H(3, n), R(3, n);
      std::set<std::string> seen;
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::string& cn = s.cmgs[static_cast<std::size_t>(i)];
        const Node where = e.node.child("cmgs").elements()[static_cast<std::size_t>(i)];
        const auto ci = cmg_index.find(cn);
        if (ci == cmg_index.end()) where.fail("the name of a cmg in `actuators`", "'" + cn + "'");
        if (!seen.insert(cn).second) where.fail("each CMG once", "'" + cn + "' twice");
        const act::CmgParams& p = m.cmgs[ci->second].params;
        const act::CmgParams& p0 = m.cmgs[cmg_index.at(s.cmgs[0])].params;
        // ---- DGCMG / VSCMG steering (issue 15): all double gimbals or none; vscmg: one rotor inertia
        if (m.cmgs[ci->second].inner.present != m.cmgs[cmg_index.at(s.cmgs[0])].inner.present)
          where.fail("CMGs that all have an inner_gimbal or none (as the first, " + s.cmgs[0] + ")",
                     m.cmgs[ci->second].inner.present ? "'" + cn + "', which has a double gimbal and " + s.cmgs[0] + " not"
                                                      : "'" + cn + "': " + s.cmgs[0] + " has a double gimbal and " + cn + " not");
        if (s.law == "vscmg" && (!(m.cmgs[ci->second].rotor.inertia_kgm2 > 0) ||
                                 m.cmgs[ci->second].rotor.inertia_kgm2 != m.cmgs[cmg_index.at(s.cmgs[0])].rotor.inertia_kgm2))
          where.fail("for law: vscmg, CMGs with a rotor (rotor.inertia > 0), all of one inertia", "'" + cn + "'");
        if (p.momentum_Nms != p0.momentum_Nms || p.gimbal_rate_limit_rad_s != p0.gimbal_rate_limit_rad_s)
          where.fail("CMGs of one momentum and rate limit (as the first, " + s.cmgs[0] + ")", "'" + cn + "'");
        H.col(i) = p.gimbal_axis_B;
        R.col(i) = p.spin_ref_B;
        st.cmgs.push_back(ci->second);
      }
      const act::CmgParams& p0 = m.cmgs[st.cmgs[0]].params;
      st.cluster = control::make_cmg_cluster(H, R, p0.momentum_Nms, p0.gimbal_rate_limit_rad_s);
      if (s.law == "pseudo_inverse") st.law = sc::CmgSteeringLaw::PseudoInverse;
      else if (s.law == "sr_inverse") st.law = sc::CmgSteeringLaw::SrInverse;
      else if (s.law == "weighted") st.law = sc::CmgSteeringLaw::Weighted;
      else if (s.law == "pair") st.law = sc::CmgSteeringLaw::Pair;
      else if (s.law == "two_pair") st.law = sc::CmgSteeringLaw::TwoPair;
      else if (s.law == "three_parallel") st.law = sc::CmgSteeringLaw::ThreeParallel;
      else if (s.law == "vscmg") st.law = sc::CmgSteeringLaw::Vscmg;  // ---- VSCMG steering (issue 15)
      else st.law = sc::CmgSteeringLaw::Parallel;
      // ---- DGCMG / VSCMG steering (issue 15)
      st.double_gimbal = m.cmgs[st.cmgs[0]].inner.present;
      if (st.double_gimbal) {
        if (st.law != sc::CmgSteeringLaw::PseudoInverse && st.law != sc::CmgSteeringLaw::SrInverse)
          e.node.child("law").fail("pseudo_inverse or sr_inverse for double-gimbal CMGs", "'" + s.law + "'");
        if (n > control::kMaxDgcmgs) e.node.child("cmgs").fail("1 to " + std::to_string(control::kMaxDgcmgs) + " double-gimbal CMGs", std::to_string(n));
        if (s.angles.signal.empty() || s.inner_angles.signal.empty()) e.node.fail("`inner_angles` (e.g. truth.cmg_inner_angles) with double-gimbal CMGs");
        Eigen::Matrix3Xd I0(3, n);
        for (Eigen::Index i = 0; i < n; ++i) I0.col(i) = m.cmgs[st.cmgs[static_cast<std::size_t>(i)]].inner.axis0_B;
        st.dg_cluster = control::make_dgcmg_cluster(H, I0, R, p0.momentum_Nms, p0.gimbal_rate_limit_rad_s);
        st.lock_guard.limit_rad = s.inner_limit;
        st.lock_guard.gain_1_s = s.inner_gain;
        st.lock_guard.hold_time_s = st.every_ticks * m.base_period_s;
      } else if (!s.inner_angles.signal.empty()) {
        e.node.child("inner_angles").fail("no `inner_angles` unless the CMGs have an inner_gimbal");
      }
      if (st.law == sc::CmgSteeringLaw::Vscmg) {
        if (s.rotor_speeds.signal.empty()) e.node.fail("`rotor_speeds` (e.g. truth.cmg_rotor_speeds) with law: vscmg");
        st.vscmg.spin_inertia_kgm2 = m.cmgs[st.cmgs[0]].rotor.inertia_kgm2;
        st.vscmg.wheel_weight0 = s.wheel_weight;
        st.vscmg.gimbal_weight = s.gimbal_weight;
        st.vscmg.mu = s.mu;
        st.vscmg.h_bar_Nms = p0.momentum_Nms;
      } else if (!s.rotor_speeds.signal.empty()) {
        e.node.child("rotor_speeds").fail("no `rotor_speeds` unless law: vscmg");
      }
      // ---- VSCMG null motion and failures (review)
      if (st.law == sc::CmgSteeringLaw::Vscmg) {
        if (s.speed_reference && !(s.null_gain > 0)) e.node.child("speed_reference").fail("a null_gain > 0 with a speed_reference");
        st.null_gain_1_s = s.null_gain;
        st.speed_reference_rad_s = control::CmgVector(n);
        for (Eigen::Index i = 0; i < n; ++i)
          st.speed_reference_rad_s[i] = s.speed_reference ? *s.speed_reference : m.cmgs[st.cmgs[static_cast<std::size_t>(i)]].rotor.speed_reference_rad_s;
      } else if (s.null_gain != 0.0 || s.speed_reference) {
        e.node.child(s.null_gain != 0.0 ? "null_gain" : "speed_reference").fail("no `null_gain` or `speed_reference` unless law: vscmg");
      }
      if (st.law == sc::CmgSteeringLaw::Pair || st.law == sc::CmgSteeringLaw::Parallel || st.law == sc::CmgSteeringLaw::ThreeParallel) {
        if (st.law == sc::CmgSteeringLaw::Pair && n != 2) e.node.child("cmgs").fail("two CMGs for law: pair", std::to_string(n));
        if (st.law == sc::CmgSteeringLaw::ThreeParallel && n != 3) e.node.child("cmgs").fail("three CMGs for law: three_parallel", std::to_string(n));
        for (Eigen::Index i = 0; i < n; ++i)
          if ((H.col(i) - Vec3::UnitZ()).norm() > 1e-9 || (R.col(i) - Vec3::UnitX()).norm() > 1e-9)
            e.node.child("law").fail("CMGs with gimbal_axis [0, 0, 1] and spin_ref [1, 0, 0] for law: " + s.law + " (the book's (5.6), (5.10))",
                                     "'" + s.cmgs[static_cast<std::size_t>(i)] + "' otherwise");
      }
      if (st.law == sc::CmgSteeringLaw::TwoPair) {
        const control::CmgCluster ref = control::two_pair_cluster(1.0, 1.0);
        if (n != 4) e.node.child("cmgs").fail("four CMGs for law: two_pair", std::to_string(n));
        for (Eigen::Index i = 0; i < n; ++i)
          if ((H.col(i) - ref.gimbal_axes_B.col(i)).norm() > 1e-9 || (R.col(i) - ref.spin_refs_B.col(i)).norm() > 1e-9)
            e.node.child("law").fail("the two-pair system of Fig. 5.48 for law: two_pair (gimbal_axis [0, 0, 1] for CMGs 1, 2 and [0, -1, 0] "
                                     "for 3, 4, spin_ref [1, 0, 0])",
                                     "'" + s.cmgs[static_cast<std::size_t>(i)] + "' otherwise");
        st.delta_selector = s.delta_selector == "gram"            ? control::DeltaSelector::Gram
                            : s.delta_selector == "w_volume"      ? control::DeltaSelector::WVolume
                            : s.delta_selector == "equal_modulus" ? control::DeltaSelector::EqualModulus
                                                                  : control::DeltaSelector::RhombusArea;
        st.tau_s = s.tau;
      }
      if (st.law == sc::CmgSteeringLaw::ThreeParallel) {
        st.tau_s = s.tau;
        st.numbering = s.numbering == "clockwise" ? control::GroupNumbering::Clockwise : control::GroupNumbering::CounterClockwise;
      }
      if (st.law == sc::CmgSteeringLaw::Weighted) {
        if (static_cast<Eigen::Index>(s.weights.size()) != n)
          e.node.child("weights").fail("one weight per listed CMG (" + std::to_string(n) + ")", std::to_string(s.weights.size()));
      } else if (!s.weights.empty()) {
        e.node.child("weights").fail("no `weights` unless law: weighted");
      }
      st.weights = control::CmgVector::Ones(n);
      for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(s.weights.size()); ++i) st.weights[i] = s.weights[static_cast<std::size_t>(i)];
      st.sr.k0 = s.k0;
      st.sr.mu = s.mu;
      st.sr.dither_amplitude = s.dither_amplitude;
      st.sr.dither_frequency_rad_s = s.dither_frequency;
      st.det_min = s.det_min;
      st.scale_to_limit = s.scale_to_limit;
      st.out_rates = as.add_slot(s.name, "rates", "rad/s", "", static_cast<std::size_t>(n), my_order);
      st.out_gram = as.add_slot(s.name, "gram_determinant", "1", "", 1, my_order);
      st.out_determinant = as.add_slot(s.name, "determinant", "1", "", 1, my_order);
      st.out_singular = as.add_slot(s.name, "singular", "1", "", 1, my_order);
      st.out_scale = as.add_slot(s.name, "scale", "1", "", 1, my_order);
      if (st.law == sc::CmgSteeringLaw::TwoPair) st.out_delta_star = as.add_slot(s.name, "delta_star", "1", "", 1, my_order);
      if (st.law == sc::CmgSteeringLaw::ThreeParallel) {
        st.out_symmetry = as.add_slot(s.name, "symmetry", "1", "", 1, my_order);
        st.out_middle = as.add_slot(s.name, "middle", "1", "", 1, my_order);
      }
      if (st.double_gimbal) {  // ---- DGCMG / VSCMG steering (issue 15)
        st.out_inner_rates = as.add_slot(s.name, "inner_rates", "rad/s", "", static_cast<std::size_t>(n), my_order);
        st.out_lock_limited = as.add_slot(s.name, "lock_limited", "1", "", 1, my_order);
        st.out_lock_measure = as.add_slot(s.name, "lock_measure", "1", "", 1, my_order);
        st.out_torque_error = as.add_slot(s.name, "torque_error", "N m", "", 1, my_order);
      }
      if (st.law == sc::CmgSteeringLaw::Vscmg) {
        st.out_wheel_accels = as.add_slot(s.name, "wheel_accels", "rad/s^2", "", static_cast<std::size_t>(n), my_order);
        st.out_wheel_weight = as.add_slot(s.name, "wheel_weight", "1", "", 1, my_order);
      }
      m.schedule.push_back({sc::ModuleType::CmgSteering, m.cmg_steerings.size()});
      m.cmg_steerings.push_back(st);
      steer_specs.push_back(s);
    } else if (e.type == "solar_array_tracking") {  // issue 16
      const ArrayTrackingSpec s = solar_array_tracking_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::SolarArrayTrackingModule tr;
      tr.name = s.name;
      tr.every_ticks = as.every_ticks(s.period, e.node);
      tr.dt_s = tr.every_ticks * m.base_period_s;
      const auto ai = array_index.find(s.array);
      if (ai == array_index.end()) e.node.child("array").fail("the name of a solar_array in `actuators`", "'" + s.array + "'");
      tr.array = ai->second;
      tr.mount = m.solar_arrays[tr.array].mount;
      tr.signed_ratio = m.solar_arrays[tr.array].params.gear.signed_ratio();
      tr.law = s.law == "continuous"             ? sc::ArrayTrackingLaw::Continuous
               : s.law == "start_stop"           ? sc::ArrayTrackingLaw::StartStop
               : s.law == "commanded_start_stop" ? sc::ArrayTrackingLaw::CommandedStartStop
               : s.law == "mir_sectors"          ? sc::ArrayTrackingLaw::MirSectors
                                                 : sc::ArrayTrackingLaw::Elektro;
      tr.proportional = {s.gain, s.max_rate};
      tr.kp_Nm_rad = s.kp;
      tr.kd_Nms_rad = s.kd;
      tr.slew_rate_rad_s = s.slew_rate;
      const bool slews = tr.law == sc::ArrayTrackingLaw::StartStop || tr.law == sc::ArrayTrackingLaw::CommandedStartStop || tr.law == sc::ArrayTrackingLaw::Elektro;
      if (slews && !(s.slew_rate > 0)) e.node.child("slew_rate").fail("a slew_rate > 0 for law " + s.law);
      tr.sensor = {s.sigma1, s.sigma2, s.fov};
      if (tr.law == sc::ArrayTrackingLaw::StartStop && !(s.sigma1 > 0 && s.sigma2 > s.sigma1 && s.fov > s.sigma2))
        e.node.child("sigma1").fail("0 < sigma1 < sigma2 < field_of_view for law start_stop",
                                    format_number(s.sigma1) + ", " + format_number(s.sigma2) + ", " + format_number(s.fov) + " rad");
      tr.hysteresis = s.hysteresis == "large" ? control::Hysteresis::Large : control::Hysteresis::Small;
      tr.acquire = s.acquire;
      tr.commanded = {s.alpha_max, s.back_threshold};
      if (tr.law == sc::ArrayTrackingLaw::CommandedStartStop && !(s.alpha_max > 0 && s.back_threshold > s.alpha_max))
        e.node.child("back_threshold").fail("0 < alpha_max < back_threshold for law commanded_start_stop");
      tr.mir.sectors = static_cast<int>(s.sectors);
      tr.mir.slew_rate_rad_s = s.mir_rate;
      tr.mir.arrival_tolerance_rad = s.arrival;
      tr.elektro.hysteresis_rad = s.elektro_hysteresis;
      if (s.profile) {
        tr.profile = true;
        tr.profile_params = {s.profile->creep_rate, s.profile->backlash, s.profile->acceleration, s.profile->working_rate, s.profile->coast_deceleration};
        try {
          control::validate(tr.profile_params);
        } catch (const std::invalid_argument& err) {
          e.node.child("speed_profile").fail("a consistent speed profile", err.what());
        }
      }
      tr.out_rate = as.add_slot(s.name, "rate_command", "rad/s", "", 1, my_order);
      tr.out_torque = as.add_slot(s.name, "torque_command", "N m", "", 1, my_order);
      tr.out_misalignment = as.add_slot(s.name, "misalignment", "rad", "", 1, my_order);
      tr.out_state = as.add_slot(s.name, "state", "1", "", 1, my_order);
      tr.out_target = as.add_slot(s.name, "target", "rad", "", 1, my_order);
      m.schedule.push_back({sc::ModuleType::SolarArrayTracking, m.solar_array_trackings.size()});
      m.solar_array_trackings.push_back(tr);
      track_specs.push_back(s);
    } else if (e.type == "axis_select") {  // ---- axis hand-over (issue 16, F18)
      const AxisSelectSpec s = axis_select_table().read(e.node);
      as.declare_name(s.name, e.node);
      sc::AxisSelectModule a;
      a.name = s.name;
      a.every_ticks = as.every_ticks(s.period, e.node);
      a.out_value = as.add_slot(s.name, "value", s.unit, "B", 3, my_order);
      a.out_selected = as.add_slot(s.name, "selected", "1", "", 3, my_order);
      m.schedule.push_back({sc::ModuleType::AxisSelect, m.axis_selects.size()});
      m.axis_selects.push_back(a);
      select_specs.push_back(s);
    } else {
      const RelaySpec s = relay_table().read(e.node);
      relay_specs.push_back(s);  // ---- axis hand-over (issue 16, F18): its enable is wired below
      as.declare_name(s.name, e.node);
      sc::RelayModule r;
      r.name = s.name;
      r.reference = reference_of(s.reference);
      r.axis = axis_of(s.axis);
      r.k1 = s.k1;
      r.k2 = s.k2;
      r.sigma_on = s.sigma_on;
      r.sigma_off = s.sigma_off;
      r.delay_s = s.delay;
      r.min_on_s = s.min_on;
      r.torque_Nm = s.torque;
      r.out_torque = as.add_slot(s.name, "torque", "N m", "", 1, -1);  // continuous: readable by everyone
      r.out_state = as.add_slot(s.name, "state", "1", "", 1, -1);
      m.relays.push_back(r);
    }
  }

  // wiring
  std::size_t i_pd = 0, i_axis = 0, i_tacho = 0, i_dist = 0, i_mekf = 0, i_alloc = 0, i_curve = 0;
  std::size_t i_bdot = 0, i_unload = 0, i_meteor = 0, i_steer = 0, i_jet_unload = 0;
  std::size_t i_three_magnet = 0, i_gravity_unload = 0;  // issue 16
  std::size_t i_track = 0;  // issue 16, solar arrays
  std::size_t i_acquisition = 0;  // issue 13, earth acquisition
  std::size_t i_select = 0, i_relay = 0;  // ---- axis hand-over (issue 16, F18)
  for (std::size_t k = 0; k < fsw.size(); ++k) {
    const Element& e = fsw[k];
    const int ord = orders[k];
    if (e.type == "attitude_pd") {
      sc::AttitudePdModule& pd = m.attitude_pds[i_pd];
      const AttitudePdSpec& s = pd_specs[i_pd++];
      const bool orbital = pd.reference == sc::Reference::OrbitalBookA;
      pd.attitude = as.resolve(s.attitude, e.node, "attitude", "1", "BI", 4, ord, true);
      pd.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, true);
      pd.position = as.resolve(s.position, e.node, "position", "m", "I", 3, ord, orbital);
      pd.velocity = as.resolve(s.velocity, e.node, "velocity", "m/s", "I", 3, ord, orbital);
      pd.wheel_momentum = as.resolve(s.wheel_momentum, e.node, "wheel_momentum", "N m s", "B", 3, ord, pd.gyroscopic_compensation);
      pd.offset = as.resolve(s.offset, e.node, "offset", "rad", "T", 3, ord, false);  // issue 16
      pd.offset_rate = as.resolve(s.offset_rate, e.node, "offset_rate", "rad/s", "T", 3, ord, false);
      if (pd.offset_rate.wired() && !pd.offset.wired()) e.node.child("offset_rate").fail("an `offset` with offset_rate");
    } else if (e.type == "axis_pd") {
      sc::AxisPdModule& pd = m.axis_pds[i_axis];
      const AxisPdSpec& s = axis_specs[i_axis++];
      const bool orbital = pd.reference == sc::Reference::OrbitalBookA;
      pd.attitude = as.resolve(s.attitude, e.node, "attitude", "1", "BI", 4, ord, true);
      pd.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, true);
      pd.position = as.resolve(s.position, e.node, "position", "m", "I", 3, ord, orbital);
      pd.velocity = as.resolve(s.velocity, e.node, "velocity", "m/s", "I", 3, ord, orbital);
    } else if (e.type == "tachometric") {
      sc::TachometricModule& tm = m.tachometrics[i_tacho];
      const TachoSpec& s = tacho_specs[i_tacho++];
      const bool orbital = tm.reference == sc::Reference::OrbitalBookA;
      tm.attitude = as.resolve(s.attitude, e.node, "attitude", "1", "BI", 4, ord, true);
      tm.wheel_speed = as.resolve(s.wheel_speed, e.node, "wheel_speed", "rad/s", "", 1, ord, true);
      tm.position = as.resolve(s.position, e.node, "position", "m", "I", 3, ord, orbital);
      tm.velocity = as.resolve(s.velocity, e.node, "velocity", "m/s", "I", 3, ord, orbital);
      tm.hold = as.resolve(s.hold, e.node, "hold", "1", "", 1, ord, false);  // ---- hand-over inputs (review)
    } else if (e.type == "wheel_distribution") {
      sc::DistributionModule& d = m.distributions[i_dist];
      const DistSpec& s = dist_specs[i_dist++];
      d.torque = as.resolve(s.torque, e.node, "torque", "N m", "B", 3, ord, true);
      d.feed_forward = as.resolve(s.feed_forward, e.node, "feed_forward", "N m", "B", 3, ord, false);
      d.wheel_speeds = as.resolve(s.wheel_speeds, e.node, "wheel_speeds", "rad/s", "", n_wheels, ord, false);
    } else if (e.type == "switching_curve") {
      sc::SwitchingCurveModule& sw = m.switching_curves[i_curve];
      const CurveSpec& s = curve_specs[i_curve++];
      const bool orbital = sw.reference == sc::Reference::OrbitalBookA;
      sw.attitude = as.resolve(s.attitude, e.node, "attitude", "1", "BI", 4, ord, true);
      sw.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, true);
      sw.position = as.resolve(s.position, e.node, "position", "m", "I", 3, ord, orbital);
      sw.velocity = as.resolve(s.velocity, e.node, "velocity", "m/s", "I", 3, ord, orbital);
      sw.enable = as.resolve(s.enable, e.node, "enable", "1", "", 1, ord, false);  // ---- hand-over inputs (review)
    } else if (e.type == "thruster_allocation") {
      sc::ThrusterAllocationModule& al = m.thruster_allocations[i_alloc];
      const AllocSpec& s = alloc_specs[i_alloc++];
      al.torque = as.resolve(s.torque, e.node, "torque", "N m", "B", 3, ord, true);
    } else if (e.type == "mekf") {
      sc::MekfModule& mk = m.mekfs[i_mekf];
      const MekfSpec& s = mekf_specs[i_mekf++];
      mk.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, true);
      mk.measurement = as.resolve(s.measurement, e.node, "measurement", "1", "BI", 4, ord, !s.star_tracker.empty());
      mk.measurement_valid = as.resolve(s.measurement_valid, e.node, "measurement_valid", "1", "", 1, ord, !s.star_tracker.empty());
      // ---- vector measurements (issue 13): the sensors' outputs and the orbit position
      if (!s.sun_sensor.empty()) {
        mk.sun_B = as.resolve({s.sun_sensor + ".sun_B", false, e.node}, e.node, "sun_sensor", "1", "B", 3, ord, true);
        mk.sun_valid = as.resolve({s.sun_sensor + ".valid", false, e.node}, e.node, "sun_sensor", "1", "", 1, ord, true);
      }
      if (!s.magnetometer.empty()) {
        mk.field_B = as.resolve({s.magnetometer + ".B_B", false, e.node}, e.node, "magnetometer", "T", "B", 3, ord, true);
        mk.field_valid = as.resolve({s.magnetometer + ".valid", false, e.node}, e.node, "magnetometer", "1", "", 1, ord, true);
      }
      mk.position_I = as.resolve(s.position, e.node, "position", "m", "I", 3, ord, !s.sun_sensor.empty() || !s.magnetometer.empty());
    } else if (e.type == "bdot") {
      sc::BdotModule& b = m.bdots[i_bdot];
      const BdotSpec& s = bdot_specs[i_bdot++];
      b.field = as.resolve(s.field, e.node, "field", "T", "B", 3, ord, true);
      b.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, b.use_rate);
      if (!b.use_rate && b.rate.wired()) e.node.child("rate").fail("no `rate` with derivative: difference (or derivative: rate)");
    } else if (e.type == "jet_unloading") {
      sc::JetUnloadingModule& u = m.jet_unloadings[i_jet_unload];
      const JetUnloadSpec& s = jet_unload_specs[i_jet_unload++];
      u.momentum = as.resolve(s.momentum, e.node, "momentum", "N m s", "B", 3, ord, true);
      const bool total = u.params.trigger == control::JetUnloadingTrigger::TotalMomentum;
      u.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, total);
      if (!total && u.rate.wired()) e.node.child("rate").fail("no `rate` with trigger wheel_momentum (or trigger: total_momentum)");
    } else if (e.type == "magnetic_unloading") {
      sc::MagneticUnloadingModule& u = m.magnetic_unloadings[i_unload];
      const MagUnloadSpec& s = unload_specs[i_unload++];
      u.momentum = as.resolve(s.momentum, e.node, "momentum", "N m s", "B", 3, ord, true);
      u.field = as.resolve(s.field, e.node, "field", "T", "B", 3, ord, true);
      u.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, false);
    } else if (e.type == "meteor_relay") {
      sc::MeteorRelayModule& r = m.meteor_relays[i_meteor];
      const MeteorSpec& s = meteor_specs[i_meteor++];
      r.momentum = as.resolve(s.momentum, e.node, "momentum", "N m s", "B", 3, ord, true);
      r.field = as.resolve(s.field, e.node, "field", "T", "B", 3, ord, true);
    } else if (e.type == "three_magnet") {  // ---- unloading modules (issue 16)
      sc::ThreeMagnetModule& u = m.three_magnets[i_three_magnet];
      const ThreeMagnetSpec& s = three_magnet_specs[i_three_magnet++];
      u.field = as.resolve(s.field, e.node, "field", "T", "B", 3, ord, true);
      u.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, true);
      u.momentum = as.resolve(s.momentum, e.node, "momentum", "N m s", "B", 3, ord, true);
    } else if (e.type == "gravity_unloading") {
      sc::GravityUnloadingModule& g = m.gravity_unloadings[i_gravity_unload];
      const GravityUnloadSpec& s = gravity_unload_specs[i_gravity_unload++];
      g.momentum = as.resolve(s.momentum, e.node, "momentum", "N m s", "B", 3, ord, true);
    } else if (e.type == "earth_acquisition") {  // ---- earth acquisition (issue 13)
      sc::EarthAcquisitionModule& a = m.earth_acquisitions[i_acquisition];
      const AcquisitionSpec& s = acquisition_specs[i_acquisition++];
      a.rate = as.resolve({s.gyro + ".rate_B", false, e.node}, e.node, "gyro", "rad/s", "B", 3, ord, true);
      a.sun = as.resolve({s.sun_sensor + ".sun_B", false, e.node}, e.node, "sun_sensor", "1", "B", 3, ord, true);
      a.sun_valid = as.resolve({s.sun_sensor + ".valid", false, e.node}, e.node, "sun_sensor", "1", "", 1, ord, true);
      a.sun_present = as.resolve(s.sun_present.signal.empty() ? InputSpec{s.sun_sensor + ".valid", false, e.node} : s.sun_present, e.node,
                                 "sun_present", "1", "", 1, ord, true);
      a.nadir = as.resolve({s.horizon_sensor + ".nadir_B", false, e.node}, e.node, "horizon_sensor", "1", "B", 3, ord, true);
      a.horizon_valid = as.resolve({s.horizon_sensor + ".valid", false, e.node}, e.node, "horizon_sensor", "1", "", 1, ord, true);
      a.earth_present = as.resolve({s.horizon_sensor + ".earth_present", false, e.node}, e.node, "horizon_sensor", "1", "", 1, ord, true);
      if (s.yaw_steering) {  // ---- yaw from the Sun (issue 13)
        const std::vector<std::string> names = s.yaw_steering->sun_sensors.empty() ? std::vector<std::string>{s.sun_sensor} : s.yaw_steering->sun_sensors;
        const Node yn = e.node.child("yaw_steering");
        a.yaw_sun_count = names.size();
        for (std::size_t j = 0; j < names.size(); ++j) {
          a.yaw_sun[j] = as.resolve({names[j] + ".sun_B", false, yn}, yn, "sun_sensors", "1", "B", 3, ord, true);
          a.yaw_sun_valid[j] = as.resolve({names[j] + ".valid", false, yn}, yn, "sun_sensors", "1", "", 1, ord, true);
        }
      }
    } else if (e.type == "cmg_steering") {
      sc::CmgSteeringModule& st = m.cmg_steerings[i_steer];
      const CmgSteeringSpec& s = steer_specs[i_steer++];
      st.torque = as.resolve(s.torque, e.node, "torque", "N m", "B", 3, ord, true);
      st.angles = as.resolve(s.angles, e.node, "angles", "rad", "", n_cmgs, ord, true);
      st.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "B", 3, ord, false);
      // ---- DGCMG / VSCMG steering (issue 15)
      if (st.double_gimbal) st.inner_angles = as.resolve(s.inner_angles, e.node, "inner_angles", "rad", "", n_cmgs, ord, true);
      if (st.law == sc::CmgSteeringLaw::Vscmg) st.rotor_speeds = as.resolve(s.rotor_speeds, e.node, "rotor_speeds", "rad/s", "", n_cmgs, ord, true);
    } else if (e.type == "solar_array_tracking") {  // issue 16
      sc::SolarArrayTrackingModule& tr = m.solar_array_trackings[i_track];
      const ArrayTrackingSpec& s = track_specs[i_track++];
      tr.sun = as.resolve(s.sun, e.node, "sun", "1", "B", 3, ord, true);
      tr.angle = as.resolve(s.angle, e.node, "angle", "rad", "", 1, ord, true);
      tr.rate = as.resolve(s.rate, e.node, "rate", "rad/s", "", 1, ord, false);
    } else if (e.type == "axis_select") {  // ---- axis hand-over (issue 16, F18)
      sc::AxisSelectModule& a = m.axis_selects[i_select];
      const AxisSelectSpec& s = select_specs[i_select++];
      a.primary = as.resolve(s.primary, e.node, "primary", s.unit, "B", 3, ord, true);
      a.secondary = as.resolve(s.secondary, e.node, "secondary", s.unit, "B", 3, ord, true);
      a.select = as.resolve(s.select, e.node, "select", "1", "", 3, ord, true);
    } else if (e.type == "relay") {
      // continuous: the enable is read between ticks, after every module has run (like an actuator's command)
      m.relays[i_relay].enable = as.resolve(relay_specs[i_relay].enable, e.node, "enable", "1", "", 1, INT_MAX, false);
      ++i_relay;
    }
  }
  for (std::size_t k = 0; k < n_wheels; ++k) {
    const bool speed = m.wheels[k].params.mode == act::WheelCommandMode::Speed;
    m.wheels[k].command = as.resolve(wheel_specs[k].command, actuators[k].node, "command", speed ? "rad/s" : "N m", "", 1, INT_MAX, false);
  }
  for (std::size_t k = 0; k < m.thrusters.size(); ++k) {
    const bool on_time = m.thrusters[k].command_kind == sc::ThrusterCommandKind::OnTime;
    m.thrusters[k].command = as.resolve(thruster_specs[k].command, thruster_nodes[k], thruster_command_keys[k], on_time ? "s" : "1", "", 1, INT_MAX, false);
  }
  for (std::size_t k = 0; k < m.magnetorquers.size(); ++k) {
    sc::MagnetorquerComponent& q = m.magnetorquers[k];
    const bool per_coil = q.command_kind == sc::MagnetorquerCommandKind::PerCoil;
    q.command = as.resolve(magnetorquer_specs[k].command, magnetorquer_elements[k].node, "command", "A m^2", per_coil ? "" : "B",
                           per_coil ? q.coils.coils.size() : 3, INT_MAX, false);
  }
  for (std::size_t k = 0; k < n_cmgs; ++k)
    m.cmgs[k].command = as.resolve(cmg_specs[k].command, cmg_nodes[k], "command", "rad/s", "", 1, INT_MAX, false);
  for (std::size_t k = 0; k < n_cmgs; ++k)  // ---- double gimbal (issue 15, G29)
    if (m.cmgs[k].inner.present)
      m.cmgs[k].inner.command = as.resolve(cmg_specs[k].inner_gimbal.command, cmg_nodes[k].child("inner_gimbal"), "command", "rad/s", "", 1, INT_MAX, false);
  for (std::size_t k = 0; k < n_cmgs; ++k)  // ---- VSCMG steering (issue 15)
    if (!cmg_specs[k].rotor.acceleration_command.signal.empty()) {
      if (!(m.cmgs[k].rotor.inertia_kgm2 > 0)) cmg_nodes[k].child("rotor").child("acceleration_command").fail("a rotor with inertia > 0");
      m.cmgs[k].rotor_acceleration =
          as.resolve(cmg_specs[k].rotor.acceleration_command, cmg_nodes[k].child("rotor"), "acceleration_command", "rad/s^2", "", 1, INT_MAX, false);
    }
  for (std::size_t k = 0; k < n_arrays; ++k)  // issue 16
    m.solar_arrays[k].command = as.resolve(array_specs[k].command, array_elements[k].node, "command",
                                           m.solar_arrays[k].command_kind == sc::SolarArrayCommandKind::Rate ? "rad/s" : "N m", "", 1, INT_MAX, false);
  try {
    sc::validate(m);
  } catch (const std::invalid_argument& err) {
    root.fail("a consistent spacecraft", err.what());
  }
  return out;
}

namespace {

// ---- solar arrays in summary.json (issue 16) --------------------------------------------------
/// Each array's angle range and, by the trapezoid over every integrator step, its power factor,
/// power, and the energy lost to pointing error (the best a one-axis drive can do, the normal at
/// theta*, less what the array makes); the tracking modules' starts. docs/solar_arrays.md.
class SolarArrayStats {
 public:
  explicit SolarArrayStats(const sc::SpacecraftSystem& sys) : sys_(sys) {
    const std::size_t n = sys.model().solar_arrays.size();
    min_.assign(n, 1e300);
    max_.assign(n, -1e300);
    pf_.assign(n, 0.0);
    p_.assign(n, 0.0);
    best_.assign(n, 0.0);
  }
  void observe(double t, const sim::Vector& x) {
    if (sys_.model().solar_arrays.empty()) return;
    sys_.solar_array_power_samples(t, x, now_);
    if (have_ && t > t_last_) {
      const double h = 0.5 * (t - t_last_);
      for (std::size_t k = 0; k < now_.size(); ++k) {
        pf_[k] += h * (now_[k].power_factor + last_[k].power_factor);
        p_[k] += h * (now_[k].power_W + last_[k].power_W);
        best_[k] += h * (now_[k].best_power_W + last_[k].best_power_W);
      }
      duration_ += t - t_last_;
    }
    if (!have_ || t > t_last_) {
      for (std::size_t k = 0; k < now_.size(); ++k) {
        min_[k] = std::min(min_[k], now_[k].angle_rad);
        max_[k] = std::max(max_[k], now_[k].angle_rad);
      }
      last_ = now_;
      t_last_ = t;
      have_ = true;
    }
  }
  void write(nlohmann::json& results) const {
    const auto& m = sys_.model();
    if (m.solar_arrays.empty() || !have_) return;
    nlohmann::json arr = nlohmann::json::array();
    for (std::size_t k = 0; k < m.solar_arrays.size(); ++k) {
      const double T = duration_ > 0.0 ? duration_ : 1.0;
      nlohmann::json j{{"name", m.solar_arrays[k].name},           {"angle_min_rad", min_[k]},  {"angle_max_rad", max_[k]},
                       {"duration_s", duration_},                   {"mean_power_factor", pf_[k] / T}, {"mean_power_W", p_[k] / T},
                       {"energy_J", p_[k]},                         {"best_energy_J", best_[k]}, {"energy_lost_to_pointing_J", best_[k] - p_[k]},
                       {"limit_switch_trips", sys_.solar_array_switch_trips(k)}};
      arr.push_back(j);
    }
    results["solar_arrays"] = arr;
    nlohmann::json tr = nlohmann::json::array();
    for (std::size_t k = 0; k < m.solar_array_trackings.size(); ++k) {
      const auto& t = m.solar_array_trackings[k];
      nlohmann::json j{{"name", t.name}};
      if (t.law == sc::ArrayTrackingLaw::StartStop || t.law == sc::ArrayTrackingLaw::CommandedStartStop) j["starts"] = sys_.solar_array_tracking_starts(k);
      tr.push_back(j);
    }
    results["solar_array_tracking"] = tr;
  }

 private:
  const sc::SpacecraftSystem& sys_;
  std::vector<sc::SpacecraftSystem::ArrayPowerSample> now_, last_;
  std::vector<double> min_, max_, pf_, p_, best_;
  double t_last_ = 0.0, duration_ = 0.0;
  bool have_ = false;
};

/// Pointing, wheel and momentum statistics for summary.json.
class SpacecraftMonitor final : public sim::Observer {
 public:
  explicit SpacecraftMonitor(const sc::SpacecraftSystem& sys, double t_final) : sys_(sys), t_final_(t_final) {
    max_speed_.assign(sys.model().wheels.size(), 0.0);
    for (const auto& w : sys.model().wheels) omega_offset_.push_back(sys.layout().block(w.params.name + ".Omega").offset);
    max_err_half_.assign(sys.model().attitude_pds.size(), 0.0);
    cmg_max_rate_.assign(sys.model().cmgs.size(), 0.0);
    steer_min_gram_.assign(sys.model().cmg_steerings.size(), 1e300);
    steer_min_scale_.assign(sys.model().cmg_steerings.size(), 1.0);
  }
  void observe(double t, const sim::Vector& x, sim::OutputReason reason) override {
    if (reason == sim::OutputReason::EventBefore) return;
    arrays_.observe(t, x);  // solar arrays (issue 16)
    const auto& m = sys_.model();
    Vec3 h = Vec3::Zero();
    for (std::size_t k = 0; k < m.wheels.size(); ++k) {
      const double Om = x[static_cast<Eigen::Index>(omega_offset_[k])];
      max_speed_[k] = std::max(max_speed_[k], std::abs(Om));
      h += (m.wheels[k].params.inertia_kgm2 * Om) * m.wheels[k].params.axis_B;
    }
    max_h_ = std::max(max_h_, h.norm());
    final_h_ = h;
    if (!m.cmgs.empty()) max_h_cmg_ = std::max(max_h_cmg_, sys_.cmg_momentum_B(x).norm());
    for (std::size_t k = 0; k < m.cmgs.size(); ++k) cmg_max_rate_[k] = std::max(cmg_max_rate_[k], std::abs(sys_.cmg_rate_rad_s(k)));
    if (reason != sim::OutputReason::Sample && reason != sim::OutputReason::Final && reason != sim::OutputReason::Grid) return;
    for (std::size_t i = 0; i < m.attitude_pds.size(); ++i) {
      const std::size_t off = m.attitude_pds[i].out_error_B;
      const Vec3 e(sys_.bus()[off], sys_.bus()[off + 1], sys_.bus()[off + 2]);
      if (t >= 0.5 * t_final_) max_err_half_[i] = std::max(max_err_half_[i], e.norm());
    }
    for (std::size_t i = 0; i < m.cmg_steerings.size(); ++i) {
      steer_min_gram_[i] = std::min(steer_min_gram_[i], sys_.bus()[m.cmg_steerings[i].out_gram]);
      steer_min_scale_[i] = std::min(steer_min_scale_[i], sys_.bus()[m.cmg_steerings[i].out_scale]);
    }
  }
  void write(const sim::RunResult& r, nlohmann::json& results) const {
    const auto& m = sys_.model();
    nlohmann::json wheels = nlohmann::json::array();
    for (std::size_t k = 0; k < m.wheels.size(); ++k) {
      const auto& p = m.wheels[k].params;
      const auto& tr = sys_.wheel_transitions(k);
      nlohmann::json w{{"name", p.name}, {"max_abs_speed_rad_s", max_speed_[k]},
                       {"transitions", {{"stops", tr.stops}, {"breakaways", tr.breakaways}, {"reversals_at_zero", tr.reversals},
                                        {"limit_reached", tr.limit_reached}, {"limit_left", tr.limit_left}}}};
      if (sys_.wheel_failed(k)) w["failed_at_s"] = tr.failed_at_s;
      if (std::isfinite(p.max_speed_rad_s)) {
        w["speed_limit_rad_s"] = p.max_speed_rad_s;
        w["max_speed_fraction"] = max_speed_[k] / p.max_speed_rad_s;
      }
      if (m.energy_accounting && r.x_end.size() == static_cast<Eigen::Index>(sys_.state_size())) {
        const auto en = sys_.wheel_energy(r.x_end, k);
        w["electrical_energy_J"] = en[0];
        w["motor_work_J"] = en[1];
        w["friction_work_J"] = en[2];
      }
      wheels.push_back(w);
    }
    results["wheels"] = wheels;
    // each distribution's momentum envelope: of all its wheels, and of those still working at the end
    nlohmann::json dists = nlohmann::json::array();
    for (std::size_t d = 0; d < m.distributions.size(); ++d) {
      const sc::DistributionModule& dm = m.distributions[d];
      if (!dm.wheel_speeds.wired()) continue;
      Eigen::VectorXd h_max(static_cast<Eigen::Index>(dm.wheel_count));
      for (std::size_t i = 0; i < dm.wheel_count; ++i) {
        const auto& p = m.wheels[dm.wheels[i]].params;
        h_max[static_cast<Eigen::Index>(i)] = p.inertia_kgm2 * p.max_speed_rad_s;
      }
      const control::Envelope full = control::compute_envelope(dm.A, h_max);
      const control::Envelope& now = sys_.distribution_envelope(d);
      auto figures = [](const control::Envelope& e) {
        // the geometry too, for the report's 3-D view: vertices, and each face's vertex loop and support
        nlohmann::json vertices = nlohmann::json::array(), loops = nlohmann::json::array(), supports = nlohmann::json::array();
        for (const Vec3& v : e.vertices_B) vertices.push_back({v.x(), v.y(), v.z()});
        for (const control::EnvelopeFace& f : e.faces) {
          loops.push_back(f.vertices);
          supports.push_back(f.support);
        }
        return nlohmann::json{{"working_wheels", e.working_wheels}, {"faces", e.faces.size()}, {"volume_N3m3s3", e.volume},
                              {"inscribed_radius_N_m_s", e.inscribed_radius}, {"circumscribed_radius_N_m_s", e.circumscribed_radius},
                              {"vertices_B_N_m_s", vertices}, {"face_vertices", loops}, {"face_support_N_m_s", supports}};
      };
      dists.push_back({{"name", dm.name}, {"envelope_all_wheels", figures(full)}, {"envelope_working_wheels", figures(now)}});
    }
    if (!dists.empty()) results["distributions"] = dists;
    results["wheel_momentum"] = {{"max_norm_N_m_s", max_h_}, {"final_B_N_m_s", {final_h_.x(), final_h_.y(), final_h_.z()}}};
    nlohmann::json pds = nlohmann::json::array();
    for (std::size_t i = 0; i < m.attitude_pds.size(); ++i) {
      const std::size_t off = m.attitude_pds[i].out_error_B;
      const Vec3 e(sys_.bus()[off], sys_.bus()[off + 1], sys_.bus()[off + 2]);
      pds.push_back({{"name", m.attitude_pds[i].name}, {"final_error_rad", e.norm()}, {"max_error_second_half_rad", max_err_half_[i]}});
    }
    results["attitude_control"] = pds;
    // Relays (book §4.4): the switching lines for the phase plane, the duty cycle t_on / T and,
    // where the relay drives a wheel with energy accounting, the energy per pulse.
    nlohmann::json relays = nlohmann::json::array();
    for (std::size_t k = 0; k < m.relays.size(); ++k) {
      const sc::RelayModule& rl = m.relays[k];
      const double on = sys_.relay_on_time_s(k, r.t_end_s);
      nlohmann::json j{{"name", rl.name}, {"axis", std::string(1, "xyz"[rl.axis])}, {"k1", rl.k1}, {"k2_s", rl.k2},
                       {"sigma_on", rl.sigma_on}, {"sigma_off", rl.sigma_off}, {"delay_s", rl.delay_s}, {"min_on_s", rl.min_on_s},
                       {"torque_Nm", rl.torque_Nm}, {"pulses", sys_.relay_pulses(k)}, {"on_time_s", on},
                       {"duty_cycle", r.t_end_s > 0 ? on / r.t_end_s : 0.0}};
      // a relay that fires thrusters: the phase-plane prediction of its cycle, for the report
      // (scenario/jet_loop_check.hpp; `kosmodyn phase-plane SCENARIO` prints it beside the run)
      if (!m.thrusters.empty()) {
        try {
          std::vector<std::string> notes;
          const PhasePlaneCurve c = predicted_cycle_curve(jet_loop_request(m, k, notes));
          if (!c.phi_rad.empty())
            j["predicted_cycle"] = {{"label", c.label}, {"period_s", c.period_s}, {"mean_fuel_rate_kg_s", c.mean_fuel_rate_kg_s},
                                    {"phi_rad", c.phi_rad}, {"rate_rad_s", c.rate_rad_s}, {"notes", notes}};
        } catch (const std::invalid_argument&) {
          // a relay without thrusters on both sides (it drives a wheel): no jet prediction
        }
      }
      relays.push_back(j);
    }
    results["relays"] = relays;
    // Thrusters and tanks (issue 14): pulses, time open, impulse and propellant per thruster (from
    // the located valve events), propellant used per tank (from its state).
    if (!m.thrusters.empty() || !m.tanks.empty()) {
      nlohmann::json thr = nlohmann::json::array();
      for (std::size_t k = 0; k < m.thrusters.size(); ++k) {
        const auto& p = m.thrusters[k].params;
        const auto rec = sys_.thruster_record(k, r.t_end_s);
        nlohmann::json j{{"name", p.name}, {"thrust_N", p.thrust_N}, {"isp_s", p.isp_s}, {"pulses", rec.pulses},
                         {"on_time_s", rec.on_time_s}, {"impulse_N_s", p.thrust_N * rec.full_thrust_time_s},
                         {"propellant_kg", rec.full_thrust_time_s * act::mass_flow_kg_s(p)}, {"tank", m.tanks[m.thrusters[k].tank].name}};
        if (rec.failed_at_s >= 0.0) j["failed_at_s"] = rec.failed_at_s;
        thr.push_back(j);
      }
      results["thrusters"] = thr;
      nlohmann::json tanks = nlohmann::json::array();
      const bool have_x = r.x_end.size() == static_cast<Eigen::Index>(sys_.layout().size());
      for (std::size_t k = 0; k < m.tanks.size(); ++k) {
        const double left = have_x ? sys_.tank_propellant_kg(r.x_end, k) : m.tanks[k].propellant_kg;
        nlohmann::json j{{"name", m.tanks[k].name}, {"initial_kg", m.tanks[k].propellant_kg}, {"final_kg", left},
                         {"used_kg", m.tanks[k].propellant_kg - left},
                         {"mean_rate_kg_s", r.t_end_s > 0 ? (m.tanks[k].propellant_kg - left) / r.t_end_s : 0.0}};
        if (sys_.tank_empty_at_s(k) >= 0.0) j["empty_at_s"] = sys_.tank_empty_at_s(k);
        tanks.push_back(j);
      }
      results["tanks"] = tanks;
      // ---- variable mass properties (issue 14): the dry body, the centre of mass and inertia at the end
      if (m.variable_mass && have_x) {
        const models::MassSnapshot end = sys_.mass_properties(r.x_end);
        auto mat = [](const Mat3& J) { return nlohmann::json::array({J(0, 0), J(1, 1), J(2, 2), J(0, 1), J(0, 2), J(1, 2)}); };
        const models::MassProperties& dry = m.variable_mass->dry;
        results["mass_properties"] = {{"dry_mass_kg", dry.mass_kg},
                                      {"dry_com_B_m", {dry.r_C_B.x(), dry.r_C_B.y(), dry.r_C_B.z()}},
                                      {"dry_inertia_B_kgm2", mat(dry.J_C_B.matrix())},
                                      {"final_mass_kg", end.mass_kg},
                                      {"final_com_B_m", {end.com_B.x(), end.com_B.y(), end.com_B.z()}},
                                      {"final_inertia_B_kgm2", mat(end.J_C_B)},
                                      {"inertia_order", "xx, yy, zz, xy, xz, yz (tensor entries, about the centre of mass)"}};
      }
    }
    // Unloading modules (issue 16): their levels, for the report's stored-momentum plot
    if (!m.jet_unloadings.empty()) {
      nlohmann::json un = nlohmann::json::array();
      for (const auto& u : m.jet_unloadings) {
        const auto& p = u.params;
        un.push_back({{"name", u.name},
                      {"kind", "jet"},
                      {"trigger", p.trigger == control::JetUnloadingTrigger::TotalMomentum ? "total_momentum" : "wheel_momentum"},
                      {"on_level_Nms", {p.on_level_Nms.x(), p.on_level_Nms.y(), p.on_level_Nms.z()}},
                      {"off_level_Nms", {p.off_level_Nms.x(), p.off_level_Nms.y(), p.off_level_Nms.z()}}});
      }
      results["unloading"] = un;
    }
    // ---- unloading modules (issue 16): the three-magnet and gravity-gradient modules' entries, and
    // the day's budget of every scheme: the coils' energy and the propellant per day (the run's
    // totals scaled to 86400 s) beside the largest stored momentum
    if (!m.three_magnets.empty() || !m.gravity_unloadings.empty() || !m.magnetic_unloadings.empty() || !m.meteor_relays.empty() ||
        !m.jet_unloadings.empty()) {
      nlohmann::json& un = results["unloading"];
      if (un.is_null()) un = nlohmann::json::array();
      for (std::size_t k = 0; k < m.three_magnets.size(); ++k) {
        const auto& u = m.three_magnets[k];
        un.push_back({{"name", u.name}, {"kind", "three_magnet"},
                      {"trigger", u.params.use_total_momentum ? "total_momentum" : "wheel_momentum"},
                      {"on_level_Nms", u.params.unloading.on_level}, {"off_level_Nms", u.params.unloading.off_level},
                      {"detumbled_momentum_Nms", u.params.detumbled_momentum_Nms},
                      {"final_mode", sys_.three_magnet_state(k).mode == control::ThreeMagnetMode::Unloading ? "unloading" : "detumbling"}});
      }
      for (const auto& u : m.magnetic_unloadings) {
        nlohmann::json j{{"name", u.name}, {"kind", "cross_product"}};
        if (u.hysteresis) {
          j["on_level_Nms"] = u.levels.on_level;
          j["off_level_Nms"] = u.levels.off_level;
        }
        un.push_back(j);
      }
      for (const auto& u : m.meteor_relays)
        un.push_back({{"name", u.name}, {"kind", "meteor"}, {"on_level_Nms", u.params.momentum.on_level}, {"off_level_Nms", u.params.momentum.off_level}});
      for (std::size_t k = 0; k < m.gravity_unloadings.size(); ++k) {
        const auto& g = m.gravity_unloadings[k];
        const auto& rec = sys_.gravity_unloading_record(k);
        nlohmann::json j{{"name", g.name}, {"kind", "gravity_gradient"}, {"on_level_Nms", g.on_level_Nms}, {"manoeuvres", rec.manoeuvres}};
        if (rec.manoeuvres > 0)
          j["last"] = {{"started_at_s", rec.started_at_s}, {"stored_momentum_Nms", rec.stored_momentum_Nms}, {"offset_rad", rec.plan.offset_rad},
                       {"torque_Nm", rec.plan.torque_Nm}, {"hold_time_s", rec.plan.hold_time_s}, {"turn_time_s", rec.plan.turn_time_s},
                       {"total_time_s", rec.plan.total_time_s}};
        un.push_back(j);
      }
      double energy = 0.0, propellant = 0.0;
      for (std::size_t k = 0; k < m.magnetorquers.size(); ++k) energy += sys_.magnetorquer_record(k).energy_J;
      const bool have_x = r.x_end.size() == static_cast<Eigen::Index>(sys_.layout().size());
      for (std::size_t k = 0; k < m.tanks.size(); ++k) propellant += m.tanks[k].propellant_kg - (have_x ? sys_.tank_propellant_kg(r.x_end, k) : m.tanks[k].propellant_kg);
      const double per_day = r.t_end_s > 0 ? 86400.0 / r.t_end_s : 0.0;
      results["unloading_budget"] = {{"duration_s", r.t_end_s},
                                     {"max_wheel_momentum_N_m_s", max_h_},
                                     {"magnetorquer_energy_J", energy},
                                     {"magnetorquer_energy_J_per_day", energy * per_day},
                                     {"propellant_kg", propellant},
                                     {"propellant_kg_per_day", propellant * per_day}};
    }
    arrays_.write(results);  // solar arrays (issue 16)
    // Magnetorquers (issue 16): the coils' energy over the run (power held over each tick), how
    // often the command saturated, the largest dipole made.
    if (!m.magnetorquers.empty()) {
      nlohmann::json mtq = nlohmann::json::array();
      for (std::size_t k = 0; k < m.magnetorquers.size(); ++k) {
        const auto& rec = sys_.magnetorquer_record(k);
        nlohmann::json coils = nlohmann::json::array();
        for (const auto& c : m.magnetorquers[k].coils.coils)
          coils.push_back({{"name", c.name}, {"axis_B", {c.axis_B.x(), c.axis_B.y(), c.axis_B.z()}}, {"max_dipole_Am2", c.max_dipole_Am2}});
        mtq.push_back({{"name", m.magnetorquers[k].name}, {"coils", coils}, {"energy_J", rec.energy_J}, {"latches", rec.latches},
                       {"saturated_fraction", rec.latches > 0 ? static_cast<double>(rec.saturated_latches) / rec.latches : 0.0},
                       {"max_dipole_norm_Am2", rec.max_dipole_norm_Am2}});
      }
      results["magnetorquers"] = mtq;
    }
    // CMGs (issue 15): each gimbal's largest latched rate against its limit and its final angle, the
    // CMGs' largest momentum, each steering module's smallest det(A A^T) and rate scale
    if (!m.cmgs.empty()) {
      nlohmann::json cmgs = nlohmann::json::array();
      const bool have_x = r.x_end.size() == static_cast<Eigen::Index>(sys_.state_size());
      for (std::size_t k = 0; k < m.cmgs.size(); ++k) {
        nlohmann::json c{{"name", m.cmgs[k].name}, {"max_abs_rate_rad_s", cmg_max_rate_[k]},
                         {"rate_limit_rad_s", m.cmgs[k].params.gimbal_rate_limit_rad_s}};
        if (have_x) c["final_angle_rad"] = sys_.cmg_angle_rad(r.x_end, k);
        cmgs.push_back(c);
      }
      // ---- the cluster's geometry, for the report's momentum envelope (issue 15)
      for (std::size_t k = 0; k < m.cmgs.size(); ++k) {
        const auto& p = m.cmgs[k].params;
        cmgs[k]["momentum_N_m_s"] = p.momentum_Nms;
        cmgs[k]["gimbal_axis_B"] = {p.gimbal_axis_B.x(), p.gimbal_axis_B.y(), p.gimbal_axis_B.z()};
        cmgs[k]["spin_ref_B"] = {p.spin_ref_B.x(), p.spin_ref_B.y(), p.spin_ref_B.z()};
        if (m.cmgs[k].inner.present) {  // a double gimbal: g sweeps the sphere, its envelope is the ball of radius G
          const Vec3& a = m.cmgs[k].inner.axis0_B;
          cmgs[k]["inner_axis_B"] = {a.x(), a.y(), a.z()};
          if (have_x) cmgs[k]["final_inner_angle_rad"] = sys_.cmg_inner_angle_rad(r.x_end, k);
        }
      }
      results["cmgs"] = cmgs;
      results["cmg_momentum"] = {{"max_norm_N_m_s", max_h_cmg_}};
      if (have_x) results["cmg_momentum"]["motors_work_J"] = sys_.cmg_work_J(r.x_end);
      nlohmann::json steer = nlohmann::json::array();
      for (std::size_t i = 0; i < m.cmg_steerings.size(); ++i)
        steer.push_back({{"name", m.cmg_steerings[i].name}, {"min_gram_determinant", steer_min_gram_[i]}, {"min_scale", steer_min_scale_[i]}});
      // ---- DGCMG / VSCMG steering (issue 15): the law, the lock guard's limit and the CMGs (the report's inner-angle plot)
      for (std::size_t i = 0; i < m.cmg_steerings.size(); ++i) {
        const sc::CmgSteeringModule& st = m.cmg_steerings[i];
        if (st.double_gimbal) steer[i]["inner_limit_rad"] = st.lock_guard.limit_rad;
        if (st.double_gimbal || st.law == sc::CmgSteeringLaw::Vscmg) {
          steer[i]["kind"] = st.double_gimbal ? "dgcmg" : "vscmg";
          nlohmann::json names = nlohmann::json::array();
          for (const std::size_t c : st.cmgs) names.push_back(m.cmgs[c].name);
          steer[i]["cmgs"] = names;
        }
      }
      if (!steer.empty()) results["cmg_steering"] = steer;
    }
    std::map<std::string, int> counts;
    for (const sim::EventRecord& ev : r.events) counts[ev.name]++;
    results["event_counts"] = counts;
  }

 private:
  const sc::SpacecraftSystem& sys_;
  double t_final_;
  std::vector<double> max_speed_, max_err_half_;
  std::vector<std::size_t> omega_offset_;
  double max_h_ = 0.0;
  Vec3 final_h_ = Vec3::Zero();
  std::vector<double> cmg_max_rate_, steer_min_gram_, steer_min_scale_;
  double max_h_cmg_ = 0.0;
  SolarArrayStats arrays_{sys_};  // solar arrays (issue 16)
};

class SpacecraftJob final : public Job {
 public:
  SpacecraftJob(SpacecraftSetup s, const CommonSpec& c)
      : Job(c), setup_(std::move(s)), system_(setup_.model), monitor_(system_, c.run.t_final_s) {
    x0_ = system_.initial_state(setup_.orbit, setup_.q_BI, setup_.w_B);
  }
  sim::HybridSystem& system() override { return system_; }
  sim::Vector initial_state() const override { return x0_; }
  std::vector<sim::Observer*> observers() override { return {&monitor_}; }
  void add_results(const sim::RunResult& r, nlohmann::json& results, std::vector<std::string>& warnings) const override {
    monitor_.write(r, results);
    // ---- the first MEKF's NEES at the end (issue 13): the campaign metrics mekf_*_nees
    double nees_attitude = 0, nees_bias = 0;
    if (!system_.model().mekfs.empty() && r.x_end.size() > 0 && system_.mekf_nees(0, r.t_end_s, r.x_end, nees_attitude, nees_bias))
      results["mekf"] = {{"name", system_.model().mekfs[0].name}, {"attitude_nees", nees_attitude}, {"bias_nees", nees_bias}};
    for (const sim::EventRecord& ev : r.events)
      if (ev.name == "sc.ground") warnings.push_back("the spacecraft reached the ground (altitude 0) at t = " + format_number(ev.t_s) + " s");
    for (std::size_t k = 0; k < system_.model().wheels.size(); ++k) {
      const long n = system_.wheel_transitions(k).limit_reached;
      if (n > 0)
        warnings.push_back("wheel " + system_.model().wheels[k].params.name + " reached its speed limit " + std::to_string(n) +
                           " time(s): the momentum needs unloading");
    }
  }

 private:
  SpacecraftSetup setup_;
  sc::SpacecraftSystem system_;
  sim::Vector x0_;
  mutable SpacecraftMonitor monitor_;
};

}  // namespace

SpacecraftSetup load_spacecraft_file(const std::string& file, sim::RunOptions* options) {
  const LoadedScenario loaded = load_scenario_file(file, builtin_registry());
  const Node root = Node::load_file(file);
  if (loaded.common.kind != "spacecraft") root.child("kind").fail("kind spacecraft", loaded.common.kind);
  if (options) *options = loaded.job->run_options();
  return read_spacecraft_setup(root.with_known_keys(common_table(builtin_registry().names()).keys()), loaded.common.run.t_final_s);
}

KindInfo spacecraft_kind() {
  return {"spacecraft",
          "The attitude-control assembly: one rigid body on its orbit with reaction wheels, sensors and flight software wired by name.",
          &kind_doc(), [](const Node& root, const CommonSpec& common) -> std::unique_ptr<Job> {
            return std::make_unique<SpacecraftJob>(read_spacecraft_setup(root, common.run.t_final_s), common);
          }};
}

}  // namespace kosmodyn::scenario
