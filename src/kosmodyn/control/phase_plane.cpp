#include "kosmodyn/control/phase_plane.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

namespace {

using detail::fail;
using detail::require_finite;
using detail::require_positive;

void require_non_negative(const char* function, const char* argument, double value) {
  if (!std::isfinite(value) || !(value >= 0.0)) fail(function, argument, "finite and >= 0", value);
}
void require_nonzero(const char* function, const char* argument, double value) {
  if (!std::isfinite(value) || value == 0.0) fail(function, argument, "finite and != 0", value);
}
void require_gains(const char* function, const RelayGains& g) {
  require_positive(function, "k1", g.k1);
  require_non_negative(function, "k2", g.k2);
  require_positive(function, "sigma_on", g.sigma_on);
  require_positive(function, "sigma_off", g.sigma_off);
  if (!(g.sigma_off <= g.sigma_on)) fail(function, "sigma_off", "<= sigma_on (sigma1 <= sigma2, A1)", g.sigma_off);
}

std::string fmt(const char* f, double a, double b) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

// ---- fuel ---------------------------------------------------------------------------------------

double exhaust_velocity_from_isp(double isp_s, double gravity_m_s2) {
  require_positive("exhaust_velocity_from_isp", "isp_s", isp_s);
  require_positive("exhaust_velocity_from_isp", "gravity_m_s2", gravity_m_s2);
  return gravity_m_s2 * isp_s;  // book_ch1 [E10.2]: q = w/g
}
double isp_from_exhaust_velocity(double exhaust_velocity_m_s, double gravity_m_s2) {
  require_positive("isp_from_exhaust_velocity", "exhaust_velocity_m_s", exhaust_velocity_m_s);
  require_positive("isp_from_exhaust_velocity", "gravity_m_s2", gravity_m_s2);
  return exhaust_velocity_m_s / gravity_m_s2;
}
double mass_flow_kg_s(double thrust_N, double exhaust_velocity_m_s) {
  require_positive("mass_flow_kg_s", "thrust_N", thrust_N);
  require_positive("mass_flow_kg_s", "exhaust_velocity_m_s", exhaust_velocity_m_s);
  return thrust_N / exhaust_velocity_m_s;  // book_ch1 [E10.1] P = m_c w; book §3.5 m_c = P/(g I)
}
double fuel_coefficient_kgs(double inertia_kgm2, double exhaust_velocity_m_s, double arm_m) {
  require_positive("fuel_coefficient_kgs", "inertia_kgm2", inertia_kgm2);
  require_positive("fuel_coefficient_kgs", "exhaust_velocity_m_s", exhaust_velocity_m_s);
  require_positive("fuel_coefficient_kgs", "arm_m", arm_m);
  // book §3.3 after (3.7): U_m = J/(g I L); the OCR prints J/(gL) (digest §7 item 3)
  return inertia_kgm2 / (exhaust_velocity_m_s * arm_m);
}
double fuel_for_rate_change_kg(double fuel_coefficient_kgs, double rate_step_rad_s) {
  require_positive("fuel_for_rate_change_kg", "fuel_coefficient_kgs", fuel_coefficient_kgs);
  require_finite("fuel_for_rate_change_kg", "rate_step_rad_s", rate_step_rad_s);
  return fuel_coefficient_kgs * std::abs(rate_step_rad_s);  // book §3.3: Delta m = U_m Delta phi'
}
double pulse_rate_step_rad_s(double thrust_N, double arm_m, double on_time_s, double inertia_kgm2) {
  require_positive("pulse_rate_step_rad_s", "thrust_N", thrust_N);
  require_positive("pulse_rate_step_rad_s", "arm_m", arm_m);
  require_positive("pulse_rate_step_rad_s", "on_time_s", on_time_s);
  require_positive("pulse_rate_step_rad_s", "inertia_kgm2", inertia_kgm2);
  return thrust_N * arm_m * on_time_s / inertia_kgm2;  // (3.5) J Delta phi' = P L Delta t
}
double impulse_bit_Ns(double thrust_N, double on_time_s) {
  require_positive("impulse_bit_Ns", "thrust_N", thrust_N);
  require_positive("impulse_bit_Ns", "on_time_s", on_time_s);
  return thrust_N * on_time_s;
}
double angular_impulse_bit_Nms(double thrust_N, double arm_m, double on_time_s) {
  require_positive("angular_impulse_bit_Nms", "thrust_N", thrust_N);
  require_positive("angular_impulse_bit_Nms", "arm_m", arm_m);
  require_positive("angular_impulse_bit_Nms", "on_time_s", on_time_s);
  return thrust_N * arm_m * on_time_s;
}

// ---- geometry -----------------------------------------------------------------------------------

double coast_time_s(double rate_rad_s, double phi_from_rad, double phi_to_rad) {
  require_finite("coast_time_s", "rate_rad_s", rate_rad_s);
  require_finite("coast_time_s", "phi_from_rad", phi_from_rad);
  require_finite("coast_time_s", "phi_to_rad", phi_to_rad);
  const double d = phi_to_rad - phi_from_rad;
  if (d == 0.0) return 0.0;
  if (rate_rad_s == 0.0 || d * rate_rad_s < 0.0)
    fail("coast_time_s", "rate_rad_s", "of the sign of phi_to - phi_from (a coast line moves one way)", rate_rad_s);
  return d / rate_rad_s;
}

ParabolicArc arc_through(double accel_rad_s2, double phi_rad, double rate_rad_s) {
  require_nonzero("arc_through", "accel_rad_s2", accel_rad_s2);
  require_finite("arc_through", "phi_rad", phi_rad);
  require_finite("arc_through", "rate_rad_s", rate_rad_s);
  return {accel_rad_s2, 0.5 * rate_rad_s * rate_rad_s - accel_rad_s2 * phi_rad};  // (3.3)
}
double arc_vertex_rad(const ParabolicArc& arc) {
  require_nonzero("arc_vertex_rad", "accel_rad_s2", arc.accel_rad_s2);
  require_finite("arc_vertex_rad", "C_rad2_s2", arc.C_rad2_s2);
  return -arc.C_rad2_s2 / arc.accel_rad_s2;
}
double arc_rate_at(const ParabolicArc& arc, double phi_rad, int branch) {
  require_nonzero("arc_rate_at", "accel_rad_s2", arc.accel_rad_s2);
  require_finite("arc_rate_at", "phi_rad", phi_rad);
  if (branch != 1 && branch != -1) fail("arc_rate_at", "branch", "+1 or -1", branch);
  const double y2 = 2.0 * (arc.accel_rad_s2 * phi_rad + arc.C_rad2_s2);
  // a rounding-level negative at the vertex itself is the vertex
  const double tol = 1e-14 * (std::abs(arc.accel_rad_s2 * phi_rad) + std::abs(arc.C_rad2_s2));
  if (y2 < -tol) fail("arc_rate_at", "phi_rad", "on the arc's side of its vertex", phi_rad);
  return branch * std::sqrt(std::max(0.0, y2));
}
double arc_time_between_rates_s(double accel_rad_s2, double rate_from_rad_s, double rate_to_rad_s) {
  require_nonzero("arc_time_between_rates_s", "accel_rad_s2", accel_rad_s2);
  require_finite("arc_time_between_rates_s", "rate_from_rad_s", rate_from_rad_s);
  require_finite("arc_time_between_rates_s", "rate_to_rad_s", rate_to_rad_s);
  const double t = (rate_to_rad_s - rate_from_rad_s) / accel_rad_s2;
  if (t < 0.0) fail("arc_time_between_rates_s", "rate_to_rad_s", "reached forward in time (sign of eps)", rate_to_rad_s);
  return t;
}
double arc_time_to_angle_s(double accel_rad_s2, double phi_rad, double rate_rad_s, double phi_to_rad) {
  require_finite("arc_time_to_angle_s", "accel_rad_s2", accel_rad_s2);
  require_finite("arc_time_to_angle_s", "phi_rad", phi_rad);
  require_finite("arc_time_to_angle_s", "rate_rad_s", rate_rad_s);
  require_finite("arc_time_to_angle_s", "phi_to_rad", phi_to_rad);
  const double d = phi_to_rad - phi_rad;
  if (d == 0.0) return 0.0;
  if (accel_rad_s2 == 0.0) return coast_time_s(rate_rad_s, phi_rad, phi_to_rad);
  // 1/2 eps t^2 + y t - d = 0; roots t = (-y +- sqrt(y^2 + 2 eps d))/eps, the smallest >= 0
  const double disc = rate_rad_s * rate_rad_s + 2.0 * accel_rad_s2 * d;
  if (disc < 0.0) fail("arc_time_to_angle_s", "phi_to_rad", "reachable (before the arc's vertex)", phi_to_rad);
  const double s = std::sqrt(disc);
  // cancellation-free pair: q = -(y + sign(y) s)/2... written for the two roots directly
  const double qq = -0.5 * (rate_rad_s + std::copysign(s, rate_rad_s));
  double r1 = qq / (0.5 * accel_rad_s2);
  double r2 = (qq != 0.0) ? -d / qq : r1;
  if (r1 > r2) std::swap(r1, r2);
  if (r1 >= 0.0) return r1;
  if (r2 >= 0.0) return r2;
  fail("arc_time_to_angle_s", "phi_to_rad", "reached forward in time", phi_to_rad);
}

double relay_tau_s(const RelayGains& g) {
  require_gains("relay_tau_s", g);
  return g.k2 / g.k1;  // (3.4)
}
SwitchingLines switching_lines(const RelayGains& g) {
  require_gains("switching_lines", g);
  const double tau = g.k2 / g.k1, phi2 = g.sigma_on / g.k1, phi1 = g.sigma_off / g.k1;
  return {{+1, true, +phi2, tau}, {-1, true, -phi2, tau}, {+1, false, +phi1, tau}, {-1, false, -phi1, tau}};
}
double line_phi_at_rate(const SwitchingLine& line, double rate_rad_s) {
  require_finite("line_phi_at_rate", "rate_rad_s", rate_rad_s);
  return line.phi_axis_rad - line.tau_s * rate_rad_s;
}
double line_rate_at_phi(const SwitchingLine& line, double phi_rad) {
  require_finite("line_rate_at_phi", "phi_rad", phi_rad);
  if (line.vertical()) fail("line_rate_at_phi", "line.tau_s", "> 0 (a vertical line, tau = 0, has no rate at phi)", line.tau_s);
  return (line.phi_axis_rad - phi_rad) / line.tau_s;
}
double line_slope(const SwitchingLine& line) {
  if (line.vertical()) fail("line_slope", "line.tau_s", "> 0 (tau = 0: the line is vertical)", line.tau_s);
  return -1.0 / line.tau_s;
}

bool pulse_damps(double phi_on_rad, double phi_off_rad, int torque_sign) {
  require_finite("pulse_damps", "phi_on_rad", phi_on_rad);
  require_finite("pulse_damps", "phi_off_rad", phi_off_rad);
  if (torque_sign != 1 && torque_sign != -1) fail("pulse_damps", "torque_sign", "+1 or -1", torque_sign);
  return (phi_on_rad - phi_off_rad) * torque_sign > 0.0;  // digest §1.3 item 5
}
bool sliding(double rate_rad_s, double accel_rad_s2, double tau_s) {
  require_finite("sliding", "rate_rad_s", rate_rad_s);
  require_positive("sliding", "accel_rad_s2", accel_rad_s2);
  require_non_negative("sliding", "tau_s", tau_s);
  return std::abs(rate_rad_s) < accel_rad_s2 * tau_s;  // digest §1.3 item 6 [derived]
}

// ---- two-sided cycle ----------------------------------------------------------------------------

TwoSidedCycle two_sided_cycle(double phi0_rad, double rate_step_rad_s, double rate1_rad_s, double fuel_coefficient_kgs) {
  require_positive("two_sided_cycle", "phi0_rad", phi0_rad);
  require_positive("two_sided_cycle", "rate_step_rad_s", rate_step_rad_s);
  require_positive("two_sided_cycle", "fuel_coefficient_kgs", fuel_coefficient_kgs);
  if (!std::isfinite(rate1_rad_s) || !(rate1_rad_s > 0.0 && rate1_rad_s < rate_step_rad_s))
    fail("two_sided_cycle", "rate1_rad_s", "in (0, rate_step_rad_s) (|phi'_1| + |phi'_2| = Delta phi')", rate1_rad_s);
  TwoSidedCycle c;
  c.phi0_rad = phi0_rad;
  c.rate_step_rad_s = rate_step_rad_s;
  c.rate1_rad_s = rate1_rad_s;
  c.rate2_rad_s = rate_step_rad_s - rate1_rad_s;
  c.T1_s = 2.0 * phi0_rad / c.rate1_rad_s;  // book §3.3
  c.T2_s = 2.0 * phi0_rad / c.rate2_rad_s;
  c.period_s = c.T1_s + c.T2_s;  // = 2 phi0 Delta phi'/|phi'_1 phi'_2|
  c.fuel_per_cycle_kg = 2.0 * fuel_coefficient_kgs * rate_step_rad_s;
  c.mean_fuel_rate_kg_s = fuel_coefficient_kgs * c.rate1_rad_s * c.rate2_rad_s / phi0_rad;
  c.max_mean_fuel_rate_kg_s = max_mean_fuel_rate_kg_s(phi0_rad, rate_step_rad_s, fuel_coefficient_kgs);
  return c;
}
TwoSidedCycle symmetric_two_sided_cycle(double phi0_rad, double rate_step_rad_s, double fuel_coefficient_kgs) {
  require_positive("symmetric_two_sided_cycle", "rate_step_rad_s", rate_step_rad_s);
  return two_sided_cycle(phi0_rad, rate_step_rad_s, 0.5 * rate_step_rad_s, fuel_coefficient_kgs);
}
double max_mean_fuel_rate_kg_s(double phi0_rad, double rate_step_rad_s, double fuel_coefficient_kgs) {
  require_positive("max_mean_fuel_rate_kg_s", "phi0_rad", phi0_rad);
  require_positive("max_mean_fuel_rate_kg_s", "rate_step_rad_s", rate_step_rad_s);
  require_positive("max_mean_fuel_rate_kg_s", "fuel_coefficient_kgs", fuel_coefficient_kgs);
  return 0.25 * fuel_coefficient_kgs * rate_step_rad_s * rate_step_rad_s / phi0_rad;  // (3.8)
}

// ---- the finite-pulse cycle (docs/phase_plane.md) -----------------------------------------------

namespace {

/// One pulse event seen from the left line (the right one is its mirror image, phi -> -phi,
/// phi' -> -phi', with the incoming rate b in place of a): the state meets sigma = -sigma2 with
/// rate -a, coasts h (the opening delay), is accelerated at +eps for p; the off command comes dt
/// after the on command. Returns "" when it is one minimum pulse, else the reason. phi_on = -phi2 + tau a.
std::string check_single_pulse(double a, double eps, double dt, double h, double p, double tau, double phi1, double phi2) {
  const double phi_on = -phi2 + tau * a;
  const double phi_s = phi_on - a * h;  // torque starts
  // state at time t after the on command (t in [h, h + p]: under torque)
  auto sigma_at = [&](double t) {  // sigma/k1 = phi + tau phi'
    if (t <= h) return phi_on - a * t + tau * (-a);
    const double s = t - h;
    return phi_s - a * s + 0.5 * eps * s * s + tau * (-a + eps * s);
  };
  const double t_off = dt;  // the off command: Delta t after the on command (A1 step 2)
  const double s_off = sigma_at(t_off);
  if (!(s_off > -phi1))
    return fmt("at the off command (Delta t after switch-on) sigma/k1 = %.6g rad has not crossed -phi1 = %.6g rad, "
               "so the relay holds the pulse longer than Delta t (no single minimum pulse)",
               s_off, -phi1);
  // from the off command to the end of the torque (t = h + p) and on along the coast (sigma rises
  // at k1 b > 0), sigma must stay strictly inside (-phi2, phi2): check the quadratic's extremes
  std::vector<double> ts{t_off, h + p};
  if (t_off < h) ts.push_back(h);
  const double s_v = (a - eps * tau) / eps;  // d sigma/ds = -a + eps s + eps tau = 0
  if (s_v > std::max(0.0, t_off - h) && s_v < p) ts.push_back(h + s_v);
  for (double t : ts) {
    if (t < t_off) continue;
    const double s = sigma_at(t);
    if (!(s > -phi2)) return fmt("after the off command sigma/k1 = %.6g rad falls back to -phi2 = %.6g rad (a second pulse)", s, -phi2);
    if (!(s < phi2)) return fmt("the pulse carries sigma/k1 to %.6g rad, across the opposite on-line phi2 = %.6g rad", s, phi2);
  }
  return "";
}

}  // namespace

double finite_pulse_torque_time_s(const FinitePulseRelay& r) {
  const char* fn = "finite_pulse_torque_time_s";
  require_positive(fn, "min_on_s", r.min_on_s);
  require_non_negative(fn, "delay_s", r.delay_s);
  if (r.closing_delay_s) require_non_negative(fn, "closing_delay_s", *r.closing_delay_s);
  const double p = r.min_on_s + r.closing_delay_s.value_or(r.delay_s) - r.delay_s;
  if (!(p > 0.0)) fail(fn, "closing_delay_s", "> delay_s - min_on_s (the torque must last a while)", r.closing_delay_s.value_or(r.delay_s));
  return p;
}

FinitePulseCycle two_sided_cycle_finite_pulse(const FinitePulseRelay& r, double rate_left_rad_s, double fuel_coefficient_kgs) {
  const char* fn = "two_sided_cycle_finite_pulse";
  require_gains(fn, r.gains);
  require_positive(fn, "accel_rad_s2", r.accel_rad_s2);
  require_positive(fn, "fuel_coefficient_kgs", fuel_coefficient_kgs);
  const double p = finite_pulse_torque_time_s(r);
  const double eps = r.accel_rad_s2, dt = r.min_on_s, h = r.delay_s;
  const double dw = eps * p;  // Delta phi' of one minimum pulse (3.5)
  if (!std::isfinite(rate_left_rad_s) || !(rate_left_rad_s > 0.0 && rate_left_rad_s < dw))
    fail(fn, "rate_left_rad_s", "in (0, eps * p) (the coast rates add up to Delta phi')", rate_left_rad_s);
  const double tau = r.gains.k2 / r.gains.k1;
  const double phi1 = r.gains.sigma_off / r.gains.k1, phi2 = r.gains.sigma_on / r.gains.k1;
  const double a = rate_left_rad_s, b = dw - a;

  FinitePulseCycle c;
  c.rate_step_rad_s = dw;
  c.rate_left_rad_s = a;
  c.rate_right_rad_s = b;
  c.fuel_per_cycle_kg = 2.0 * fuel_coefficient_kgs * dw;
  c.impulsive_period_s = 2.0 * phi2 * dw / (a * b);
  std::string why = check_single_pulse(a, eps, dt, h, p, tau, phi1, phi2);
  if (why.empty()) {
    const std::string w = check_single_pulse(b, eps, dt, h, p, tau, phi1, phi2);  // the right line, mirrored
    if (!w.empty()) why = "at the right line: " + w;
  } else {
    why = "at the left line: " + why;
  }
  if (!why.empty()) {
    c.why_not = why;
    return c;
  }
  // Left event: on at phi_on_L (rate -a), coast h0, parabola for p to rate +b at phi_end_L.
  const double phi_on_L = -phi2 + tau * a;
  const double phi_end_L = phi_on_L - a * h - a * p + 0.5 * eps * p * p;
  // Right event (mirror): on at phi_on_R (rate +b), to rate -a at phi_end_R.
  const double phi_on_R = phi2 - tau * b;
  const double phi_end_R = phi_on_R + b * h + b * p - 0.5 * eps * p * p;
  c.exists = true;
  c.phi_on_left_rad = phi_on_L;
  c.phi_on_right_rad = phi_on_R;
  c.coast_right_s = (phi_on_R - phi_end_L) / b;
  c.coast_left_s = (phi_end_R - phi_on_L) / a;
  // closed form (docs/phase_plane.md): T = 2 phi_eff Delta phi'/(a b); the sum of the pieces is the same
  c.effective_half_width_rad = phi2 - 0.5 * dw * (tau - h - 0.5 * p);
  c.period_s = 2.0 * c.effective_half_width_rad * dw / (a * b);
  c.phi_max_rad = phi_on_R + b * h + b * b / (2.0 * eps);
  c.phi_min_rad = phi_on_L - a * h - a * a / (2.0 * eps);
  c.mean_fuel_rate_kg_s = c.fuel_per_cycle_kg / c.period_s;
  return c;
}

FinitePulseCycle symmetric_two_sided_cycle_finite_pulse(const FinitePulseRelay& r, double fuel_coefficient_kgs) {
  require_positive("symmetric_two_sided_cycle_finite_pulse", "accel_rad_s2", r.accel_rad_s2);
  return two_sided_cycle_finite_pulse(r, 0.5 * r.accel_rad_s2 * finite_pulse_torque_time_s(r), fuel_coefficient_kgs);
}

// ---- one-sided cycle ----------------------------------------------------------------------------

double one_sided_onset_torque_Nm(double inertia_kgm2, double rate_step_rad_s, double phi0_rad) {
  require_positive("one_sided_onset_torque_Nm", "inertia_kgm2", inertia_kgm2);
  require_positive("one_sided_onset_torque_Nm", "rate_step_rad_s", rate_step_rad_s);
  require_positive("one_sided_onset_torque_Nm", "phi0_rad", phi0_rad);
  return 0.25 * inertia_kgm2 * rate_step_rad_s * rate_step_rad_s / phi0_rad;  // book §3.4
}

OneSidedCycle one_sided_cycle(double inertia_kgm2, double control_torque_Nm, double disturbance_torque_Nm,
                              double rate_step_rad_s, double phi0_rad, double rate_A_rad_s, double fuel_coefficient_kgs) {
  const char* fn = "one_sided_cycle";
  require_positive(fn, "inertia_kgm2", inertia_kgm2);
  require_positive(fn, "control_torque_Nm", control_torque_Nm);
  require_nonzero(fn, "disturbance_torque_Nm", disturbance_torque_Nm);
  require_positive(fn, "rate_step_rad_s", rate_step_rad_s);
  require_positive(fn, "phi0_rad", phi0_rad);
  require_positive(fn, "fuel_coefficient_kgs", fuel_coefficient_kgs);
  if (!std::isfinite(rate_A_rad_s) || !(rate_A_rad_s > 0.0 && rate_A_rad_s < rate_step_rad_s))
    fail(fn, "rate_A_rad_s", "in (0, rate_step_rad_s) (the rate at A is at most Delta phi', book §3.4)", rate_A_rad_s);
  const double MB = std::abs(disturbance_torque_Nm);
  if (!(MB < control_torque_Nm))
    fail(fn, "disturbance_torque_Nm", "smaller in magnitude than control_torque_Nm (the jets must overcome it)", disturbance_torque_Nm);
  OneSidedCycle c;
  c.line_side = disturbance_torque_Nm > 0.0 ? +1 : -1;  // digest §1.5: eps_b > 0 on the right line
  c.disturbance_accel_rad_s2 = MB / inertia_kgm2;
  c.onset_torque_Nm = one_sided_onset_torque_Nm(inertia_kgm2, rate_step_rad_s, phi0_rad);
  if (!(MB > c.onset_torque_Nm)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "|M_B| = %.6g N m is not above the onset threshold 1/4 J Delta phi'^2/phi0 = %.6g N m: the coast from "
                  "Delta phi' reaches the opposite line (two-sided cycle)",
                  MB, c.onset_torque_Nm);
    c.why_not = buf;
    return c;
  }
  const double eB = c.disturbance_accel_rad_s2;
  c.exists = true;
  c.rate_A_rad_s = rate_A_rad_s;
  c.rate_B_rad_s = rate_step_rad_s - rate_A_rad_s;  // digest §7 item 5 (book prints phi'_A + Delta phi')
  c.T1_s = 2.0 * c.rate_A_rad_s / eB;
  c.T2_s = 2.0 * c.rate_B_rad_s / eB;
  c.period_s = c.T1_s + c.T2_s;  // = 2 Delta phi'/eps_B
  const double vmax = std::max(c.rate_A_rad_s, c.rate_B_rad_s);
  c.excursion_rad = vmax * vmax / (2.0 * eB);
  c.fuel_per_cycle_kg = 2.0 * fuel_coefficient_kgs * rate_step_rad_s;
  c.mean_fuel_rate_kg_s = c.fuel_per_cycle_kg / c.period_s;  // = U_m eps_B
  c.duty = MB / control_torque_Nm;  // 2 Delta t / T with Delta t = J Delta phi'/M
  return c;
}

FinitePulseOneSidedCycle one_sided_cycle_finite_pulse(const FinitePulseRelay& r, double disturbance_accel_rad_s2,
                                                      double fuel_coefficient_kgs) {
  const char* fn = "one_sided_cycle_finite_pulse";
  require_gains(fn, r.gains);
  require_positive(fn, "accel_rad_s2", r.accel_rad_s2);
  const double p = finite_pulse_torque_time_s(r);
  require_nonzero(fn, "disturbance_accel_rad_s2", disturbance_accel_rad_s2);
  require_positive(fn, "fuel_coefficient_kgs", fuel_coefficient_kgs);
  const double eps = r.accel_rad_s2, dt = r.min_on_s, h = r.delay_s, eB = std::abs(disturbance_accel_rad_s2);
  if (!(eB < eps)) fail(fn, "disturbance_accel_rad_s2", "smaller in magnitude than accel_rad_s2 (the jets must overcome it)", disturbance_accel_rad_s2);
  const double tau = r.gains.k2 / r.gains.k1, phi1 = r.gains.sigma_off / r.gains.k1, phi2 = r.gains.sigma_on / r.gains.k1;
  FinitePulseOneSidedCycle c;
  c.line_side = disturbance_accel_rad_s2 > 0.0 ? +1 : -1;
  // Worked on the right line (the left one is its mirror image). Arrive at phi + tau phi' = phi2
  // with rate rr > 0, coast h0 under +eB, pulse p under -(eps - eB), coast under +eB back to the line;
  // the off command comes dt after the on command.
  const double dB = (eps - eB) * p;
  const double rr = 0.5 * dB - eB * h;
  c.rate_change_rad_s = dB;
  c.switch_on_rate_rad_s = rr;
  c.elementary_period_s = eps * p / eB;  // the rate balance over one pulse
  c.period_s = 2.0 * c.elementary_period_s;
  c.mean_fuel_rate_kg_s = fuel_coefficient_kgs * eB;
  c.duty = eB / eps;
  if (!(rr > 0.0)) {
    c.why_not = fmt("the delay h = %.6g s exceeds Delta_B/(2 eps_B) = %.6g s: the pulse cannot start on the approach", h, 0.5 * dB / eB);
    return c;
  }
  const double phi_on = phi2 - tau * rr;
  const double phi_s = phi_on + rr * h + 0.5 * eB * h * h;  // torque starts
  const double v = rr + eB * h;                              // = Delta_B/2
  auto sigma_at = [&](double t) {  // sigma/k1 at t after the on command, t in [0, h + p]
    if (t <= h) return phi_on + rr * t + 0.5 * eB * t * t + tau * (rr + eB * t);
    const double s = t - h, a = eps - eB;
    return phi_s + v * s - 0.5 * a * s * s + tau * (v - a * s);
  };
  const double s_off = sigma_at(dt);
  if (!(s_off < phi1)) {
    c.why_not = fmt("at the off command sigma/k1 = %.6g rad has not crossed phi1 = %.6g rad (no single minimum pulse)", s_off, phi1);
    return c;
  }
  // from the off command to the end of the torque: sigma strictly inside (-phi2, phi2)
  std::vector<double> ts{dt, h + p};
  if (dt < h) ts.push_back(h);
  const double sv = (v - (eps - eB) * tau) / (eps - eB);  // d sigma/ds = 0 under torque
  if (sv > std::max(0.0, dt - h) && sv < p) ts.push_back(h + sv);
  for (double t : ts) {
    if (t < dt) continue;
    const double s = sigma_at(t);
    if (!(s < phi2 && s > -phi2)) {
      c.why_not = fmt("after the off command sigma/k1 = %.6g rad leaves (-phi2, phi2), phi2 = %.6g rad", s, phi2);
      return c;
    }
  }
  // the coast from the pulse end (phi_s, -Delta_B/2) under +eB: sigma/k1 is least where phi' = -tau eB
  const double u = 0.5 * dB;
  const double tm = std::max(0.0, (u - tau * eB) / eB);
  const double sig_min = phi_s - u * tm + 0.5 * eB * tm * tm + tau * (-u + eB * tm);
  if (!(sig_min > -phi2)) {
    c.why_not = fmt("the coast reaches the opposite on-line (sigma/k1 = %.6g rad <= -phi2 = %.6g rad): a two-sided cycle", sig_min, -phi2);
    return c;
  }
  c.exists = true;
  c.phi_on_rad = c.line_side * phi_on;
  c.phi_outer_rad = c.line_side * (phi_s + v * v / (2.0 * (eps - eB)));
  c.phi_inner_rad = c.line_side * (phi_s - u * u / (2.0 * eB));
  c.multiplier = (eB * (tau - h - p) - 0.5 * dB) / (rr + eB * tau);
  c.attracting = std::abs(c.multiplier) < 1.0;
  return c;
}

}  // namespace kosmodyn::control
