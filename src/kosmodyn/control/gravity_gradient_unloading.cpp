// Gravity-gradient momentum unloading: gravity_gradient_unloading.hpp says what and why.
#include "kosmodyn/control/gravity_gradient_unloading.hpp"

#include <algorithm>
#include <cmath>

#include "kosmodyn/control/argument_checks.hpp"
#include "kosmodyn/models/disturbances/gravity_gradient.hpp"

namespace kosmodyn::control {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_inertia(const char* function, const Mat3& I) {
  if (!I.allFinite()) detail::fail(function, "I_B", "finite", std::nan(""));
  for (int i = 0; i < 3; ++i) detail::require_positive(function, "I_B diagonal", I(i, i));
  const double scale = I.trace();
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) detail::fail(function, "I_B", "symmetric", (I - I.transpose()).cwiseAbs().maxCoeff());
}
// The closed forms (offset, 45 deg rate) assume principal axes, as book §6.3 does.
void check_principal(const char* function, const Mat3& I) {
  check_inertia(function, I);
  const double off = std::max({std::abs(I(0, 1)), std::abs(I(0, 2)), std::abs(I(1, 2))});
  if (off > 1e-12 * I.trace()) detail::fail(function, "I_B products of inertia", "zero (book §6.3: principal axes)", off);
  if (!(std::abs(I(1, 1) - I(0, 0)) > 1e-12 * I.trace())) detail::fail(function, "I_y - I_x", "non-zero (no gravity torque otherwise)", I(1, 1) - I(0, 0));
}
int sgn(double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); }

}  // namespace

double gravity_unloading_torque_Nm(const Mat3& I, double w0, double theta) {
  check_inertia("gravity_unloading_torque_Nm", I);
  detail::require_positive("gravity_unloading_torque_Nm", "orbital_rate_rad_s", w0);
  detail::require_finite("gravity_unloading_torque_Nm", "offset_rad", theta);
  // e_r in body axes after the pitch turn theta [6.3-a]; a unit radius with mu = omega0^2 gives
  // 3 (mu/r0^3) e_r x (I e_r) of (2.19) with mu/r0^3 = omega0^2 (2.20).
  const Vec3 e_r(std::sin(theta), std::cos(theta), 0.0);
  return models::disturbances::gravity_gradient_torque_B(w0 * w0, e_r, I).z();
}

double max_gravity_dump_rate_Nm(const Mat3& I, double w0) {
  check_principal("max_gravity_dump_rate_Nm", I);
  detail::require_positive("max_gravity_dump_rate_Nm", "orbital_rate_rad_s", w0);
  return 1.5 * w0 * w0 * std::abs(I(1, 1) - I(0, 0));
}

double gravity_unloading_offset_rad(const Mat3& I, double w0, double H, double T) {
  const double rate = max_gravity_dump_rate_Nm(I, w0);
  detail::require_finite("gravity_unloading_offset_rad", "stored_momentum_Nms", H);
  if (H == 0.0) detail::fail("gravity_unloading_offset_rad", "stored_momentum_Nms", "non-zero", H);
  detail::require_positive("gravity_unloading_offset_rad", "hold_time_s", T);
  const double s = std::abs(H) / (rate * T);
  if (s > 1.0) detail::fail("gravity_unloading_offset_rad", "hold_time_s", "long enough: >= |H|/(1.5 w0^2 |I_y - I_x|) at 45 deg", T);
  // sign M_rz = -sign H with M_rz ~ (I_y - I_x) sin 2 theta (digest §5 item 14)
  return -sgn(H) * sgn(I(1, 1) - I(0, 0)) * 0.5 * std::asin(s);
}

double gravity_unloading_time_s(const Mat3& I, double w0, double H, double theta) {
  check_principal("gravity_unloading_time_s", I);
  detail::require_finite("gravity_unloading_time_s", "stored_momentum_Nms", H);
  const double M = gravity_unloading_torque_Nm(I, w0, theta);
  if (!(M * H < 0.0)) detail::fail("gravity_unloading_time_s", "offset_rad", "such that M_rz opposes H_z (sign M_rz = -sign H_z)", theta);
  return std::abs(H) / std::abs(M);  // [6.3-c] in magnitudes
}

GravityUnloadingPlan plan_gravity_gradient_unloading(const GravityUnloadingRequest& r) {
  const char* f = "plan_gravity_gradient_unloading";
  check_principal(f, r.I_B);
  detail::require_positive(f, "orbital_rate_rad_s", r.orbital_rate_rad_s);
  detail::require_finite(f, "stored_momentum_Nms", r.stored_momentum_Nms);
  if (r.stored_momentum_Nms == 0.0) detail::fail(f, "stored_momentum_Nms", "non-zero", 0.0);
  detail::require_positive(f, "wheel_limit_Nms", r.wheel_limit_Nms);
  detail::require_positive(f, "turn_momentum_Nms", r.turn_momentum_Nms);
  if (!std::isfinite(r.spin_up_time_s) || r.spin_up_time_s < 0.0) detail::fail(f, "spin_up_time_s", "finite and >= 0", r.spin_up_time_s);
  const double peak = std::abs(r.stored_momentum_Nms) + r.turn_momentum_Nms;
  if (peak > r.wheel_limit_Nms) detail::fail(f, "turn_momentum_Nms", "<= wheel_limit_Nms - |stored_momentum_Nms| (book §6.3)", r.turn_momentum_Nms);
  GravityUnloadingPlan p;
  const double H = r.stored_momentum_Nms;
  p.offset_rad = r.hold_time_s ? gravity_unloading_offset_rad(r.I_B, r.orbital_rate_rad_s, H, *r.hold_time_s)
                               : -sgn(H) * sgn(r.I_B(1, 1) - r.I_B(0, 0)) * kPi / 4.0;
  p.torque_Nm = gravity_unloading_torque_Nm(r.I_B, r.orbital_rate_rad_s, p.offset_rad);
  p.dump_rate_Nm = std::abs(p.torque_Nm);
  p.hold_time_s = gravity_unloading_time_s(r.I_B, r.orbital_rate_rad_s, H, p.offset_rad);
  p.turn_rate_rad_s = r.turn_momentum_Nms / r.I_B(2, 2);  // [6.3-d]
  p.turn_time_s = std::abs(p.offset_rad) / p.turn_rate_rad_s + r.spin_up_time_s;
  p.total_time_s = 2.0 * p.turn_time_s + p.hold_time_s;
  p.peak_wheel_momentum_Nms = peak;
  return p;
}

}  // namespace kosmodyn::control
