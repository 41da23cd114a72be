#include "kosmodyn/control/slew_design.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

using detail::fail;
using detail::require_positive;

const char* slew_kind_name(SlewKind kind) {
  switch (kind) {
    case SlewKind::Trapezoid: return "trapezoid";
    case SlewKind::BangBang: return "bang_bang";
    case SlewKind::MinimumPeakPower: return "minimum_peak_power";
  }
  return "?";
}

std::optional<SlewKind> slew_kind_from_name(std::string_view name) {
  for (SlewKind k : {SlewKind::Trapezoid, SlewKind::BangBang, SlewKind::MinimumPeakPower})
    if (name == slew_kind_name(k)) return k;
  return std::nullopt;
}

double slew_accel_time_s(SlewKind kind, double duration_s, double trapezoid_accel_time_s) {
  require_positive("slew_accel_time_s", "duration_s", duration_s);
  switch (kind) {
    case SlewKind::BangBang: return 0.5 * duration_s;                 // book §4.7: t1 = t_n/2
    case SlewKind::MinimumPeakPower: return duration_s / 3.0;         // book §4.7: t1 = t_n/3
    case SlewKind::Trapezoid: break;
  }
  const double t1 = trapezoid_accel_time_s;
  if (!std::isfinite(t1) || !(t1 > 0.0) || !(t1 <= 0.5 * duration_s))
    fail("slew_accel_time_s", "accel_time_s", "in (0, duration_s/2] = (0, " + std::to_string(0.5 * duration_s) + "] s", t1);
  return t1;
}

SlewPlan plan_slew(SlewKind kind, double angle_rad, double duration_s, double trapezoid_accel_time_s) {
  if (!std::isfinite(angle_rad) || angle_rad == 0.0) fail("plan_slew", "angle_rad", "finite and non-zero", angle_rad);
  require_positive("plan_slew", "duration_s", duration_s);
  SlewPlan p;
  p.kind = kind;
  p.angle_rad = angle_rad;
  p.duration_s = duration_s;
  p.accel_time_s = slew_accel_time_s(kind, duration_s, trapezoid_accel_time_s);
  p.coast_rate_rad_s = std::abs(angle_rad) / (duration_s - p.accel_time_s);  // book §4.7: phi_n = omega_n (t_n - t1)
  p.accel_rad_s2 = p.coast_rate_rad_s / p.accel_time_s;                      // book §4.7: eps = omega_n / t1
  return p;
}

SlewLoads slew_loads(const SlewPlan& plan, double I, std::optional<double> I_M) {
  require_positive("slew_loads", "inertia_kgm2", I);
  require_positive("slew_loads", "plan.coast_rate_rad_s", plan.coast_rate_rad_s);
  require_positive("slew_loads", "plan.accel_time_s", plan.accel_time_s);
  const double w_n = plan.coast_rate_rad_s, t1 = plan.accel_time_s;
  SlewLoads l;
  l.peak_torque_Nm = I * w_n / t1;         // (4.12) M = I omega_n / t1
  l.peak_momentum_Nms = I * w_n;           // (4.12) H = I omega_n
  l.body_energy_J = 0.5 * I * w_n * w_n;   // §4.7 T = 1/2 I omega_n^2
  if (I_M) {
    require_positive("slew_loads", "wheel_inertia_kgm2", *I_M);
    SlewWheelEnergy e;
    e.wheel_speed_rad_s = I * w_n / *I_M;                      // §4.7 |Omega_M| = I omega_n / I_M, from (4.11)
    e.wheel_energy_J = 0.5 * I * I * w_n * w_n / *I_M;          // (4.12) T_m = 1/2 I^2 omega_n^2 / I_M
    e.peak_power_W = I * I * w_n * w_n / (*I_M * t1);          // (4.12) N = I^2 omega_n^2 / (I_M t1)
    e.spin_up_work_J = l.body_energy_J + e.wheel_energy_J;     // §4.7 T + T_M
    e.peak_motor_power_W = e.peak_power_W * (1.0 + *I_M / I);  // M (Omega_m + omega_n): relative speed
    e.energy_ratio = 1.0 + I / *I_M;                           // §4.7 n = 1 + I/I_M
    e.efficiency = 1.0 / e.energy_ratio;                       // §4.7 eta = 1/n
    l.wheel = e;
  }
  return l;
}

SlewCoefficients slew_coefficients(double x) {
  if (!std::isfinite(x) || !(x >= 0.0) || !(x <= 0.5)) fail("slew_coefficients", "accel_fraction", "in [0, 1/2]", x);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double r = 1.0 - x;  // (t_n - t1)/t_n
  SlewCoefficients c;
  // (4.12) with omega_n = phi_n/(t_n - t1), divided by the book's units of V8
  c.torque = x > 0.0 ? 1.0 / (x * r) : kInf;
  c.momentum = 1.0 / r;
  c.energy = 0.5 / (r * r);
  c.power = x > 0.0 ? 1.0 / (x * r * r) : kInf;
  return c;
}

double minimum_slew_time_s(double I, double angle_rad, double M) {
  require_positive("minimum_slew_time_s", "inertia_kgm2", I);
  require_positive("minimum_slew_time_s", "torque_Nm", M);
  if (!std::isfinite(angle_rad)) fail("minimum_slew_time_s", "angle_rad", "finite", angle_rad);
  return 2.0 * std::sqrt(I * std::abs(angle_rad) / M);  // book §3.5, §4.7 (I for the printed "I", digest §7 item 7)
}

double minimum_slew_time_s(double I, double angle_rad, double M, double H) {
  require_positive("minimum_slew_time_s", "inertia_kgm2", I);
  require_positive("minimum_slew_time_s", "torque_Nm", M);
  require_positive("minimum_slew_time_s", "momentum_Nms", H);
  if (!std::isfinite(angle_rad)) fail("minimum_slew_time_s", "angle_rad", "finite", angle_rad);
  return slew_duration_s(SlewProfile{angle_rad, H / I, M / I});  // book §4.8.1: omega_n = H/I, eps = M/I
}

SlewState slew_state(const SlewPlan& plan, double I, double tau_s) {
  require_positive("slew_state", "inertia_kgm2", I);
  const SlewSample s = slew_sample(plan.profile(), tau_s);
  SlewState out;
  out.angle_rad = s.angle;
  out.rate_rad_s = s.rate;
  out.accel_rad_s2 = s.accel;
  out.torque_Nm = I * s.accel;            // I omega' = M
  out.wheel_momentum_Nms = -I * s.rate;   // (4.11) I omega = -I_M Omega
  return out;
}

double slew_wheel_power_W(const SlewState& s, double I, double I_M) {
  require_positive("slew_wheel_power_W", "inertia_kgm2", I);
  require_positive("slew_wheel_power_W", "wheel_inertia_kgm2", I_M);
  // d/dt (H^2 / (2 I_M)) = (H / I_M) dH/dt = (H / I_M)(-M)
  return -(s.wheel_momentum_Nms / I_M) * s.torque_Nm;
}

}  // namespace kosmodyn::control
