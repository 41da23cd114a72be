// Gravity-gradient unloading (control/gravity_gradient_unloading.hpp), book §6.3 (digest
// reference/book_ch6_8.md §1.9, §2.8, §3.1, §5 item 14), against the digest's illustrative
// numbers and an independent planar integration: the pitch motion of a body with a pitch wheel on
// a circular orbit, a PD wheel loop tracking the planned turn-hold-turn profile, the gravity torque
// formed here from the inertial geometry (radius and body axes in the orbit plane).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "kosmodyn/control/gravity_gradient_unloading.hpp"
#include "kosmodyn/models/orbit/central_body.hpp"

namespace {

using namespace kosmodyn::control;
using kosmodyn::math::Mat3;
using kosmodyn::math::Vec3;

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

// Digest §3.1: I_y - I_x = 1000 kg m^2 (an elongated cylinder along x: I_x = 200, I_y = I_z = 1200),
// h = 850 km with the book's mu and R (§2.8.1, §6.2.2).
struct Case {
  Mat3 I = Vec3(200.0, 1200.0, 1200.0).asDiagonal();
  double r = kosmodyn::models::orbit::earth_book().radius_m + 850.0e3;
  double w0 = std::sqrt(kosmodyn::models::orbit::earth_book().mu_m3_s2 / (r * r * r));
};

TEST(GravityUnloading, DigestNumbers) {
  const Case c;
  EXPECT_NEAR(2.0 * kPi / c.w0, 6105.4, 0.05);   // T
  EXPECT_NEAR(c.w0, 1.0291e-3, 0.00005e-3);      // omega0
  // [6.3-b] at 45 deg: 1.5 omega0^2 1000 = 1.589e-3 N m; its sign opposes H
  EXPECT_NEAR(max_gravity_dump_rate_Nm(c.I, c.w0), 1.589e-3, 0.0005e-3);
  EXPECT_NEAR(gravity_unloading_torque_Nm(c.I, c.w0, deg(45.0)), 1.5 * c.w0 * c.w0 * 1000.0, 1e-15);
  EXPECT_NEAR(gravity_unloading_torque_Nm(c.I, c.w0, deg(-45.0)), -1.5 * c.w0 * c.w0 * 1000.0, 1e-15);
  // [6.3-b] at any angle: 3 omega0^2 (I_y - I_x) sin cos
  for (double th : {0.1, 0.3, -0.7, 1.2}) EXPECT_NEAR(gravity_unloading_torque_Nm(c.I, c.w0, th), 3.0 * c.w0 * c.w0 * 1000.0 * std::sin(th) * std::cos(th), 1e-16);
  // [6.3-c] H_p = 5 N m s: t_p = 3147 s
  EXPECT_NEAR(gravity_unloading_time_s(c.I, c.w0, 5.0, deg(-45.0)), 3147.0, 0.5);
  // the offset for a given time: |sin 2 theta| = |H|/(M_max T), sign theta = -sign H for I_y > I_x
  const double th = gravity_unloading_offset_rad(c.I, c.w0, 5.0, 4000.0);
  EXPECT_NEAR(th, -0.5 * std::asin(5.0 / (1.5 * c.w0 * c.w0 * 1000.0 * 4000.0)), 1e-15);
  EXPECT_NEAR(gravity_unloading_time_s(c.I, c.w0, 5.0, th), 4000.0, 1e-9);
  EXPECT_GT(gravity_unloading_offset_rad(c.I, c.w0, -5.0, 4000.0), 0.0);
  // I_x > I_y: the sign turns (digest §5 item 14)
  const Mat3 I2 = Vec3(1200.0, 200.0, 1200.0).asDiagonal();
  EXPECT_GT(gravity_unloading_offset_rad(I2, c.w0, 5.0, 4000.0), 0.0);
}

// The plan against the integration. State: pitch offset theta from F_orb-A (about body z = z0 =
// -orbit normal), its rate, and the wheel momentum H; the body's z rate is theta' - omega0, so
// I_z theta'' = M_g - dH/dt (book (4.1), the planar case). The wheel loop (PD at 0.1 rad/s,
// damping 1, on the reference angle and rate) tracks the planned profile. The gravity
// torque is 3 omega0^2 (r_hat x I r_hat)_z with r_hat in body axes from the angles in the orbit
// plane: body x at the inertial angle u + pi/2 - theta, body y 90 deg behind it, the radius at u.
void run_plan(double hold_time_or_zero) {
  const Case c;
  GravityUnloadingRequest req;
  req.I_B = c.I;
  req.orbital_rate_rad_s = c.w0;
  req.stored_momentum_Nms = 5.0;
  req.wheel_limit_Nms = 10.0;
  req.turn_momentum_Nms = 2.0;
  if (hold_time_or_zero > 0.0) req.hold_time_s = hold_time_or_zero;
  const GravityUnloadingPlan plan = plan_gravity_gradient_unloading(req);
  EXPECT_NEAR(plan.turn_rate_rad_s, 2.0 / 1200.0, 1e-15);  // [6.3-d]
  EXPECT_NEAR(plan.peak_wheel_momentum_Nms, 7.0, 1e-15);
  const double th1 = plan.offset_rad, tt = plan.turn_time_s, tp = plan.hold_time_s;
  auto ref = [&](double t, double& a, double& ad) {
    const double rate = th1 / tt;
    if (t < tt) { a = rate * t; ad = rate; }
    else if (t < tt + tp) { a = th1; ad = 0.0; }
    else if (t < 2 * tt + tp) { a = th1 - rate * (t - tt - tp); ad = -rate; }
    else { a = 0.0; ad = 0.0; }
  };
  const double Iz = 1200.0, nu = 0.1, Kp = Iz * nu * nu, Kd = 2.0 * Iz * nu;
  auto gravity = [&](double t, double theta) {
    const double u = c.w0 * t, psi = u + kPi / 2.0 - theta;
    const Vec3 r_hat(std::cos(u - psi), std::cos(u - (psi - kPi / 2.0)), 0.0);
    return 3.0 * c.w0 * c.w0 * r_hat.cross(c.I * r_hat).z();
  };
  using V3 = Eigen::Vector3d;  // theta, theta', H
  auto f = [&](double t, const V3& x) {
    double a, ad;
    ref(t, a, ad);
    const double u = -Kp * (x[0] - a) - Kd * (x[1] - ad);  // the wheel's body torque, -dH/dt
    return V3(x[1], (gravity(t, x[0]) + u) / Iz, -u);
  };
  V3 x(0.0, 0.0, 5.0);
  const double dt = 0.5;
  double t = 0.0, H_hold_start = 0.0, H_hold_end = 0.0, t_hold_start = -1.0, t_hold_end = -1.0;
  // the hold is measured from 200 s after the turn (the loop's critically damped tail
  // nu t e^(-nu t) is then 4e-8 of the turn rate) to 10 s before the turn back (whose first
  // sample already moves the wheel)
  const double settle = 200.0;
  const double T_end = plan.total_time_s + 200.0;
  while (t < T_end - 1e-9) {
    if (t_hold_start < 0.0 && t >= tt + settle) { H_hold_start = x[2]; t_hold_start = t; }
    if (t_hold_end < 0.0 && t >= tt + tp - 10.0) { H_hold_end = x[2]; t_hold_end = t; }
    const V3 k1 = f(t, x), k2 = f(t + dt / 2, x + dt / 2 * k1), k3 = f(t + dt / 2, x + dt / 2 * k2), k4 = f(t + dt, x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += dt;
  }
  // the hold dumps |M_rz| per second, to 1e-3 relative (the PD's static offset M/Kp ~ 1e-4 rad
  // changes sin 2 theta by 3e-4 relative at 22 deg, by 1e-8 at 45 deg)
  const double predicted = (t_hold_end - t_hold_start) * plan.dump_rate_Nm;
  EXPECT_NEAR(H_hold_start - H_hold_end, predicted, 1e-3 * predicted);
  // the whole manoeuvre: the hold's |H| plus what the turns dump, which the book neglects; a linear
  // turn to theta1 over tt dumps (1.5 w0^2 dI) tt (1 - cos 2 theta1)/(2 theta1) each way
  const double turns = 2.0 * 1.5 * c.w0 * c.w0 * 1000.0 * tt * (1.0 - std::cos(2.0 * th1)) / (2.0 * std::abs(th1));
  const double L_end = x[2] + Iz * x[1];  // the body's z momentum relative to the orbital frame's own
  EXPECT_NEAR(5.0 - L_end, 5.0 + turns, 5e-3 * 5.0) << "turns " << turns;
  EXPECT_NEAR(x[0], 0.0, 1e-3);  // back to the nominal attitude
  std::printf("plan: theta %.3f deg, hold %.1f s, turns %.1f s each; hold dumped %.5f N m s (predicted %.5f); wheel %.4f N m s at the end"
              " (turns dumped %.4f)\n",
              th1 * 180.0 / kPi, tp, tt, H_hold_start - H_hold_end, (t_hold_end - t_hold_start) * plan.dump_rate_Nm, x[2], turns);
}

TEST(GravityUnloading, ManoeuvreAt45DegreesDumpsThePredictedMomentumInThePredictedTime) { run_plan(0.0); }
TEST(GravityUnloading, ManoeuvreForAGivenHoldTimeDumpsThePredictedMomentum) { run_plan(4500.0); }

TEST(GravityUnloading, BadInputsAreRefused) {
  const Case c;
  EXPECT_THROW(gravity_unloading_offset_rad(c.I, c.w0, 5.0, 1000.0), std::invalid_argument);  // 45 deg cannot do it in 1000 s
  EXPECT_THROW(gravity_unloading_offset_rad(c.I, c.w0, 0.0, 4000.0), std::invalid_argument);
  EXPECT_THROW(gravity_unloading_offset_rad(c.I, 0.0, 5.0, 4000.0), std::invalid_argument);
  EXPECT_THROW(gravity_unloading_offset_rad(Mat3(Vec3(500.0, 500.0, 800.0).asDiagonal()), c.w0, 5.0, 4000.0), std::invalid_argument);
  Mat3 Ip = c.I;
  Ip(0, 1) = Ip(1, 0) = 10.0;
  EXPECT_THROW(gravity_unloading_offset_rad(Ip, c.w0, 5.0, 4000.0), std::invalid_argument);
  EXPECT_THROW(gravity_unloading_time_s(c.I, c.w0, 5.0, deg(45.0)), std::invalid_argument);  // adds momentum
  GravityUnloadingRequest r;
  r.I_B = c.I;
  r.orbital_rate_rad_s = c.w0;
  r.stored_momentum_Nms = 5.0;
  r.wheel_limit_Nms = 6.0;
  r.turn_momentum_Nms = 2.0;  // 5 + 2 > 6
  EXPECT_THROW(plan_gravity_gradient_unloading(r), std::invalid_argument);
  r.wheel_limit_Nms = 10.0;
  r.spin_up_time_s = -1.0;
  EXPECT_THROW(plan_gravity_gradient_unloading(r), std::invalid_argument);
}

}  // namespace
