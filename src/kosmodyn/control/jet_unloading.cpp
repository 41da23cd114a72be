// Jet momentum unloading: jet_unloading.hpp says what and why.
#include "kosmodyn/control/jet_unloading.hpp"

#include <cmath>

#include "kosmodyn/control/argument_checks.hpp"

namespace kosmodyn::control {

namespace {
int sgn(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }
}  // namespace

void validate(const JetUnloadingParams& p) {
  for (int i = 0; i < 3; ++i) {
    const double off = p.off_level_Nms[i], on = p.on_level_Nms[i];
    if (!std::isfinite(off) || off < 0.0) detail::fail("jet_unloading_step", "off_level_Nms (H_0)", "finite and >= 0", off);
    if (!std::isfinite(on) || !(on > off)) detail::fail("jet_unloading_step", "on_level_Nms (H_p)", "finite and > off_level_Nms (H_0)", on);
    detail::require_positive("jet_unloading_step", "jet_torque_Nm (M_p)", p.jet_torque_Nm[i]);
    if (p.scheme == JetUnloadingScheme::ClosedLoop) detail::require_positive("jet_unloading_step", "brake_torque_Nm", p.brake_torque_Nm[i]);
  }
  detail::require_finite("jet_unloading_step", "feedforward_gain (k_M)", p.feedforward_gain);
}

Vec3 jet_unloading_trigger_B(JetUnloadingTrigger trigger, const Vec3& H, const Mat3& I_B, const Vec3& w_B) {
  if (!H.allFinite()) detail::fail("jet_unloading_trigger_B", "H_wheels_B", "finite", std::nan(""));
  if (trigger == JetUnloadingTrigger::WheelMomentum) return H;
  if (!I_B.allFinite() || !w_B.allFinite()) detail::fail("jet_unloading_trigger_B", "I_B and w_B", "finite", std::nan(""));
  return I_B * w_B + H;  // book [6.1-h]
}

JetUnloadingCommand jet_unloading_step(const JetUnloadingParams& p, JetUnloadingState& s, const Vec3& H) {
  validate(p);
  for (int i = 0; i < 3; ++i) detail::require_finite("jet_unloading_step", "momentum_B_Nms", H[i]);
  JetUnloadingCommand c;
  for (int i = 0; i < 3; ++i) {
    const double a = std::abs(H[i]);
    if (s.sign[i] == 0 && a > p.on_level_Nms[i]) s.sign[i] = sgn(H[i]);  // switch on, sign latched (§2.1 step 2)
    else if (s.sign[i] != 0 && a <= p.off_level_Nms[i]) s.sign[i] = 0;  // off at H_0 (step 4)
    const int si = s.sign[i];
    if (si == 0) continue;
    c.active = true;
    c.thrusters[i] = -si;
    switch (p.scheme) {
      case JetUnloadingScheme::OpenLoop:
        c.jet_torque_B_Nm[i] = -p.jet_torque_Nm[i] * si;  // -M_p sign H
        break;
      case JetUnloadingScheme::ClosedLoop:
        // the wheel brakes (dH/dt = -M_brake s, body torque +M_brake s) and the jets hold the attitude
        c.wheel_torque_B_Nm[i] = p.brake_torque_Nm[i] * si;
        c.jet_torque_B_Nm[i] = -p.brake_torque_Nm[i] * si;
        c.jets_control_attitude[i] = true;
        break;
      case JetUnloadingScheme::FeedForward:
        c.jet_torque_B_Nm[i] = -p.jet_torque_Nm[i] * si;                           // u_p
        c.wheel_torque_B_Nm[i] = p.feedforward_gain * c.jet_torque_B_Nm[i];         // k_M u_p
        break;
    }
  }
  return c;
}

double jet_unloading_time_s(double H_p, double H_0, double M_p, double M_b) {
  if (!std::isfinite(H_0) || H_0 < 0.0) detail::fail("jet_unloading_time_s", "off_level_Nms (H_0)", "finite and >= 0", H_0);
  if (!std::isfinite(H_p) || !(H_p > H_0)) detail::fail("jet_unloading_time_s", "on_level_Nms (H_p)", "finite and > H_0", H_p);
  detail::require_positive("jet_unloading_time_s", "jet_torque_Nm (M_p)", M_p);
  detail::require_finite("jet_unloading_time_s", "disturbance_Nm (M_b)", M_b);
  if (!(M_p > M_b)) detail::fail("jet_unloading_time_s", "disturbance_Nm (M_b)", "< jet_torque_Nm (the jets must overcome it)", M_b);
  return (H_p - H_0) / (M_p - M_b);  // [6.1-c] solved for |H| = H_0; M_b = 0: [6.1-d]
}

bool jet_torque_is_feasible(double M_p, double M_b, double M_w) {
  detail::require_positive("jet_torque_is_feasible", "jet_torque_Nm", M_p);
  detail::require_finite("jet_torque_is_feasible", "disturbance_Nm", M_b);
  detail::require_positive("jet_torque_is_feasible", "wheel_torque_Nm", M_w);
  return std::abs(M_b) < M_p && M_p < M_w;  // book §6.1: M_b < M_p < wheel torque
}

}  // namespace kosmodyn::control
