// Magnetic unloading and detumbling laws: magnetic_unloading.hpp says what and why.
#include "kosmodyn/control/magnetic_unloading.hpp"

#include <algorithm>
#include <cmath>

#include "kosmodyn/control/argument_checks.hpp"
#include "kosmodyn/models/actuators/magnetorquer.hpp"

namespace kosmodyn::control {

namespace {

constexpr double kPi = 3.14159265358979323846;
// |B| at or below this is no field (the laws divide by B^2): nine decades below the Earth's field.
constexpr double kMinField_T = 1e-15;

void require_finite_vec(const char* function, const char* argument, const Vec3& v) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i])) detail::fail(function, argument, "finite in every component", v[i]);
}
void require_field(const char* function, const Vec3& B) {
  require_finite_vec(function, "B_B_T", B);
  if (!(B.norm() > kMinField_T)) detail::fail(function, "|B_B_T|", "> 1e-15 T (no field, no magnetic torque)", B.norm());
}
void require_limits(const char* function, const char* argument, const Vec3& m) {
  for (int i = 0; i < 3; ++i)
    if (std::isnan(m[i]) || !(m[i] > 0.0)) detail::fail(function, argument, "> 0 on every axis (infinity: no limit)", m[i]);
}
int sgn(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

DipoleCommand finish(Vec3 unsaturated, const Vec3& max, const Vec3& B) {
  DipoleCommand c;
  c.unsaturated_B_Am2 = unsaturated;
  c.dipole_B_Am2 = saturate_dipole_keep_direction(unsaturated, max, &c.scale);
  c.saturated = c.scale < 1.0;
  c.torque_B_Nm = models::actuators::magnetic_torque_B(c.dipole_B_Am2, B);  // (6.2)
  return c;
}

}  // namespace

Vec3 total_momentum_B(const Mat3& I_B, const Vec3& w_B, const Vec3& H_wheels_B) {
  if (!I_B.allFinite()) detail::fail("total_momentum_B", "I_B", "finite", std::nan(""));
  require_finite_vec("total_momentum_B", "w_B", w_B);
  require_finite_vec("total_momentum_B", "H_wheels_B", H_wheels_B);
  return I_B * w_B + H_wheels_B;  // book [6.1-h]
}

void validate(const HysteresisLevels& h, const char* function) {
  if (!std::isfinite(h.off_level) || h.off_level < 0.0) detail::fail(function, "off_level (H_0)", "finite and >= 0", h.off_level);
  if (!std::isfinite(h.on_level) || !(h.on_level > h.off_level))
    detail::fail(function, "on_level (H_p)", "finite and > off_level (H_0)", h.on_level);
}

int hysteresis_relay(const HysteresisLevels& h, double x, int previous) {
  const double a = std::abs(x);
  if (a > h.on_level) return sgn(x);  // book §6.2.4: U = sign H if |H| > H_p
  if (a < h.off_level) return 0;      //                 0      if |H| < H_0
  return previous;                    //                 U(n-1) otherwise
}

Vec3 saturate_dipole_keep_direction(const Vec3& P, const Vec3& max, double* scale) {
  require_finite_vec("saturate_dipole_keep_direction", "P_B_Am2", P);
  require_limits("saturate_dipole_keep_direction", "max_dipole_Am2", max);
  double s = 1.0;
  for (int i = 0; i < 3; ++i)
    if (std::abs(P[i]) > max[i]) s = std::min(s, max[i] / std::abs(P[i]));
  if (scale) *scale = s;
  return s * P;
}

// ---- cross-product law ---------------------------------------------------------------------------

void validate(const CrossProductLawParams& p) {
  detail::require_positive("cross_product_law", "gain", p.gain);
  require_limits("cross_product_law", "max_dipole_Am2", p.max_dipole_Am2);
  if (p.variant == CrossProductVariant::RelayMomentum) {
    detail::require_positive("cross_product_law", "relay_momentum_Nms", p.relay_momentum_Nms);
    if (!std::isfinite(p.relay_momentum_deadband_Nms) || p.relay_momentum_deadband_Nms < 0.0)
      detail::fail("cross_product_law", "relay_momentum_deadband_Nms", "finite and >= 0", p.relay_momentum_deadband_Nms);
  }
  if (p.variant == CrossProductVariant::RelayDipole) {
    for (int i = 0; i < 3; ++i) {
      detail::require_positive("cross_product_law", "relay_dipole_Am2", p.relay_dipole_Am2[i]);
      if (p.relay_dipole_Am2[i] > p.max_dipole_Am2[i])
        detail::fail("cross_product_law", "relay_dipole_Am2", "<= max_dipole_Am2 on its axis", p.relay_dipole_Am2[i]);
    }
    if (!std::isfinite(p.relay_dipole_threshold_Am2) || p.relay_dipole_threshold_Am2 < 0.0)
      detail::fail("cross_product_law", "relay_dipole_threshold_Am2", "finite and >= 0", p.relay_dipole_threshold_Am2);
  }
}

DipoleCommand cross_product_law(const CrossProductLawParams& p, const Vec3& k, const Vec3& B) {
  validate(p);
  require_finite_vec("cross_product_law", "k_B_Nms", k);
  require_field("cross_product_law", B);
  Vec3 kk = k;
  if (p.variant == CrossProductVariant::RelayMomentum) {
    // variant (b) of §6.2.3: relay functions of the k components, the moment driven linearly
    for (int i = 0; i < 3; ++i) kk[i] = std::abs(k[i]) > p.relay_momentum_deadband_Nms ? p.relay_momentum_Nms * sgn(k[i]) : 0.0;
  }
  // (6.4) P = c (k x B)/B^2, or (6.6) P = c1 (k x B)
  const double g = p.gain_form == CrossProductGain::Normalised ? p.gain / B.squaredNorm() : p.gain;
  const Vec3 P = g * kk.cross(B);
  if (p.variant != CrossProductVariant::RelayDipole) return finish(P, p.max_dipole_Am2, B);
  // variant (c): the moment itself is a relay on the sign of the right-hand side of (6.6)
  Vec3 Pr;
  for (int i = 0; i < 3; ++i) Pr[i] = std::abs(P[i]) > p.relay_dipole_threshold_Am2 ? p.relay_dipole_Am2[i] * sgn(P[i]) : 0.0;
  return finish(Pr, p.max_dipole_Am2, B);
}

// ---- Meteor --------------------------------------------------------------------------------------

void validate(const MeteorRelayParams& p) {
  detail::require_positive("meteor_relay_step", "dipole_Am2 (P0)", p.dipole_Am2);
  if (!std::isfinite(p.field_gate_T) || p.field_gate_T < 0.0) detail::fail("meteor_relay_step", "field_gate_T (B_*)", "finite and >= 0", p.field_gate_T);
  validate(p.momentum, "meteor_relay_step");
}

MeteorRelayOutput meteor_relay_step(const MeteorRelayParams& p, MeteorRelayState& s, double B_y, double H_x, double H_z) {
  validate(p);
  detail::require_finite("meteor_relay_step", "B_y_T", B_y);
  detail::require_finite("meteor_relay_step", "H_x_Nms", H_x);
  detail::require_finite("meteor_relay_step", "H_z_Nms", H_z);
  MeteorRelayOutput o;
  o.U_B = std::abs(B_y) > p.field_gate_T ? sgn(B_y) : 0;  // the magnetometer gate B_*
  s.U_x = hysteresis_relay(p.momentum, H_x, s.U_x);        // the Schmitt triggers run whatever the gate
  s.U_z = hysteresis_relay(p.momentum, H_z, s.U_z);
  o.U_x = s.U_x;
  o.U_z = s.U_z;
  // Corrected sign (digest §2.6, §5 item 3): from (6.6) with k ~ H and only B_y, P_x = -c1 H_z B_y,
  // P_z = +c1 H_x B_y. The book prints +P0 U_B U_z for P_x.
  const double sx = p.sign == MeteorSign::Corrected ? -1.0 : 1.0;
  o.dipole_B_Am2 = Vec3(sx * p.dipole_Am2 * o.U_B * o.U_z, 0.0, p.dipole_Am2 * o.U_B * o.U_x);
  return o;
}

// ---- three magnets -------------------------------------------------------------------------------

void validate(const ThreeMagnetParams& p) {
  validate(p.law);
  validate(p.unloading, "three_magnet_step");
  detail::require_positive("three_magnet_step", "detumbled_momentum_Nms", p.detumbled_momentum_Nms);
}

ThreeMagnetOutput three_magnet_step(const ThreeMagnetParams& p, ThreeMagnetState& s, const Vec3& B, const Mat3& I_B, const Vec3& w_B,
                                    const Vec3& H_B) {
  validate(p);
  require_field("three_magnet_step", B);
  const Vec3 Iw = total_momentum_B(I_B, w_B, Vec3::Zero());
  require_finite_vec("three_magnet_step", "H_wheels_B", H_B);
  ThreeMagnetOutput o;
  if (s.mode == ThreeMagnetMode::Detumbling && Iw.norm() < p.detumbled_momentum_Nms) s.mode = ThreeMagnetMode::Unloading;
  o.mode = s.mode;
  if (s.mode == ThreeMagnetMode::Detumbling) {
    // initial rate damping (§6.2.4): all momentum in the body, epsilon = I w from the rate sensors
    o.command = cross_product_law(p.law, Iw, B);
    o.coils_active = true;
    return o;
  }
  o.wheels_enabled = true;
  const Vec3 k = p.use_total_momentum ? Vec3(Iw + H_B) : H_B;
  s.unloading = std::abs(hysteresis_relay(p.unloading, k.norm(), s.unloading));
  o.coils_active = s.unloading != 0;
  if (o.coils_active) {
    o.command = cross_product_law(p.law, k, B);
  } else {
    o.command.torque_B_Nm = Vec3::Zero();
  }
  return o;
}

// ---- B-dot ---------------------------------------------------------------------------------------

double bdot_gain_Nms(double omega, double xi, double J_min) {
  detail::require_positive("bdot_gain_Nms", "orbital_rate_rad_s", omega);
  if (!(xi >= 0.0 && xi <= kPi)) detail::fail("bdot_gain_Nms", "geomagnetic_inclination_rad", "in [0, pi]", xi);
  detail::require_positive("bdot_gain_Nms", "min_inertia_kgm2", J_min);
  return 2.0 * omega * (1.0 + std::sin(xi)) * J_min;  // Avanzini & Giulietti 2012 (not in the book)
}

Vec3 field_rate_from_samples(const Vec3& B_now, const Vec3& B_prev, double dt) {
  require_finite_vec("field_rate_from_samples", "B_now_B_T", B_now);
  require_finite_vec("field_rate_from_samples", "B_prev_B_T", B_prev);
  detail::require_positive("field_rate_from_samples", "dt_s", dt);
  return (B_now - B_prev) / dt;
}

Vec3 field_rate_from_body_rate(const Vec3& w_B, const Vec3& B) {
  require_finite_vec("field_rate_from_body_rate", "w_B", w_B);
  require_finite_vec("field_rate_from_body_rate", "B_B_T", B);
  return -w_B.cross(B);  // dB_B/dt = C_BI dB_I/dt - w x B_B, the first term neglected
}

void validate(const BdotParams& p) {
  detail::require_positive("bdot_law", "gain_Nms", p.gain_Nms);
  require_limits("bdot_law", "max_dipole_Am2", p.max_dipole_Am2);
}

DipoleCommand bdot_law(const BdotParams& p, const Vec3& B_dot, const Vec3& B) {
  validate(p);
  require_finite_vec("bdot_law", "B_dot_B_T_s", B_dot);
  require_field("bdot_law", B);
  return finish(-(p.gain_Nms / B.squaredNorm()) * B_dot, p.max_dipole_Am2, B);
}

}  // namespace kosmodyn::control
