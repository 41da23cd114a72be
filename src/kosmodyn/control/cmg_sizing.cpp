#include "kosmodyn/control/cmg_sizing.hpp"

#include <cmath>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

namespace {
constexpr double kPi = 3.14159265358979323846;
void check_alpha(const char* f, double a) {
  if (!std::isfinite(a) || a < 0.0 || a > kPi / 2 + 1e-15) detail::fail(f, "alpha_rad", "in [0, pi/2]", a);
}
void check_t(const char* f, double t) {
  if (!std::isfinite(t) || t < 0.0) detail::fail(f, "t_s", "finite and >= 0", t);
}
}  // namespace

double pair_body_rate(double G, double I, double b1) {
  detail::require_positive("pair_body_rate", "G_Nms", G);
  detail::require_positive("pair_body_rate", "I_kgm2", I);
  detail::require_finite("pair_body_rate", "beta1_rad", b1);
  return -2.0 * (G / I) * std::cos(b1);
}

double pair_gimbal_angle_for_rate(double G, double I, double w) {
  const char* f = "pair_gimbal_angle_for_rate";
  detail::require_positive(f, "G_Nms", G);
  detail::require_positive(f, "I_kgm2", I);
  const double c = -I * w / (2.0 * G);
  if (!std::isfinite(c) || std::abs(c) > 1.0) detail::fail(f, "|omega_n_rad_s|", "<= 2G/I", w);
  return std::acos(c);
}

PairSlewPlan pair_slew_plan(double G, double I, double lm, double phi) {
  const char* f = "pair_slew_plan";
  detail::require_positive(f, "G_Nms", G);
  detail::require_positive(f, "I_kgm2", I);
  detail::require_positive(f, "lambda_max_rad_s", lm);
  detail::require_positive(f, "phi_n_rad", phi);
  PairSlewPlan p;
  p.min_full_rate_angle_rad = 4.0 * G / (I * lm);
  if (phi >= p.min_full_rate_angle_rad) {
    p.t1_s = 0.5 * kPi / lm;
    p.coast_rate_rad_s = 2.0 * G / I;
    p.tn_s = I * phi / (2.0 * G) + (kPi - 2.0) / lm;  // book §5.8
  } else {
    p.full_rate = false;  // no coast (derived): phi_n = 2 phi(t1), phi(t1) = 2G/(I lm)(1 - cos lm t1)
    p.t1_s = std::acos(1.0 - I * lm * phi / (4.0 * G)) / lm;
    p.coast_rate_rad_s = 2.0 * (G / I) * std::sin(lm * p.t1_s);
    p.tn_s = 2.0 * p.t1_s;
  }
  return p;
}

double pair_slew_angle(const PairSlewPlan& p, double G, double I, double lm, double t) {
  check_t("pair_slew_angle", t);
  const double k = 2.0 * G / (I * lm);
  const double phi1 = k * (1.0 - std::cos(lm * p.t1_s));
  if (t <= p.t1_s) return k * (1.0 - std::cos(lm * t));
  const double tb = p.tn_s - p.t1_s;  // braking starts
  if (t <= tb) return phi1 + p.coast_rate_rad_s * (t - p.t1_s);
  const double tt = std::min(t, p.tn_s);
  // braking mirrors the spin-up: phi(t) = phi_n - phi_spinup(t_n - t)
  const double phin = 2.0 * phi1 + p.coast_rate_rad_s * (tb - p.t1_s);
  return phin - k * (1.0 - std::cos(lm * (p.tn_s - tt)));
}

SlewEnergy pair_slew_energy(double G, double I, double bn) {
  detail::require_positive("pair_slew_energy", "G_Nms", G);
  detail::require_positive("pair_slew_energy", "I_kgm2", I);
  detail::require_finite("pair_slew_energy", "beta_n_rad", bn);
  SlewEnergy e;
  const double c = std::cos(bn);
  e.kinetic_J = 2.0 * (G * G / I) * c * c;
  e.drive_work_J = 2.0 * (G * G / I) * c * c;
  e.ratio = e.kinetic_J > 0 ? (e.kinetic_J + e.drive_work_J) / e.kinetic_J : 2.0;
  return e;
}

double wheel_energy_ratio(double I, double Im) {
  detail::require_positive("wheel_energy_ratio", "I_kgm2", I);
  detail::require_positive("wheel_energy_ratio", "I_rotor_kgm2", Im);
  return 1.0 + I / Im;
}

double four_cmg_momentum_x(double G, double a, double l, double t) {
  check_alpha("four_cmg_momentum_x", a);
  check_t("four_cmg_momentum_x", t);
  detail::require_positive("four_cmg_momentum_x", "lambda_rad_s", l);
  const double lt = l * t;
  if (lt <= a) return 2.0 * G * (std::cos(a - lt) - std::cos(a + lt));
  if (lt < kPi - a) return 2.0 * G * (1.0 - std::cos(a + lt));
  return 4.0 * G;
}

double four_cmg_momentum_rate_x(double G, double a, double l, double t) {
  check_alpha("four_cmg_momentum_rate_x", a);
  check_t("four_cmg_momentum_rate_x", t);
  detail::require_positive("four_cmg_momentum_rate_x", "lambda_rad_s", l);
  const double lt = l * t;
  if (lt <= a) return 2.0 * G * l * (std::sin(a - lt) + std::sin(a + lt));  // "+" (corrected)
  if (lt < kPi - a) return 2.0 * G * l * std::sin(a + lt);
  return 0.0;
}

double four_cmg_spinup_rate(double w, double a, double l, double t) {
  check_alpha("four_cmg_spinup_rate", a);
  check_t("four_cmg_spinup_rate", t);
  detail::require_positive("four_cmg_spinup_rate", "lambda_rad_s", l);
  const double lt = l * t;
  if (lt <= a) return 2.0 * w * (std::cos(a - lt) - std::cos(a + lt));
  if (lt < kPi - a) return 2.0 * w * (1.0 - std::cos(a + lt));
  return 4.0 * w;  // (5.50)
}

double four_cmg_spinup_angle(double w, double a, double l, double t) {
  check_alpha("four_cmg_spinup_angle", a);
  check_t("four_cmg_spinup_angle", t);
  detail::require_positive("four_cmg_spinup_angle", "lambda_rad_s", l);
  const double lt = l * t, s = std::sin(a);
  if (lt <= a) return 2.0 * w * (2.0 * s - std::sin(a - lt) - std::sin(a + lt)) / l;  // corrected first branch
  if (lt < kPi - a) return 2.0 * w * (2.0 * s - a + lt - std::sin(a + lt)) / l;
  return 2.0 * w * (2.0 * s - kPi + 2.0 * lt) / l;
}

double four_cmg_spinup_total_angle(double w, double a, double l) {
  check_alpha("four_cmg_spinup_total_angle", a);
  detail::require_positive("four_cmg_spinup_total_angle", "lambda_rad_s", l);
  return 2.0 * w * (2.0 * std::sin(a) + kPi - 2.0 * a) / l;
}

double four_cmg_slew_angle(double w, double a, double l, double T) {
  detail::require_positive("four_cmg_slew_angle", "T_s", T);
  return 2.0 * four_cmg_spinup_angle(w, a, l, 0.5 * T);  // (5.52): spin-up, coast, mirrored braking
}

double four_cmg_required_omega(double phi, double T, double l, double a) {
  const char* f = "four_cmg_required_omega";
  detail::require_positive(f, "phi_n_rad", phi);
  detail::require_positive(f, "T_s", T);
  detail::require_positive(f, "lambda_rad_s", l);
  check_alpha(f, a);
  // (5.53) = phi_n / (slew angle per unit omega).
  return phi / four_cmg_slew_angle(1.0, a, l, T);
}

double four_cmg_min_momentum(double I, double phi, double T) {
  detail::require_positive("four_cmg_min_momentum", "I_kgm2", I);
  detail::require_positive("four_cmg_min_momentum", "phi_n_rad", phi);
  detail::require_positive("four_cmg_min_momentum", "T_s", T);
  return 0.25 * I * phi / T;
}

bool four_cmg_admissible(double G, double l, double I, double phi, double T, double a) {
  detail::require_positive("four_cmg_admissible", "G_Nms", G);
  detail::require_positive("four_cmg_admissible", "I_kgm2", I);
  return four_cmg_slew_angle(G / I, a, l, T) >= phi;
}

double torque_amplification(double G, double J, double Id, double nu) {
  const char* f = "torque_amplification";
  detail::require_positive(f, "G_Nms", G);
  detail::require_positive(f, "J_kgm2", J);
  detail::require_positive(f, "I_d_kgm2", Id);
  detail::require_positive(f, "nu_rad_s", nu);
  return 1.0 / std::abs(Id * nu / G - G / (J * nu));
}

AmplificationBand torque_amplification_band(double G, double J, double Id) {
  const char* f = "torque_amplification_band";
  detail::require_positive(f, "G_Nms", G);
  detail::require_positive(f, "J_kgm2", J);
  detail::require_positive(f, "I_d_kgm2", Id);
  const double r = std::sqrt(1.0 + 4.0 * Id / J), k = 0.5 * G / Id;
  AmplificationBand b;
  // r - 1 loses digits for J >> I_d: (r - 1) = (4 I_d/J)/(r + 1).
  b.lower_rad_s = k * (4.0 * Id / J) / (r + 1.0);
  b.upper_rad_s = k * (r + 1.0);
  b.resonance_rad_s = G / std::sqrt(J * Id);
  return b;
}

}  // namespace kosmodyn::control
