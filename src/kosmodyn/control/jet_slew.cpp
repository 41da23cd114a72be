#include "kosmodyn/control/jet_slew.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

namespace {

using detail::fail;
using detail::require_finite;
using detail::require_positive;

void require_nonzero(const char* function, const char* argument, double value) {
  if (!std::isfinite(value) || value == 0.0) fail(function, argument, "finite and != 0", value);
}
void require_axis(const char* function, const JetAxis& a) {
  require_positive(function, "inertia_kgm2", a.inertia_kgm2);
  require_positive(function, "torque_Nm", a.torque_Nm);
  require_positive(function, "fuel_coefficient_kgs", a.fuel_coefficient_kgs);
}

/// The plan of a trapezoid with coast rate w (magnitude) and spin-up time t1 = J w / M.
JetSlewPlan make_plan(const JetAxis& a, double angle, double w) {
  JetSlewPlan p;
  p.angle_rad = angle;
  p.torque_sign = angle > 0.0 ? +1 : -1;
  p.accel_rad_s2 = a.torque_Nm / a.inertia_kgm2;
  p.coast_rate_rad_s = w;
  p.accel_time_s = w / p.accel_rad_s2;                 // book §3.5: t1 = J omega_n / M
  const double phi = std::abs(angle);
  p.coast_time_s = std::max(0.0, phi / w - p.accel_time_s);  // phi_n = omega_n (t_n - t1)
  p.duration_s = 2.0 * p.accel_time_s + p.coast_time_s;
  p.switch_times_s = {0.0, p.accel_time_s, p.accel_time_s + p.coast_time_s, p.duration_s};
  p.fuel_kg = jet_slew_fuel_kg(a.fuel_coefficient_kgs, w);  // 2 U_m omega_n
  p.min_fuel_kg = jet_slew_min_fuel_kg(a.fuel_coefficient_kgs, phi, p.duration_s);
  p.min_time_s = jet_slew_min_time_s(a.inertia_kgm2, a.torque_Nm, phi);
  return p;
}

template <typename... A>
std::string fmt(const char* f, A... a) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

}  // namespace

// ---- rest-to-rest -------------------------------------------------------------------------------

double jet_slew_min_time_s(double inertia_kgm2, double torque_Nm, double angle_rad) {
  require_positive("jet_slew_min_time_s", "inertia_kgm2", inertia_kgm2);
  require_positive("jet_slew_min_time_s", "torque_Nm", torque_Nm);
  require_nonzero("jet_slew_min_time_s", "angle_rad", angle_rad);
  return 2.0 * std::sqrt(inertia_kgm2 * std::abs(angle_rad) / torque_Nm);  // book §3.5 (I read as J, digest §7 item 7)
}
double jet_slew_fuel_kg(double fuel_coefficient_kgs, double coast_rate_rad_s) {
  require_positive("jet_slew_fuel_kg", "fuel_coefficient_kgs", fuel_coefficient_kgs);
  require_positive("jet_slew_fuel_kg", "coast_rate_rad_s", coast_rate_rad_s);
  return 2.0 * fuel_coefficient_kgs * coast_rate_rad_s;  // book §3.5
}
double jet_slew_fuel_for_duration_kg(double fuel_coefficient_kgs, double angle_rad, double duration_s, double accel_time_s) {
  const char* fn = "jet_slew_fuel_for_duration_kg";
  require_positive(fn, "fuel_coefficient_kgs", fuel_coefficient_kgs);
  require_nonzero(fn, "angle_rad", angle_rad);
  require_positive(fn, "duration_s", duration_s);
  require_positive(fn, "accel_time_s", accel_time_s);
  if (!(accel_time_s <= 0.5 * duration_s)) fail(fn, "accel_time_s", "<= duration_s / 2", accel_time_s);
  return 2.0 * fuel_coefficient_kgs * std::abs(angle_rad) / (duration_s * (1.0 - accel_time_s / duration_s));  // book §3.5
}
double jet_slew_min_fuel_kg(double fuel_coefficient_kgs, double angle_rad, double duration_s) {
  require_positive("jet_slew_min_fuel_kg", "fuel_coefficient_kgs", fuel_coefficient_kgs);
  require_nonzero("jet_slew_min_fuel_kg", "angle_rad", angle_rad);
  require_positive("jet_slew_min_fuel_kg", "duration_s", duration_s);
  return 2.0 * fuel_coefficient_kgs * std::abs(angle_rad) / duration_s;  // book §3.5, t1 -> 0
}

JetSlewPlan jet_slew_for_coast_rate(const JetAxis& axis, double angle_rad, double coast_rate_rad_s) {
  const char* fn = "jet_slew_for_coast_rate";
  require_axis(fn, axis);
  require_nonzero(fn, "angle_rad", angle_rad);
  require_positive(fn, "coast_rate_rad_s", coast_rate_rad_s);
  const double w_max = std::sqrt(axis.torque_Nm * std::abs(angle_rad) / axis.inertia_kgm2);  // t1 = t_n/2
  if (!(coast_rate_rad_s <= w_max * (1.0 + 1e-12)))
    fail(fn, "coast_rate_rad_s", "<= sqrt(M |phi_n| / J) = " + fmt("%.10g", w_max) + " rad/s (the time-optimal slew's peak)",
         coast_rate_rad_s);
  JetSlewPlan p = make_plan(axis, angle_rad, std::min(coast_rate_rad_s, w_max));
  p.time_optimal = p.coast_time_s <= 1e-12 * p.duration_s;
  return p;
}

JetSlewPlan jet_slew_for_duration(const JetAxis& axis, double angle_rad, double duration_s) {
  const char* fn = "jet_slew_for_duration";
  require_axis(fn, axis);
  require_nonzero(fn, "angle_rad", angle_rad);
  require_positive(fn, "duration_s", duration_s);
  const double phi = std::abs(angle_rad), tmin = jet_slew_min_time_s(axis.inertia_kgm2, axis.torque_Nm, phi);
  if (!(duration_s >= tmin * (1.0 - 1e-12)))
    fail(fn, "duration_s", ">= t_min = 2 sqrt(J |phi_n| / M) = " + fmt("%.10g", tmin) + " s", duration_s);
  // (J/M) w^2 - t_n w + phi = 0, the smaller root (t1 <= t_n/2), written without cancellation:
  // w = 2 phi / (t_n + sqrt(t_n^2 - 4 J phi / M))
  const double disc = std::max(0.0, duration_s * duration_s - tmin * tmin);
  const double w = 2.0 * phi / (duration_s + std::sqrt(disc));
  JetSlewPlan p = make_plan(axis, angle_rad, w);
  p.time_optimal = disc == 0.0 || p.coast_time_s <= 1e-12 * p.duration_s;
  return p;
}

JetSlewPlan jet_slew_time_optimal(const JetAxis& axis, double angle_rad) {
  require_axis("jet_slew_time_optimal", axis);
  require_nonzero("jet_slew_time_optimal", "angle_rad", angle_rad);
  const double w = std::sqrt(axis.torque_Nm * std::abs(angle_rad) / axis.inertia_kgm2);  // M t1 / J, t1 = t_min/2
  JetSlewPlan p = make_plan(axis, angle_rad, w);
  p.coast_time_s = 0.0;
  p.duration_s = 2.0 * p.accel_time_s;
  p.switch_times_s = {0.0, p.accel_time_s, p.accel_time_s, p.duration_s};
  p.min_fuel_kg = jet_slew_min_fuel_kg(axis.fuel_coefficient_kgs, angle_rad, p.duration_s);
  p.time_optimal = true;
  return p;
}

JetSlewSample jet_slew_sample(const JetSlewPlan& p, double t) {
  require_finite("jet_slew_sample", "t_s", t);
  require_positive("jet_slew_sample", "plan.accel_rad_s2", p.accel_rad_s2);
  const double s = p.torque_sign, e = p.accel_rad_s2, t1 = p.accel_time_s, tn = p.duration_s;
  JetSlewSample q;
  if (t <= 0.0) return q;
  if (t >= tn) {
    q.angle_rad = p.angle_rad;
    return q;
  }
  if (t < t1) {
    q = {s * 0.5 * e * t * t, s * e * t, p.torque_sign};
  } else if (t < tn - t1) {
    q = {s * (0.5 * e * t1 * t1 + p.coast_rate_rad_s * (t - t1)), s * p.coast_rate_rad_s, 0};
  } else {
    const double u = tn - t;
    q = {p.angle_rad - s * 0.5 * e * u * u, s * e * u, -p.torque_sign};
  }
  return q;
}

// ---- F8 -------------------------------------------------------------------------------------------

namespace {
void require_law(const char* fn, const SwitchingCurveLaw& law) {
  require_positive(fn, "accel_rad_s2", law.accel_rad_s2);
  require_finite(fn, "target_rad", law.target_rad);
  if (!std::isfinite(law.angle_deadband_rad) || law.angle_deadband_rad < 0.0)
    fail(fn, "angle_deadband_rad", "finite and >= 0", law.angle_deadband_rad);
  if (!std::isfinite(law.rate_deadband_rad_s) || law.rate_deadband_rad_s < 0.0)
    fail(fn, "rate_deadband_rad_s", "finite and >= 0", law.rate_deadband_rad_s);
}
}  // namespace

double switching_curve_value(const SwitchingCurveLaw& law, double phi, double rate) {
  require_law("switching_curve_value", law);
  require_finite("switching_curve_value", "phi_rad", phi);
  require_finite("switching_curve_value", "rate_rad_s", rate);
  return (phi - law.target_rad) + rate * std::abs(rate) / (2.0 * law.accel_rad_s2);  // digest §1.6 [derived]
}

int switching_curve_torque_sign(const SwitchingCurveLaw& law, double phi, double rate) {
  const double s = switching_curve_value(law, phi, rate);
  if (std::abs(phi - law.target_rad) <= law.angle_deadband_rad && std::abs(rate) <= law.rate_deadband_rad_s) return 0;
  if (s > 0.0) return -1;
  if (s < 0.0) return +1;
  return rate > 0.0 ? -1 : rate < 0.0 ? +1 : 0;
}

double switching_curve_time_to_target_s(const SwitchingCurveLaw& law, double phi, double rate) {
  const double s = switching_curve_value(law, phi, rate), e = law.accel_rad_s2, x = phi - law.target_rad;
  if (s > 0.0) return (rate + 2.0 * std::sqrt(std::max(0.0, e * x + 0.5 * rate * rate))) / e;
  if (s < 0.0) return (-rate + 2.0 * std::sqrt(std::max(0.0, -e * x + 0.5 * rate * rate))) / e;
  return std::abs(rate) / e;
}

double switching_curve_switch_time_s(const SwitchingCurveLaw& law, double phi, double rate) {
  const double s = switching_curve_value(law, phi, rate), e = law.accel_rad_s2, x = phi - law.target_rad;
  // u = -eps conserves 1/2 y^2 + eps x =: E, and meets the curve's lower branch at y = -sqrt(E)
  if (s > 0.0) return (rate + std::sqrt(std::max(0.0, e * x + 0.5 * rate * rate))) / e;
  if (s < 0.0) return (-rate + std::sqrt(std::max(0.0, -e * x + 0.5 * rate * rate))) / e;
  return 0.0;
}

// ---- the jet loop prediction ----------------------------------------------------------------------

JetLoopPrediction predict_jet_loop(const JetLoopRequest& r) {
  const char* fn = "predict_jet_loop";
  require_positive(fn, "inertia_kgm2", r.inertia_kgm2);
  require_positive(fn, "thrust_N", r.thrust_N);
  require_positive(fn, "arm_m", r.arm_m);
  require_positive(fn, "exhaust_velocity_m_s", r.exhaust_velocity_m_s);
  require_positive(fn, "gravity_m_s2", r.gravity_m_s2);
  require_positive(fn, "min_on_s", r.min_on_s);
  if (r.slew_time_s && r.slew_coast_rate_rad_s)
    throw std::invalid_argument("control::predict_jet_loop: give slew_time_s or slew_coast_rate_rad_s, not both");
  if ((r.slew_time_s || r.slew_coast_rate_rad_s) && !r.slew_angle_rad)
    throw std::invalid_argument("control::predict_jet_loop: slew_time_s and slew_coast_rate_rad_s need slew_angle_rad");
  JetLoopPrediction p;
  p.request = r;
  p.torque_Nm = r.thrust_N * r.arm_m;
  p.accel_rad_s2 = p.torque_Nm / r.inertia_kgm2;
  p.isp_s = isp_from_exhaust_velocity(r.exhaust_velocity_m_s, r.gravity_m_s2);
  p.mass_flow_kg_s = mass_flow_kg_s(r.thrust_N, r.exhaust_velocity_m_s);
  p.fuel_coefficient_kgs = fuel_coefficient_kgs(r.inertia_kgm2, r.exhaust_velocity_m_s, r.arm_m);
  const FinitePulseRelay relay{r.gains, p.accel_rad_s2, r.min_on_s, r.delay_s, r.closing_delay_s};
  p.pulse_torque_time_s = finite_pulse_torque_time_s(relay);
  p.rate_step_rad_s = pulse_rate_step_rad_s(r.thrust_N, r.arm_m, p.pulse_torque_time_s, r.inertia_kgm2);
  p.fuel_per_pulse_kg = fuel_for_rate_change_kg(p.fuel_coefficient_kgs, p.rate_step_rad_s);
  p.impulse_bit_Ns = impulse_bit_Ns(r.thrust_N, p.pulse_torque_time_s);
  p.angular_impulse_bit_Nms = angular_impulse_bit_Nms(r.thrust_N, r.arm_m, p.pulse_torque_time_s);
  p.tau_s = relay_tau_s(r.gains);
  p.phi_on_rad = r.gains.sigma_on / r.gains.k1;
  p.phi_off_rad = r.gains.sigma_off / r.gains.k1;
  p.sliding_rate_rad_s = p.accel_rad_s2 * p.tau_s;
  p.lines = switching_lines(r.gains);
  p.two_sided = symmetric_two_sided_cycle(p.phi_on_rad, p.rate_step_rad_s, p.fuel_coefficient_kgs);
  p.two_sided_finite = symmetric_two_sided_cycle_finite_pulse(relay, p.fuel_coefficient_kgs);
  if (r.cycle_rate_rad_s) {
    p.two_sided_given = two_sided_cycle(p.phi_on_rad, p.rate_step_rad_s, *r.cycle_rate_rad_s, p.fuel_coefficient_kgs);
    p.two_sided_finite_given = two_sided_cycle_finite_pulse(relay, *r.cycle_rate_rad_s, p.fuel_coefficient_kgs);
  }
  p.onset_torque_Nm = one_sided_onset_torque_Nm(r.inertia_kgm2, p.rate_step_rad_s, p.phi_on_rad);
  if (r.disturbance_torque_Nm)
    p.one_sided = one_sided_cycle(r.inertia_kgm2, p.torque_Nm, *r.disturbance_torque_Nm, p.rate_step_rad_s, p.phi_on_rad,
                                  r.one_sided_rate_A_rad_s.value_or(0.5 * p.rate_step_rad_s), p.fuel_coefficient_kgs);
  if (r.disturbance_torque_Nm && std::abs(*r.disturbance_torque_Nm) < p.torque_Nm)
    p.one_sided_finite = one_sided_cycle_finite_pulse(relay, *r.disturbance_torque_Nm / r.inertia_kgm2, p.fuel_coefficient_kgs);
  if (r.slew_angle_rad) {
    const JetAxis axis{r.inertia_kgm2, p.torque_Nm, p.fuel_coefficient_kgs};
    p.slew_time_optimal = jet_slew_time_optimal(axis, *r.slew_angle_rad);
    if (r.slew_time_s) p.slew_requested = jet_slew_for_duration(axis, *r.slew_angle_rad, *r.slew_time_s);
    if (r.slew_coast_rate_rad_s) p.slew_requested = jet_slew_for_coast_rate(axis, *r.slew_angle_rad, *r.slew_coast_rate_rad_s);
  }
  return p;
}

namespace {

void report_two_sided(std::ostringstream& os, const TwoSidedCycle& c, const FinitePulseCycle& f) {
  os << fmt("  impulsive (book §3.3): |phi'_1| = %.6g rad/s, |phi'_2| = %.6g rad/s\n", c.rate1_rad_s, c.rate2_rad_s);
  os << fmt("    T1 = %.6g s, T2 = %.6g s, T = 2 phi0 dphi'/|phi'_1 phi'_2| = %.6g s\n", c.T1_s, c.T2_s, c.period_s);
  os << fmt("    fuel per cycle 2 U_m dphi' = %.6g kg, mean %.6g kg/s (%.6g kg/h, %.6g kg/day)\n", c.fuel_per_cycle_kg,
            c.mean_fuel_rate_kg_s, c.mean_fuel_rate_kg_s * 3600.0, c.mean_fuel_rate_kg_s * 86400.0);
  if (f.exists) {
    os << fmt("  finite pulse (parabolic arcs, tilted lines): phi_eff = phi2 - dphi'/2 (tau - h0 - p/2) = %.6g rad\n",
              f.effective_half_width_rad);
    os << fmt("    T = 2 phi_eff dphi'/(a b) = %.6g s, coasts %.6g s and %.6g s\n", f.period_s, f.coast_right_s, f.coast_left_s);
    os << fmt("    switch-on at phi = %.6g rad and %.6g rad, swing phi in [%.6g, %.6g] rad\n", f.phi_on_left_rad, f.phi_on_right_rad,
              f.phi_min_rad, f.phi_max_rad);
    os << fmt("    mean fuel %.6g kg/s (%.6g kg/day)\n", f.mean_fuel_rate_kg_s, f.mean_fuel_rate_kg_s * 86400.0);
  } else {
    os << "  finite pulse: no single-pulse cycle: " << f.why_not << "\n";
  }
}

void report_slew(std::ostringstream& os, const char* title, const JetSlewPlan& s) {
  os << fmt("  %s: t_n = %.6g s, t1 = %.6g s, coast %.6g s, peak rate %.6g rad/s (%.6g deg/s)\n", title, s.duration_s, s.accel_time_s,
            s.coast_time_s, s.coast_rate_rad_s, s.coast_rate_rad_s * 57.29577951308232);
  os << fmt("    jets: on %+d at 0 s, off at %.6g s, on %+d at %.6g s, off at %.6g s\n", s.torque_sign, s.switch_times_s[1],
            -s.torque_sign, s.switch_times_s[2], s.switch_times_s[3]);
  os << fmt("    fuel 2 U_m w_n = %.6g kg (minimum for this t_n, t1 -> 0: %.6g kg)\n", s.fuel_kg, s.min_fuel_kg);
}

}  // namespace

std::string jet_loop_report(const JetLoopPrediction& p) {
  const auto& r = p.request;
  std::ostringstream os;
  os << "Jets (book §1.10, §3.3)\n";
  os << fmt("  J = %.6g kg m^2, P = %.6g N, L = %.6g m: M = P L = %.6g N m, eps = M/J = %.6g rad/s^2\n", r.inertia_kgm2, r.thrust_N,
            r.arm_m, p.torque_Nm, p.accel_rad_s2);
  os << fmt("  w = %.6g m/s (Isp %.6g s with g = %.6g m/s^2), m_c = P/w = %.6g kg/s, U_m = J/(w L) = %.6g kg s\n",
            r.exhaust_velocity_m_s, p.isp_s, r.gravity_m_s2, p.mass_flow_kg_s, p.fuel_coefficient_kgs);
  os << fmt("  minimum pulse: command dt = %.6g s, torque p = dt + h1 - h0 = %.6g s\n", r.min_on_s, p.pulse_torque_time_s);
  os << fmt("    dphi' = M p/J = %.6g rad/s, fuel %.6g kg, impulse bit %.6g N s (%.6g N m s)\n", p.rate_step_rad_s, p.fuel_per_pulse_kg,
            p.impulse_bit_Ns, p.angular_impulse_bit_Nms);
  os << "Relay (3.4)\n";
  os << fmt("  tau = k2/k1 = %.6g s, phi2 = sigma2/k1 = %.6g rad (on), phi1 = sigma1/k1 = %.6g rad (off)\n", p.tau_s, p.phi_on_rad,
            p.phi_off_rad);
  os << fmt("  delays: opening h0 = %.6g s, closing h1 = %.6g s\n", r.delay_s, r.closing_delay_s.value_or(r.delay_s));
  if (p.tau_s > 0.0)
    os << fmt("  switching lines phi' = (-phi +- phi_i)/tau, slope %.6g 1/s; sliding while |phi'| < eps tau = %.6g rad/s\n",
              -1.0 / p.tau_s, p.sliding_rate_rad_s);
  else
    os << "  switching lines vertical (tau = 0): phi = +-phi2, +-phi1\n";
  os << "Two-sided single-pulse cycle, symmetric (book §3.3, (3.8) the largest mean fuel)\n";
  report_two_sided(os, p.two_sided, p.two_sided_finite);
  if (p.two_sided_given) {
    os << "Two-sided cycle at the given coast rate\n";
    report_two_sided(os, *p.two_sided_given, *p.two_sided_finite_given);
  }
  os << "One-sided cycle (book §3.4)\n";
  os << fmt("  onset: |M_B| > 1/4 J dphi'^2/phi0 = %.6g N m\n", p.onset_torque_Nm);
  if (!r.disturbance_torque_Nm) {
    os << "  no disturbance given\n";
  } else if (!p.one_sided->exists) {
    os << "  none: " << p.one_sided->why_not << "\n";
  } else {
    const auto& c = *p.one_sided;
    os << fmt("  M_B = %.6g N m: on the %s line, eps_B = %.6g rad/s^2, phi'_A = %.6g rad/s, phi'_B = %.6g rad/s\n",
              *r.disturbance_torque_Nm, c.line_side > 0 ? "right" : "left", c.disturbance_accel_rad_s2, c.rate_A_rad_s,
              c.rate_B_rad_s);
    os << fmt("  T1 = %.6g s, T2 = %.6g s, T = 2 dphi'/eps_B = %.6g s, swing %.6g rad from the line\n", c.T1_s, c.T2_s, c.period_s,
              c.excursion_rad);
    os << fmt("  mean fuel U_m eps_B = %.6g kg/s (%.6g kg/day), duty M_B/M = %.6g\n", c.mean_fuel_rate_kg_s,
              c.mean_fuel_rate_kg_s * 86400.0, c.duty);
  }
  if (p.one_sided_finite) {
    const auto& f = *p.one_sided_finite;
    if (f.exists) {
      os << fmt("  finite pulse: one pulse per %.6g s (T = %.6g s), switch-on at phi = %.6g rad, rate %.6g rad/s\n", f.elementary_period_s,
                f.period_s, f.phi_on_rad, f.switch_on_rate_rad_s);
      os << fmt("    swing phi from %.6g to %.6g rad; return-map multiplier %.6g (%s)\n", f.phi_inner_rad, f.phi_outer_rad, f.multiplier,
                f.attracting ? "attracting: the relay settles here" : "repelling: the relay settles elsewhere");
      if (p.one_sided && !p.one_sided->exists)
        os << "    below the book's onset this cycle can coexist with motion that fires both lines: which one a run\n"
              "    shows depends on its start\n";
    } else {
      os << "  finite pulse: no one-pulse one-sided cycle: " << f.why_not << "\n";
    }
  }
  if (p.slew_time_optimal) {
    os << fmt("Rest-to-rest slew by %.6g rad (%.6g deg) (book §3.5)\n", *r.slew_angle_rad, *r.slew_angle_rad * 57.29577951308232);
    report_slew(os, "time-optimal (t_min = 2 sqrt(J phi_n/M))", *p.slew_time_optimal);
    if (p.slew_requested) report_slew(os, "requested", *p.slew_requested);
  }
  return os.str();
}

}  // namespace kosmodyn::control
