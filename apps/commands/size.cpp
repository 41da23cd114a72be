// kosmodyn size wheels --inertia I --slew-angle-deg PHI --slew-time-s T [options] [--json]
// The reaction-wheel sizing calculators of book §4.7-§4.8 (control/wheel_sizing.hpp): parses and
// range-checks the options, calls the library, prints its text report (or JSON). No physics here.
// Exit 0, or 2 with one line on stderr for a bad option.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "kosmodyn/control/wheel_sizing.hpp"

namespace kosmodyn::cli {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

/// A validator for a number in a range; the message names the option (CLI11 prefixes it).
CLI::Validator number_in(const std::string& what, double lo, double hi, bool lo_open, bool hi_open) {
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) return "expected a finite number, got '" + s + "'";
        const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
        return ok ? std::string() : "expected " + what + ", got " + s;
      },
      what);
}
const double kInf = std::numeric_limits<double>::infinity();
CLI::Validator positive() { return number_in("a number > 0", 0.0, kInf, true, true); }
CLI::Validator finite() { return number_in("a finite number", -kInf, kInf, true, true); }

struct SizeArgs {
  double inertia = 0, slew_angle_deg = 0, slew_time = 0;
  std::optional<double> accel_time, wheel_inertia;
  std::string profile;
  std::optional<double> nu, phi_lin_deg, torque_ratio, disturbance, damping;
  std::optional<double> altitude_km, ixy, ixz, iyz, period_count;
  std::string constants = "modern";
  bool json = false;
};

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

[[noreturn]] void bad(const std::string& msg) { throw CLI::ValidationError("size wheels", msg); }

control::WheelSizingRequest request_of(const SizeArgs& a) {
  control::WheelSizingRequest q;
  control::SlewSizingRequest s;
  s.inertia_kgm2 = a.inertia;
  s.angle_rad = a.slew_angle_deg * kDegToRad;
  s.duration_s = a.slew_time;
  s.accel_time_s = a.accel_time;
  s.wheel_inertia_kgm2 = a.wheel_inertia;
  if (a.accel_time && !(*a.accel_time <= 0.5 * a.slew_time))
    bad("--accel-time-s: expected at most --slew-time-s / 2 = " + number_text(0.5 * a.slew_time) + " s, got " + number_text(*a.accel_time));
  const std::string profile = !a.profile.empty() ? a.profile : a.accel_time ? "trapezoid" : "minimum_peak_power";
  s.kind = *control::slew_kind_from_name(profile);
  if (s.kind == control::SlewKind::Trapezoid && !a.accel_time) bad("--profile trapezoid needs --accel-time-s");
  q.slew = s;

  if (a.nu.has_value() != a.phi_lin_deg.has_value()) bad("stabilisation needs both --nu and --phi-lin-deg");
  if (!a.nu && (a.torque_ratio || a.disturbance || a.damping)) bad("--torque-ratio, --disturbance-nm and --damping need --nu and --phi-lin-deg");
  if (a.nu) {
    control::StabilisationRequest t;
    t.inertia_kgm2 = a.inertia;
    t.natural_frequency_rad_s = *a.nu;
    t.linear_zone_rad = *a.phi_lin_deg * kDegToRad;
    if (a.damping) t.damping = *a.damping;
    t.torque_ratio = a.torque_ratio;
    t.disturbance_Nm = a.disturbance;
    q.stabilisation = t;
  }

  if (a.altitude_km.has_value() != a.period_count.has_value()) bad("the orbital sizing needs both --orbit-altitude-km and --period-count");
  if (!a.altitude_km && (a.ixy || a.ixz || a.iyz)) bad("--ixy, --ixz and --iyz need --orbit-altitude-km and --period-count");
  if (a.altitude_km) {
    control::OrbitalMomentumRequest o;
    const models::orbit::CentralBody body = a.constants == "book" ? models::orbit::earth_book() : models::orbit::earth_modern();
    o.orbital_rate_rad_s = control::circular_orbit_rate_rad_s(*a.altitude_km * 1e3, body);
    o.Ixy_kgm2 = a.ixy.value_or(0.0);
    o.Ixz_kgm2 = a.ixz.value_or(0.0);
    o.Iyz_kgm2 = a.iyz.value_or(0.0);
    o.unload_interval_s = *a.period_count * 2.0 * std::numbers::pi / o.orbital_rate_rad_s;
    q.orbital = o;
  }
  return q;
}

template <class T>
nlohmann::json opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json json_of(const control::WheelSizing& s) {
  nlohmann::json j;
  if (s.slew) {
    const auto& q = s.slew->request;
    nlohmann::json cases = nlohmann::json::array();
    for (const auto& c : s.slew->cases) {
      nlohmann::json e{{"profile", control::slew_kind_name(c.plan.kind)},
                       {"accel_time_s", c.plan.accel_time_s},
                       {"coast_rate_rad_s", c.plan.coast_rate_rad_s},
                       {"accel_rad_s2", c.plan.accel_rad_s2},
                       {"peak_torque_Nm", c.loads.peak_torque_Nm},
                       {"peak_momentum_Nms", c.loads.peak_momentum_Nms},
                       {"body_energy_J", c.loads.body_energy_J}};
      if (c.loads.wheel) {
        const auto& w = *c.loads.wheel;
        e["wheel_speed_rad_s"] = w.wheel_speed_rad_s;
        e["wheel_energy_J"] = w.wheel_energy_J;
        e["peak_power_W"] = w.peak_power_W;
        e["spin_up_work_J"] = w.spin_up_work_J;
        e["peak_motor_power_W"] = w.peak_motor_power_W;
        e["energy_ratio"] = w.energy_ratio;
      }
      cases.push_back(e);
    }
    j["slew"] = {{"inertia_kgm2", q.inertia_kgm2},
                 {"angle_rad", q.angle_rad},
                 {"duration_s", q.duration_s},
                 {"wheel_inertia_kgm2", opt(q.wheel_inertia_kgm2)},
                 {"profile", control::slew_kind_name(q.kind)},
                 {"cases", cases},
                 {"required_momentum_Nms", s.slew->required_momentum_Nms},
                 {"required_torque_Nm", s.slew->required_torque_Nm}};
  }
  if (s.stabilisation) {
    const auto& t = *s.stabilisation;
    j["stabilisation"] = {{"inertia_kgm2", t.request.inertia_kgm2},
                          {"natural_frequency_rad_s", t.request.natural_frequency_rad_s},
                          {"linear_zone_rad", t.request.linear_zone_rad},
                          {"damping", t.request.damping},
                          {"torque_ratio", opt(t.request.torque_ratio)},
                          {"disturbance_Nm", opt(t.request.disturbance_Nm)},
                          {"stiffness_Nm_per_rad", t.stiffness_Nm_per_rad},
                          {"max_torque_Nm", t.max_torque_Nm},
                          {"settling_time_s", t.settling_time_s},
                          {"transient_time_s", opt(t.transient_time_s)},
                          {"threshold_torque_Nm", opt(t.threshold_torque_Nm)},
                          {"threshold_error_rad", opt(t.threshold_error_rad)},
                          {"static_error_rad", opt(t.static_error_rad)}};
  }
  if (s.orbital) {
    const auto& o = *s.orbital;
    j["orbital"] = {{"orbital_rate_rad_s", o.request.orbital_rate_rad_s},
                    {"Ixy_kgm2", o.request.Ixy_kgm2},
                    {"Ixz_kgm2", o.request.Ixz_kgm2},
                    {"Iyz_kgm2", o.request.Iyz_kgm2},
                    {"unload_interval_s", o.request.unload_interval_s},
                    {"orbit_period_s", o.orbit_period_s},
                    {"A_Nms", o.A_Nms},
                    {"B_Nms", o.B_Nms},
                    {"centre_Nms", {o.centre_Nms.x(), o.centre_Nms.y()}},
                    {"radius_Nms", o.radius_Nms},
                    {"peak_x_Nms", o.peak_x_Nms},
                    {"peak_y_Nms", o.peak_y_Nms},
                    {"xy_torque_Nm", o.xy_torque_Nm},
                    {"z_torque_Nm", o.z_torque_Nm},
                    {"z_growth_Nms", o.z_growth_Nms}};
  }
  j["required_momentum_Nms"] = s.required_momentum_Nms;
  j["required_torque_Nm"] = s.required_torque_Nm;
  j["momentum_driver"] = s.momentum_driver;
  j["torque_driver"] = s.torque_driver;
  return j;
}

}  // namespace

void add_size_command(CLI::App& app, Action& action) {
  CLI::App* size = app.add_subcommand("size", "Sizing calculators (book §4.7-§4.8)");
  size->require_subcommand(0, 1);
  size->callback([size] {
    if (size->get_subcommands().empty()) throw CLI::ValidationError("size", "expected a calculator (wheels), got none");
  });
  auto a = std::make_shared<SizeArgs>();
  CLI::App* cmd = size->add_subcommand(
      "wheels", "Reaction-wheel momentum and torque for slews, stabilisation and orbital-frame hold (book §4.7-§4.8)");
  cmd->add_option("--inertia", a->inertia, "Spacecraft moment of inertia about the slew/channel axis [kg m^2]")->required()->check(positive());
  cmd->add_option("--slew-angle-deg", a->slew_angle_deg, "Slew angle phi_n [deg]")
      ->required()
      ->check(number_in("an angle in (0, 360] deg", 0.0, 360.0, true, false));
  cmd->add_option("--slew-time-s", a->slew_time, "Slew time t_n [s]")->required()->check(positive());
  cmd->add_option("--accel-time-s", a->accel_time, "Spin-up time t1 of a trapezoidal slew, at most t_n/2 [s]")->check(positive());
  cmd->add_option("--profile", a->profile, "Profile to size for: trapezoid, bang_bang, minimum_peak_power (default: minimum_peak_power, "
                                           "or trapezoid with --accel-time-s)")
      ->check(CLI::IsMember({"trapezoid", "bang_bang", "minimum_peak_power"}));
  cmd->add_option("--wheel-inertia", a->wheel_inertia, "Wheel rotor inertia I_M, for energy and power [kg m^2]")->check(positive());
  cmd->add_option("--nu", a->nu, "Stabilisation: natural frequency nu of the loop [rad/s]")->check(positive());
  cmd->add_option("--phi-lin-deg", a->phi_lin_deg, "Stabilisation: linear zone of the angle sensor [deg]")
      ->check(number_in("an angle in (0, 90] deg", 0.0, 90.0, true, false));
  cmd->add_option("--damping", a->damping, "Stabilisation: damping ratio xi for the transient time (default 0.7071)")->check(positive());
  cmd->add_option("--torque-ratio", a->torque_ratio, "Stabilisation: torque range ratio n = M_max/M_min (book: 100-1000)")
      ->check(number_in("a number >= 1", 1.0, kInf, false, true));
  cmd->add_option("--disturbance-nm", a->disturbance, "Stabilisation: constant disturbance M_b incl. dry friction [N m]")->check(finite());
  cmd->add_option("--orbit-altitude-km", a->altitude_km, "Orbital hold: circular-orbit altitude above the reference radius [km]")
      ->check(positive());
  cmd->add_option("--ixy", a->ixy, "Orbital hold: product of inertia I_xy = sum m x y, F_orb-A body axes [kg m^2]")->check(finite());
  cmd->add_option("--ixz", a->ixz, "Orbital hold: product of inertia I_xz [kg m^2]")->check(finite());
  cmd->add_option("--iyz", a->iyz, "Orbital hold: product of inertia I_yz [kg m^2]")->check(finite());
  cmd->add_option("--period-count", a->period_count, "Orbital hold: orbits between unloadings, t_p = count * 2 pi/omega0")->check(positive());
  cmd->add_option("--constants", a->constants, "Earth constants for omega0: modern (WGS-84) or book (mu = 398602 km^3/s^2, R = 6370 km)")
      ->check(CLI::IsMember({"modern", "book"}));
  cmd->add_flag("--json", a->json, "Print JSON instead of the text report");
  cmd->callback([a, &action] {
    const control::WheelSizingRequest q = request_of(*a);  // cross-option checks: CLI::ValidationError, exit 2
    action = [a, q] {
      control::WheelSizing s;
      try {
        s = control::size_wheels(q);
      } catch (const std::invalid_argument& e) {
        // the options passed their own checks; what the library still refuses is bad input too
        std::cerr << "kosmodyn: size wheels: " << e.what() << "\n";
        return static_cast<int>(kExitBadInput);
      }
      if (a->json) {
        std::cout << json_of(s).dump(2) << "\n";
      } else {
        std::cout << control::wheel_sizing_report(s);
      }
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace kosmodyn::cli
