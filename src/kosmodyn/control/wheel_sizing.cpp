#include "kosmodyn/control/wheel_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/control/argument_checks.hpp"
#include "kosmodyn/control/linear_loop.hpp"
#include "kosmodyn/models/orbit/elements.hpp"

namespace kosmodyn::control {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;

using detail::fail;
using detail::require_finite;
using detail::require_positive;

/// printf into a std::string (the report's numbers, 4 significant digits unless told).
template <typename... A>
std::string fmt(const char* f, A... a) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

}  // namespace

// ---- slews ---------------------------------------------------------------------------------------

SlewSizing size_for_slew(const SlewSizingRequest& r) {
  require_positive("size_for_slew", "inertia_kgm2", r.inertia_kgm2);
  SlewSizing s;
  s.request = r;
  auto add = [&](SlewKind kind, double t1) {
    SlewCase c;
    c.plan = plan_slew(kind, r.angle_rad, r.duration_s, t1);
    c.loads = slew_loads(c.plan, r.inertia_kgm2, r.wheel_inertia_kgm2);
    s.cases.push_back(c);
  };
  add(SlewKind::BangBang, 0.0);
  add(SlewKind::MinimumPeakPower, 0.0);
  if (r.accel_time_s) add(SlewKind::Trapezoid, *r.accel_time_s);
  if (r.kind == SlewKind::Trapezoid && !r.accel_time_s)
    throw std::invalid_argument("control::size_for_slew: the trapezoid profile needs accel_time_s");
  for (std::size_t i = 0; i < s.cases.size(); ++i)
    if (s.cases[i].plan.kind == r.kind) s.chosen = i;
  // book §4.8.1: H >= I omega_n, M >= I omega_n / t1
  s.required_momentum_Nms = s.cases[s.chosen].loads.peak_momentum_Nms;
  s.required_torque_Nm = s.cases[s.chosen].loads.peak_torque_Nm;
  return s;
}

// ---- stabilisation -------------------------------------------------------------------------------

StabilisationSizing size_for_stabilisation(const StabilisationRequest& r) {
  require_positive("size_for_stabilisation", "inertia_kgm2", r.inertia_kgm2);
  require_positive("size_for_stabilisation", "natural_frequency_rad_s", r.natural_frequency_rad_s);
  require_positive("size_for_stabilisation", "linear_zone_rad", r.linear_zone_rad);
  require_positive("size_for_stabilisation", "damping", r.damping);
  StabilisationSizing s;
  s.request = r;
  const double nu = r.natural_frequency_rad_s;
  s.stiffness_Nm_per_rad = r.inertia_kgm2 * nu * nu;          // book §4.8.2: nu^2 = k1 k_M / I
  s.max_torque_Nm = s.stiffness_Nm_per_rad * r.linear_zone_rad;  // book §4.8.2: M_max = I nu^2 phi_lin
  s.settling_time_s = second_order_settling_time_s(nu, r.damping, 0.05);
  if (r.damping < 1.0) s.transient_time_s = second_order_book_transient_time_s(nu, r.damping);
  if (r.torque_ratio) {
    if (!std::isfinite(*r.torque_ratio) || !(*r.torque_ratio >= 1.0)) fail("size_for_stabilisation", "torque_ratio", "finite and >= 1", *r.torque_ratio);
    s.threshold_torque_Nm = s.max_torque_Nm / *r.torque_ratio;                 // book §4.8.1: n = M_max / M_min
    s.threshold_error_rad = *s.threshold_torque_Nm / s.stiffness_Nm_per_rad;   // book §4.8.2: Delta phi = M_min/(k1 k_m)
  }
  if (r.disturbance_Nm) {
    require_finite("size_for_stabilisation", "disturbance_Nm", *r.disturbance_Nm);
    s.static_error_rad = pd_static_error_rad(*r.disturbance_Nm, s.stiffness_Nm_per_rad, 1.0);  // book §4.8.2: M_b/(k1 k_m)
  }
  return s;
}

// ---- orbital-frame hold --------------------------------------------------------------------------

namespace {
void check_orbital(const char* function, const OrbitalMomentumRequest& r) {
  require_positive(function, "orbital_rate_rad_s", r.orbital_rate_rad_s);
  require_finite(function, "Ixy_kgm2", r.Ixy_kgm2);
  require_finite(function, "Ixz_kgm2", r.Ixz_kgm2);
  require_finite(function, "Iyz_kgm2", r.Iyz_kgm2);
}
}  // namespace

OrbitalMomentumSizing size_for_orbital_hold(const OrbitalMomentumRequest& r) {
  check_orbital("size_for_orbital_hold", r);
  if (!std::isfinite(r.unload_interval_s) || !(r.unload_interval_s >= 0.0))
    fail("size_for_orbital_hold", "unload_interval_s", "finite and >= 0", r.unload_interval_s);
  const double w0 = r.orbital_rate_rad_s;
  OrbitalMomentumSizing s;
  s.request = r;
  s.A_Nms = -4.0 * r.Iyz_kgm2 * w0;  // (4.14): A = -4 I_yz omega0
  s.B_Nms = r.Ixz_kgm2 * w0;         // (4.14): B = I_xz omega0
  s.centre_Nms = {-s.B_Nms, s.A_Nms};
  s.radius_Nms = std::hypot(s.A_Nms, s.B_Nms);  // omega0 sqrt(16 I_yz^2 + I_xz^2) (digest §7 item 23)
  s.peak_x_Nms = std::abs(s.B_Nms) + s.radius_Nms;  // the circle through H = 0 (digest §7 item 24)
  s.peak_y_Nms = std::abs(s.A_Nms) + s.radius_Nms;
  s.xy_torque_Nm = w0 * s.radius_Nms;
  s.z_torque_Nm = 3.0 * w0 * w0 * r.Ixy_kgm2;  // (2.21) with gamma = (0, 1, 0): M_gz = 3 omega0^2 I_xy (digest §7 item 22)
  s.z_growth_Nms = std::abs(s.z_torque_Nm) * r.unload_interval_s;  // H_z,max > M_gz t_p (digest §7 item 23)
  s.orbit_period_s = 2.0 * kPi / w0;
  return s;
}

Eigen::Vector3d orbital_wheel_momentum_book_a(const OrbitalMomentumRequest& r, double t) {
  check_orbital("orbital_wheel_momentum_book_a", r);
  require_finite("orbital_wheel_momentum_book_a", "t_s", t);
  const double w0 = r.orbital_rate_rad_s;
  const double A = -4.0 * r.Iyz_kgm2 * w0, B = r.Ixz_kgm2 * w0;  // (4.14)
  const double c = std::cos(w0 * t), sn = std::sin(w0 * t);
  // book §4.8.3, the solution of (4.14)-(4.15) from H(0) = 0, and H_z = integral of M_gz
  return {B * c + A * sn - B, B * sn - A * c + A, 3.0 * w0 * w0 * r.Ixy_kgm2 * t};
}

double circular_orbit_rate_rad_s(double altitude_m, const models::orbit::CentralBody& body) {
  require_positive("circular_orbit_rate_rad_s", "altitude_m", altitude_m);
  models::orbit::validate(body);
  return models::orbit::circular_orbit_rate(body.radius_m + altitude_m, body.mu_m3_s2);  // book eq. (2.20)
}

// ---- all together ----------------------------------------------------------------------------------

WheelSizing size_wheels(const WheelSizingRequest& r) {
  if (!r.slew && !r.stabilisation && !r.orbital)
    throw std::invalid_argument("control::size_wheels: give at least one of slew, stabilisation, orbital");
  WheelSizing s;
  auto need = [&](double H, double M, const char* mode) {
    if (H > s.required_momentum_Nms) {
      s.required_momentum_Nms = H;
      s.momentum_driver = mode;
    }
    if (M > s.required_torque_Nm) {
      s.required_torque_Nm = M;
      s.torque_driver = mode;
    }
  };
  if (r.slew) {
    s.slew = size_for_slew(*r.slew);
    need(s.slew->required_momentum_Nms, s.slew->required_torque_Nm, "slew");
  }
  if (r.stabilisation) {
    s.stabilisation = size_for_stabilisation(*r.stabilisation);
    need(0.0, s.stabilisation->max_torque_Nm, "stabilisation");
  }
  if (r.orbital) {
    s.orbital = size_for_orbital_hold(*r.orbital);
    const OrbitalMomentumSizing& o = *s.orbital;
    need(std::max({o.peak_x_Nms, o.peak_y_Nms, o.z_growth_Nms}), std::max(o.xy_torque_Nm, std::abs(o.z_torque_Nm)), "orbital");
  }
  return s;
}

std::string wheel_sizing_report(const WheelSizing& s) {
  std::string out = "Wheel sizing (Vasiliev 2009, book §4.7-§4.8; SI units)\n";
  if (s.slew) {
    const SlewSizingRequest& q = s.slew->request;
    out += fmt("\nSlew (§4.7, §4.8.1): phi_n = %.6g rad (%.6g deg) in t_n = %.6g s, I = %.6g kg m^2", q.angle_rad, q.angle_rad * kDeg,
               q.duration_s, q.inertia_kgm2);
    out += q.wheel_inertia_kgm2 ? fmt(", wheel I_M = %.6g kg m^2\n", *q.wheel_inertia_kgm2) : std::string("\n");
    out += fmt("  %-20s %9s %11s %11s %11s %11s %11s\n", "profile", "t1 [s]", "w_n [rad/s]", "M [N m]", "H [N m s]", "T_m [J]", "N [W]");
    for (std::size_t i = 0; i < s.slew->cases.size(); ++i) {
      const SlewCase& c = s.slew->cases[i];
      const auto& w = c.loads.wheel;
      out += fmt("  %-20s %9.4g %11.4g %11.4g %11.4g %11s %11s%s\n", slew_kind_name(c.plan.kind), c.plan.accel_time_s,
                 c.plan.coast_rate_rad_s, c.loads.peak_torque_Nm, c.loads.peak_momentum_Nms,
                 w ? fmt("%.4g", w->wheel_energy_J).c_str() : "-", w ? fmt("%.4g", w->peak_power_W).c_str() : "-",
                 i == s.slew->chosen ? "  <- sized" : "");
    }
    if (const auto& w = s.slew->cases[s.slew->chosen].loads.wheel) {
      out += fmt("  wheel speed %.4g rad/s; motor: spin-up work T + T_m = %.4g J, peak power %.4g W; energy ratio n = 1 + I/I_M = %.4g\n",
                 w->wheel_speed_rad_s, w->spin_up_work_J, w->peak_motor_power_W, w->energy_ratio);
    }
    out += fmt("  requirement: H >= I w_n = %.4g N m s, M >= I w_n / t1 = %.4g N m\n", s.slew->required_momentum_Nms,
               s.slew->required_torque_Nm);
  }
  if (s.stabilisation) {
    const StabilisationSizing& t = *s.stabilisation;
    const StabilisationRequest& q = t.request;
    out += fmt("\nStabilisation (§4.8.2): I = %.6g kg m^2, nu = %.6g rad/s, phi_lin = %.6g rad (%.6g deg)\n", q.inertia_kgm2,
               q.natural_frequency_rad_s, q.linear_zone_rad, q.linear_zone_rad * kDeg);
    out += fmt("  k1 k_m = I nu^2 = %.4g N m/rad; M_max = I nu^2 phi_lin = %.4g N m\n", t.stiffness_Nm_per_rad, t.max_torque_Nm);
    out += fmt("  5 %% settling time %.4g s at xi = %.4g", t.settling_time_s, q.damping);
    out += t.transient_time_s ? fmt(" (book t_n = %.4g s)\n", *t.transient_time_s) : std::string("\n");
    if (t.threshold_torque_Nm)
      out += fmt("  torque ratio n = %.6g: step M_min = M_max/n = %.4g N m, static error M_min/(k1 k_m) = %.4g rad (%.4g deg)\n",
                 *q.torque_ratio, *t.threshold_torque_Nm, *t.threshold_error_rad, *t.threshold_error_rad * kDeg);
    if (t.static_error_rad)
      out += fmt("  disturbance M_b = %.4g N m: static error M_b/(k1 k_m) = %.4g rad (%.4g deg)\n", *q.disturbance_Nm, *t.static_error_rad,
                 *t.static_error_rad * kDeg);
  }
  if (s.orbital) {
    const OrbitalMomentumSizing& o = *s.orbital;
    const OrbitalMomentumRequest& q = o.request;
    out += fmt("\nOrbital-frame hold (§4.8.3): omega0 = %.6g rad/s (period %.6g s), I_xy = %.6g, I_xz = %.6g, I_yz = %.6g kg m^2\n",
               q.orbital_rate_rad_s, o.orbit_period_s, q.Ixy_kgm2, q.Ixz_kgm2, q.Iyz_kgm2);
    out += fmt("  x-y circle: centre (%.4g, %.4g) N m s, radius w0 sqrt(16 I_yz^2 + I_xz^2) = %.4g N m s\n", o.centre_Nms.x(),
               o.centre_Nms.y(), o.radius_Nms);
    out += fmt("  peaks from H = 0: |H_x| <= %.4g, |H_y| <= %.4g N m s; torque up to %.4g N m\n", o.peak_x_Nms, o.peak_y_Nms,
               o.xy_torque_Nm);
    out += fmt("  z: M_gz = 3 w0^2 I_xy = %.4g N m; H_z growth over t_p = %.6g s: %.4g N m s\n", o.z_torque_Nm, q.unload_interval_s,
               o.z_growth_Nms);
  }
  out += fmt("\nRequirement: H >= %.4g N m s (%s), M >= %.4g N m (%s)\n", s.required_momentum_Nms,
             s.momentum_driver.empty() ? "-" : s.momentum_driver.c_str(), s.required_torque_Nm,
             s.torque_driver.empty() ? "-" : s.torque_driver.c_str());
  return out;
}

}  // namespace kosmodyn::control
