// Slew profiles and their closed forms (control/slew_design): the book's V8 coefficients, the
// optimality claims of §4.7, and each profile's peak torque, momentum, energy and power against
// an independent numerical integration of the single-axis model I w' = M, dH/dt = -M.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "kosmodyn/control/slew_design.hpp"

namespace kosmodyn::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- V8 (digest book_ch3_4 §4 V8, book §4.7 and §4.8.1) -----------------------------------------

TEST(SlewV8, BookCoefficientsOfTheThreeRows) {
  // The book prints exact rationals (4, 2, 2, 8; 4.5, 1.5, 9/8, 6.75; inf, 1, 1/2, inf): the
  // tolerance is rounding only (1e-14 relative; x = 1/3 is not a binary number).
  const double tol = 1e-14;
  const SlewCoefficients bb = slew_coefficients(0.5);
  EXPECT_NEAR(bb.torque, 4.0, 4.0 * tol);
  EXPECT_NEAR(bb.momentum, 2.0, 2.0 * tol);
  EXPECT_NEAR(bb.energy, 2.0, 2.0 * tol);
  EXPECT_NEAR(bb.power, 8.0, 8.0 * tol);
  const SlewCoefficients mp = slew_coefficients(1.0 / 3.0);
  EXPECT_NEAR(mp.torque, 4.5, 4.5 * tol);
  EXPECT_NEAR(mp.momentum, 1.5, 1.5 * tol);
  EXPECT_NEAR(mp.energy, 9.0 / 8.0, tol);
  EXPECT_NEAR(mp.power, 6.75, 6.75 * tol);
  const SlewCoefficients me = slew_coefficients(0.0);
  EXPECT_TRUE(std::isinf(me.torque));
  EXPECT_EQ(me.momentum, 1.0);
  EXPECT_EQ(me.energy, 0.5);
  EXPECT_TRUE(std::isinf(me.power));
  // the book's ratios to T_m,min = 1/2 (the t1 -> 0 row): 4 and 2.25
  EXPECT_NEAR(bb.energy / me.energy, 4.0, 4.0 * tol);
  EXPECT_NEAR(mp.energy / me.energy, 2.25, 2.25 * tol);
  // t1 -> 0 approaches the limit row continuously
  const SlewCoefficients small = slew_coefficients(1e-9);
  EXPECT_NEAR(small.momentum, 1.0, 2e-9);
  EXPECT_NEAR(small.energy, 0.5, 2e-9);
  EXPECT_GT(small.torque, 1e8);
  EXPECT_GT(small.power, 1e8);
}

TEST(SlewV8, DimensionalFiguresAreTheCoefficientsTimesTheBookUnits) {
  // (4.12) through the plan (omega_n, t1) against the V8 table's units I phi/t^2, I phi/t,
  // I^2 phi^2/(I_M t^2), I^2 phi^2/(I_M t^3).
  const double I = 600.0, I_M = 0.17, phi = 60.0 * kPi / 180.0, T = 300.0;
  for (const auto& [kind, M, H, Tm, N] : {std::tuple{SlewKind::BangBang, 4.0, 2.0, 2.0, 8.0},
                                          std::tuple{SlewKind::MinimumPeakPower, 4.5, 1.5, 9.0 / 8.0, 6.75}}) {
    const SlewLoads l = slew_loads(plan_slew(kind, phi, T), I, I_M);
    ASSERT_TRUE(l.wheel.has_value());
    EXPECT_NEAR(l.peak_torque_Nm, M * I * phi / (T * T), 1e-14 * l.peak_torque_Nm) << slew_kind_name(kind);
    EXPECT_NEAR(l.peak_momentum_Nms, H * I * phi / T, 1e-14 * l.peak_momentum_Nms);
    EXPECT_NEAR(l.wheel->wheel_energy_J, Tm * I * I * phi * phi / (I_M * T * T), 1e-13 * l.wheel->wheel_energy_J);
    EXPECT_NEAR(l.wheel->peak_power_W, N * I * I * phi * phi / (I_M * T * T * T), 1e-13 * l.wheel->peak_power_W);
    // book §4.7: n = 1 + I/I_M, eta = 1/n ~ I_M/I; T + T_m = 1/2 I w_n^2 (1 + I/I_M)
    EXPECT_NEAR(l.wheel->energy_ratio, 1.0 + I / I_M, 1e-12);
    EXPECT_NEAR(l.wheel->efficiency, I_M / I, 1e-3 * I_M / I);
    EXPECT_NEAR(l.wheel->spin_up_work_J, l.body_energy_J * (1.0 + I / I_M), 1e-12 * l.wheel->spin_up_work_J);
  }
}

TEST(SlewV8, MinimumPeakPowerIsAtAThirdAndBangBangIsTimeOptimal) {
  // Book §4.7: N ~ 1/((t_n - t1)^2 t1) is least at t1 = t_n/3. Found here by a golden-section
  // search on the coefficient (independent of the 1/3 in slew_accel_time_s).
  double a = 1e-6, b = 0.5;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 200; ++i) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (slew_coefficients(c).power < slew_coefficients(d).power) b = d; else a = c;
  }
  EXPECT_NEAR(0.5 * (a + b), 1.0 / 3.0, 1e-7);
  EXPECT_NEAR(slew_accel_time_s(SlewKind::MinimumPeakPower, 300.0), 100.0, 1e-12);
  // Book §3.5/§4.7: with torque M the shortest slew is t_min = 2 sqrt(I phi/M), and the
  // bang-bang plan of that duration needs exactly M.
  const double I = 400.0, phi = 0.7, M = 0.05;
  const double t_min = minimum_slew_time_s(I, phi, M);
  EXPECT_NEAR(slew_loads(plan_slew(SlewKind::BangBang, phi, t_min), I).peak_torque_Nm, M, 1e-15);
  // any trapezoid of that duration needs more torque
  EXPECT_GT(slew_loads(plan_slew(SlewKind::Trapezoid, phi, t_min, 0.45 * t_min), I).peak_torque_Nm, M);
  // book §4.8.1 inverse: with H and M limits the time is phi/(H/I) + (H/I)/(M/I) when w_n = H/I is
  // reached, and t_min when it is not
  const double H = 0.5 * I * std::sqrt(M / I * phi);  // half the triangle's peak rate
  EXPECT_NEAR(minimum_slew_time_s(I, phi, M, H), phi / (H / I) + (H / I) / (M / I), 1e-9);
  EXPECT_NEAR(minimum_slew_time_s(I, phi, M, 10.0 * H), t_min, 1e-9);
}

TEST(SlewV8, ArgumentsAreChecked) {
  EXPECT_THROW(slew_coefficients(0.6), std::invalid_argument);
  EXPECT_THROW(slew_coefficients(-0.1), std::invalid_argument);
  EXPECT_THROW(plan_slew(SlewKind::BangBang, 0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(plan_slew(SlewKind::BangBang, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(plan_slew(SlewKind::Trapezoid, 1.0, 10.0, 6.0), std::invalid_argument);
  EXPECT_THROW(plan_slew(SlewKind::Trapezoid, 1.0, 10.0, 0.0), std::invalid_argument);
  EXPECT_THROW(slew_loads(plan_slew(SlewKind::BangBang, 1.0, 10.0), -1.0), std::invalid_argument);
  EXPECT_THROW(slew_loads(plan_slew(SlewKind::BangBang, 1.0, 10.0), 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(minimum_slew_time_s(1.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_EQ(slew_kind_from_name("bang_bang"), SlewKind::BangBang);
  EXPECT_EQ(slew_kind_from_name("minimum_peak_power"), SlewKind::MinimumPeakPower);
  EXPECT_EQ(slew_kind_from_name("trapezoid"), SlewKind::Trapezoid);
  EXPECT_FALSE(slew_kind_from_name("bang-bang").has_value());
}

// ---- closed forms against a numerical integration of the profile --------------------------------

/// Integrates I w' = M(t), dH/dt = -M(t) (H the wheel's absolute momentum, book (4.11)) and the
/// motor's work dW/dt = (-M)(H/I_M - w) (rotor torque times the speed relative to the body) by
/// RK4 with n steps, M(t) = slew_state(...).torque_Nm only (the profile's own rate and angle are
/// not used), and keeps the peaks.
struct Integrated {
  double angle = 0, rate = 0, H = 0;
  double peak_torque = 0, peak_H = 0, peak_wheel_energy = 0, peak_wheel_power = 0, peak_motor_power = 0, peak_work = 0;
  double worst_angle_gap = 0, worst_rate_gap = 0;  // against slew_state's angle and rate
};
Integrated integrate(const SlewPlan& p, double I, double I_M, int n) {
  Integrated r;
  const double h = p.duration_s / n;
  auto M = [&](double t) { return slew_state(p, I, t).torque_Nm; };
  double th = 0, w = 0, H = 0, W = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * h;
    // state (th, w, H, W); derivatives (w, M/I, -M, -M (H/I_M - w))
    auto f = [&](double tt, double w_, double H_, double out[4]) {
      const double m = M(tt);
      out[0] = w_;
      out[1] = m / I;
      out[2] = -m;
      out[3] = -m * (H_ / I_M - w_);
    };
    double k1[4], k2[4], k3[4], k4[4];
    f(t, w, H, k1);
    f(t + 0.5 * h, w + 0.5 * h * k1[1], H + 0.5 * h * k1[2], k2);
    f(t + 0.5 * h, w + 0.5 * h * k2[1], H + 0.5 * h * k2[2], k3);
    f(t + h, w + h * k3[1], H + h * k3[2], k4);
    th += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    w += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    H += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
    W += h / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
    const double m = M(t + 0.5 * h);  // the torque inside the step (it jumps at the ends)
    r.peak_torque = std::max(r.peak_torque, std::abs(m));
    r.peak_H = std::max(r.peak_H, std::abs(H));
    r.peak_wheel_energy = std::max(r.peak_wheel_energy, 0.5 * H * H / I_M);
    r.peak_wheel_power = std::max(r.peak_wheel_power, std::abs(-m * H / I_M));
    r.peak_motor_power = std::max(r.peak_motor_power, std::abs(-m * (H / I_M - w)));
    r.peak_work = std::max(r.peak_work, W);
    const SlewState s = slew_state(p, I, t + h);
    r.worst_angle_gap = std::max(r.worst_angle_gap, std::abs(th - s.angle_rad));
    r.worst_rate_gap = std::max(r.worst_rate_gap, std::abs(w - s.rate_rad_s));
  }
  r.angle = th;
  r.rate = w;
  r.H = H;
  return r;
}

TEST(SlewClosedForms, AgreeWithANumericalIntegrationOfEachProfile) {
  // Tolerance: the torque jumps inside an RK4 step at the profile's corners (not aligned with the
  // steps), an O(h) error of eps h per corner: relative h/t1 <= 2e-5 with n = 200000 and
  // t1 >= T/10; the peaks, read at the step ends, miss the true peak by the same order. 1e-4.
  const double I = 350.0, I_M = 0.08, T = 200.0;
  const int n = 200000;
  struct Case {
    SlewKind kind;
    double angle, t1;
  };
  for (const Case& c : {Case{SlewKind::BangBang, 1.2, 0}, Case{SlewKind::MinimumPeakPower, 1.2, 0}, Case{SlewKind::Trapezoid, 1.2, 20.0},
                        Case{SlewKind::Trapezoid, -0.4, 70.0}, Case{SlewKind::MinimumPeakPower, -2.5, 0}}) {
    const SlewPlan p = plan_slew(c.kind, c.angle, T, c.t1);
    const SlewLoads l = slew_loads(p, I, I_M);
    const Integrated r = integrate(p, I, I_M, n);
    const std::string what = std::string(slew_kind_name(c.kind)) + " " + std::to_string(c.angle);
    const double tol = 1e-4;
    // rest to rest, by the angle
    EXPECT_NEAR(r.angle, c.angle, tol * std::abs(c.angle)) << what;
    EXPECT_NEAR(r.rate, 0.0, tol * p.coast_rate_rad_s) << what;
    EXPECT_NEAR(r.H, 0.0, tol * l.peak_momentum_Nms) << what;
    EXPECT_LT(r.worst_angle_gap, tol * std::abs(c.angle)) << what;
    EXPECT_LT(r.worst_rate_gap, tol * p.coast_rate_rad_s) << what;
    // the closed forms
    EXPECT_NEAR(r.peak_torque, l.peak_torque_Nm, 1e-12 * l.peak_torque_Nm) << what;  // the torque itself is sampled
    EXPECT_NEAR(r.peak_H, l.peak_momentum_Nms, tol * l.peak_momentum_Nms) << what;
    EXPECT_NEAR(r.peak_wheel_energy, l.wheel->wheel_energy_J, 2 * tol * l.wheel->wheel_energy_J) << what;
    EXPECT_NEAR(r.peak_wheel_power, l.wheel->peak_power_W, 2 * tol * l.wheel->peak_power_W) << what;
    EXPECT_NEAR(r.peak_motor_power, l.wheel->peak_motor_power_W, 2 * tol * l.wheel->peak_motor_power_W) << what;
    EXPECT_NEAR(r.peak_work, l.wheel->spin_up_work_J, 2 * tol * l.wheel->spin_up_work_J) << what;
    // slew_wheel_power_W at the end of spin-up is the book's N
    const SlewState s = slew_state(p, I, p.accel_time_s * (1.0 - 1e-12));
    EXPECT_NEAR(slew_wheel_power_W(s, I, I_M), l.wheel->peak_power_W, 1e-9 * l.wheel->peak_power_W) << what;
    std::printf("[measured] %-20s phi %5.2f: dH %.1e, dT_m %.1e, dN %.1e, dP %.1e, dW %.1e (relative), angle %.1e rad\n",
                slew_kind_name(c.kind), c.angle, std::abs(r.peak_H / l.peak_momentum_Nms - 1),
                std::abs(r.peak_wheel_energy / l.wheel->wheel_energy_J - 1), std::abs(r.peak_wheel_power / l.wheel->peak_power_W - 1),
                std::abs(r.peak_motor_power / l.wheel->peak_motor_power_W - 1), std::abs(r.peak_work / l.wheel->spin_up_work_J - 1),
                std::abs(r.angle - c.angle));
  }
}

TEST(SlewClosedForms, BangBangHasNoCoastAndTheTrapezoidCoastsAtOmegaN) {
  const SlewPlan bb = plan_slew(SlewKind::BangBang, 1.0, 100.0);
  EXPECT_NEAR(slew_duration_s(bb.profile()), 100.0, 1e-9);
  EXPECT_NEAR(slew_state(bb, 1.0, 50.0).rate_rad_s, 2.0 / 100.0, 1e-12);  // omega_n = 2 phi/t_n (book §3.5)
  EXPECT_LT(slew_state(bb, 1.0, 50.0 + 1e-6).accel_rad_s2, 0.0);          // braking at once
  const SlewPlan tr = plan_slew(SlewKind::Trapezoid, 1.0, 100.0, 10.0);
  EXPECT_NEAR(slew_duration_s(tr.profile()), 100.0, 1e-9);
  const SlewState mid = slew_state(tr, 2.0, 50.0);
  EXPECT_NEAR(mid.rate_rad_s, 1.0 / 90.0, 1e-15);  // phi_n = omega_n (t_n - t1)
  EXPECT_EQ(mid.torque_Nm, 0.0);
  EXPECT_NEAR(mid.wheel_momentum_Nms, -2.0 / 90.0, 1e-15);  // (4.11)
  EXPECT_NEAR(slew_state(tr, 2.0, 100.0).angle_rad, 1.0, 1e-15);
}

TEST(SlewClosedForms, TheProfileIsRightContinuousAtItsCorners) {
  // A module sampled at a corner holds what it read until the next tick: at the start it must
  // read the spin-up's acceleration, at the start of braking the braking's (not the coast's zero).
  const SlewPlan tr = plan_slew(SlewKind::Trapezoid, 1.0, 64.0, 16.0);  // corners 0, 16, 48, 64 s exactly
  EXPECT_EQ(slew_state(tr, 1.0, 0.0).accel_rad_s2, tr.accel_rad_s2);
  EXPECT_EQ(slew_state(tr, 1.0, -1e-9).accel_rad_s2, 0.0);
  EXPECT_EQ(slew_state(tr, 1.0, 16.0).accel_rad_s2, 0.0);
  EXPECT_EQ(slew_state(tr, 1.0, 48.0).accel_rad_s2, -tr.accel_rad_s2);
  EXPECT_EQ(slew_state(tr, 1.0, 64.0).accel_rad_s2, 0.0);
  EXPECT_NEAR(slew_state(tr, 1.0, 48.0).rate_rad_s, tr.coast_rate_rad_s, 1e-15);
}

}  // namespace
}  // namespace kosmodyn::control
