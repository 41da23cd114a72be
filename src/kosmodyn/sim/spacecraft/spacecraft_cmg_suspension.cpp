// The CMG rotor on a compliant suspension (issue 15, G17, G18): see spacecraft_cmg_suspension.hpp for the
// equations; the fixed-base rotor dynamics are the library's (models/actuators/cmg.hpp).
#include "kosmodyn/sim/spacecraft/spacecraft_cmg_suspension.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "kosmodyn/models/actuators/cmg.hpp"

namespace kosmodyn::sim::spacecraft {

namespace act = models::actuators;
using Model = CmgComponent::SuspensionModel;

namespace {

[[noreturn]] void fail(const CmgComponent& c, const std::string& what) {
  throw std::invalid_argument("cmg '" + c.name + "': suspension: " + what);
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

act::EmBearingParams bearing_params(const CmgComponent& c) {
  act::EmBearingParams b = c.suspension.bearing;
  b.g_rad_s = c.suspension.stiffness_Nm_rad / c.params.momentum_Nms;  // g = C/G (book §5.4.3, digest §6 item 6: positive)
  return b;
}

// The gimbal triad at beta: g, h, s = g x h.
struct Triad {
  Vec3 g, h, s;
};
Triad triad(const CmgComponent& c, double beta) {
  return {act::cmg_spin_direction_B(c.params, beta), c.params.gimbal_axis_B, act::cmg_torque_direction_B(c.params, beta)};
}

}  // namespace

void validate_cmg_suspension(const CmgComponent& c) {
  const CmgComponent::Suspension& s = c.suspension;
  if (s.model == Model::Rigid) return;
  if (c.inner.present) fail(c, "a suspended rotor needs a single-gimbal CMG (no inner gimbal)");
  if (c.rotor.inertia_kgm2 != 0.0) fail(c, "a suspended rotor needs a constant G (no variable-speed rotor)");
  if (!finite_positive(s.stiffness_Nm_rad)) fail(c, "the stiffness must be finite and > 0");
  for (int k = 0; k < 2; ++k)
    if (!std::isfinite(s.initial_tilt_rad[k]) || !std::isfinite(s.initial_tilt_rate_rad_s[k])) fail(c, "the initial tilt and tilt rate must be finite");
  if (s.model == Model::Elastic) {
    if (!finite_positive(s.transverse_inertia_kgm2)) fail(c, "elastic: the transverse inertia I3 must be finite and > 0");
    if (!finite_non_negative(s.damping_Nms_rad)) fail(c, "elastic: the damping must be finite and >= 0");
    return;
  }
  if (!finite_non_negative(s.bearing.T_s)) fail(c, "em_bearing: the derivative time T must be finite and >= 0");
  if (!finite_non_negative(s.bearing.T0_s)) fail(c, "em_bearing: the integral time T0 must be finite and >= 0 (0: PD)");
  if (s.initial_tilt_rate_rad_s[0] != 0.0 || s.initial_tilt_rate_rad_s[1] != 0.0)
    fail(c, "em_bearing: the precession-only model has no tilt-rate state (initial_tilt_rate must be 0)");
}

Eigen::Vector4d cmg_suspension_initial_state(const CmgComponent& c) {
  const CmgComponent::Suspension& s = c.suspension;
  if (s.model == Model::Elastic) return {s.initial_tilt_rad[0], s.initial_tilt_rate_rad_s[0], s.initial_tilt_rad[1], s.initial_tilt_rate_rad_s[1]};
  return {s.initial_tilt_rad[0], s.initial_tilt_rad[1], 0.0, 0.0};
}

Eigen::Vector2d cmg_suspension_tilt(const CmgComponent& c, const Eigen::Vector4d& x) {
  return c.suspension.model == Model::Elastic ? Eigen::Vector2d(x[0], x[2]) : Eigen::Vector2d(x[0], x[1]);
}

Vec3 cmg_suspended_momentum_B(const CmgComponent& c, double beta, const Eigen::Vector4d& x) {
  const Triad t = triad(c, beta);
  const double G = c.params.momentum_Nms;
  const Eigen::Vector2d a = cmg_suspension_tilt(c, x);
  Vec3 h = G * (t.g - a[0] * t.s + a[1] * t.h);
  if (c.suspension.model == Model::Elastic) h += c.suspension.transverse_inertia_kgm2 * (x[1] * t.h + x[3] * t.s);
  return h;
}

CmgSuspensionRates cmg_suspension_rates(const CmgComponent& c, double beta, double beta_rate, double lambda, const Eigen::Vector4d& x,
                                        const Vec3& w_B) {
  const CmgComponent::Suspension& sp = c.suspension;
  const Triad t = triad(c, beta);
  const double G = c.params.momentum_Nms;
  const Eigen::Vector2d a = cmg_suspension_tilt(c, x);
  // the gimbal frame's absolute rate Omega_g = w + beta' h seen by the tilted rotor (header: to first order in the tilt)
  const double wg = w_B.dot(t.g);
  const double rate_h = w_B.dot(t.h) + beta_rate - a[1] * wg;  // the absolute precession rate about h
  const double rate_s = w_B.dot(t.s) + a[0] * wg;
  CmgSuspensionRates r;
  double a1d = 0, a2d = 0, a1dd = 0, a2dd = 0, I3 = 0;
  if (sp.model == Model::Elastic) {
    I3 = sp.transverse_inertia_kgm2;
    const double rho1 = std::sqrt(sp.stiffness_Nm_rad / I3), nu = G / I3, d = sp.damping_Nms_rad / I3;
    r.tilt_dot = act::rotor_suspension_derivative(x, rho1, nu);  // Fig. 5.18 on a fixed base
    r.tilt_dot[1] += -nu * rate_s - d * x[1];
    r.tilt_dot[3] += nu * rate_h - d * x[3];
    a1d = x[1];
    a2d = x[3];
    a1dd = r.tilt_dot[1];
    a2dd = r.tilt_dot[3];
    r.gimbal_load_Nm = sp.stiffness_Nm_rad * x[0] + sp.damping_Nms_rad * x[1];
  } else {
    const act::EmBearingRates e = act::em_bearing_rates(bearing_params(c), x, rate_h, lambda, rate_s);  // (5.2), corrected
    r.tilt_dot = e.derivative;
    a1d = e.derivative[0];
    a2d = e.derivative[1];
    r.gimbal_load_Nm = sp.stiffness_Nm_rad * e.W_alpha1;  // M1 = C W alpha1 (book §5.4.3)
  }
  r.h_B = G * (t.g - a[0] * t.s + a[1] * t.h) + I3 * (a1d * t.h + a2d * t.s);
  r.h_dot_B = G * (-(beta_rate + a1d) * t.s - a[0] * beta_rate * t.g + a2d * t.h) + I3 * (a1dd * t.h + a2dd * t.s + a2d * beta_rate * t.g);
  return r;
}

}  // namespace kosmodyn::sim::spacecraft
