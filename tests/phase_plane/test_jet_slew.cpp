// control/jet_slew: Example 3.2 (digest V2), the V3 slew cases, the plans' kinematics (checked by
// integrating the planned torque sequence, exact for piecewise-constant torque), and the F8
// switching-curve law against a sampled closed loop written here.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "kosmodyn/control/jet_slew.hpp"

namespace {

using namespace kosmodyn::control;
constexpr double kPi = 3.14159265358979323846;

TEST(JetSlew, Example32FuelForOneSlew) {
  // J = 1e5 kg m^2, omega_n = 1 deg/s, L = 1 m, I = 100 s, g = 9.8 (book §3.5, digest V2)
  const double Um = fuel_coefficient_kgs(1e5, exhaust_velocity_from_isp(100.0, kBookGravity_m_s2), 1.0);
  EXPECT_NEAR(Um, 102.0, 0.05);                                // book "~ 102 kg s"
  EXPECT_NEAR(jet_slew_fuel_kg(Um, 1.0 / 57.3), 3.56, 0.005);  // the book's arithmetic: 2 * 102 / 57.3
  EXPECT_NEAR(jet_slew_fuel_kg(Um, kPi / 180.0), 3.562, 0.0005);  // exact omega_n (digest V2)
  EXPECT_NEAR(jet_slew_fuel_kg(Um, kPi / 180.0), 2.0 * 1e5 / 980.0 * kPi / 180.0, 1e-12);
  // the same through a plan: a 90 deg slew coasting at 1 deg/s with a 100 N m pair
  const JetAxis axis{1e5, 100.0, Um};
  const JetSlewPlan p = jet_slew_for_coast_rate(axis, 90.0 * kPi / 180.0, kPi / 180.0);
  EXPECT_NEAR(p.fuel_kg, 2.0 * Um * kPi / 180.0, 1e-12);
  // momentum check of the spin-up (book §3.5): J omega_n = L m_p w, m_p = half the slew's fuel
  EXPECT_NEAR(1e5 * kPi / 180.0, 1.0 * (0.5 * p.fuel_kg) * 980.0, 1e-9);
}

TEST(JetSlew, TrapezoidAndBangBangV3) {
  // J = 2000, M = 4 N m (eps = 2e-3), U_m = 50, phi_n = 0.8 rad
  const JetAxis axis{2000.0, 4.0, 50.0};
  const double phi = 0.8, eps = 2e-3;
  // t_min = 2 sqrt(J phi/M) = 2 sqrt(400) = 40 s; omega peak = eps t_min/2 = 0.04 rad/s
  const JetSlewPlan bb = jet_slew_time_optimal(axis, phi);
  EXPECT_NEAR(bb.duration_s, 40.0, 1e-12);
  EXPECT_NEAR(jet_slew_min_time_s(2000.0, 4.0, phi), 40.0, 1e-12);
  EXPECT_NEAR(bb.accel_time_s, 20.0, 1e-12);
  EXPECT_NEAR(bb.coast_rate_rad_s, 0.04, 1e-15);
  EXPECT_TRUE(bb.time_optimal);
  // m = 4 U_m phi_n/t_n = 2 m_min = 4 kg
  EXPECT_NEAR(bb.fuel_kg, 4.0 * 50.0 * phi / 40.0, 1e-12);
  EXPECT_NEAR(bb.fuel_kg, 2.0 * bb.min_fuel_kg, 1e-12);
  // phi_n = 1/2 omega_n t_n (the triangle)
  EXPECT_NEAR(0.5 * bb.coast_rate_rad_s * bb.duration_s, phi, 1e-12);
  // t_n = 100 s: (J/M) w^2 - t_n w + phi = 0 -> 500 w^2 - 100 w + 0.8 = 0, w = (100 - sqrt(8400))/1000
  const JetSlewPlan tr = jet_slew_for_duration(axis, phi, 100.0);
  const double w = (100.0 - std::sqrt(8400.0)) / 1000.0;
  EXPECT_NEAR(tr.coast_rate_rad_s, w, 1e-15);
  EXPECT_NEAR(tr.accel_time_s, w / eps, 1e-10);
  EXPECT_NEAR(tr.duration_s, 100.0, 1e-10);
  EXPECT_NEAR(tr.fuel_kg, 2.0 * 50.0 * w, 1e-12);  // 2 U_m omega_n
  EXPECT_NEAR(tr.fuel_kg, jet_slew_fuel_for_duration_kg(50.0, phi, 100.0, tr.accel_time_s), 1e-12);  // 2 U_m phi/(t_n(1 - t1/t_n))
  EXPECT_NEAR(tr.min_fuel_kg, 2.0 * 50.0 * phi / 100.0, 1e-12);
  EXPECT_GT(tr.fuel_kg, tr.min_fuel_kg);
  EXPECT_NEAR(phi, tr.coast_rate_rad_s * (tr.duration_s - tr.accel_time_s), 1e-12);  // phi_n = omega_n (t_n - t1)
  // the same slew planned from its coast rate
  const JetSlewPlan back = jet_slew_for_coast_rate(axis, phi, w);
  EXPECT_NEAR(back.duration_s, 100.0, 1e-9);
  EXPECT_NEAR(back.switch_times_s[2], 100.0 - back.accel_time_s, 1e-9);
  // long slews: the fuel tends to 2 U_m phi/t_n
  const JetSlewPlan lng = jet_slew_for_duration(axis, phi, 1e5);
  EXPECT_NEAR(lng.fuel_kg / lng.min_fuel_kg, 1.0, 1e-3);
  // a negative slew mirrors
  const JetSlewPlan neg = jet_slew_for_duration(axis, -phi, 100.0);
  EXPECT_EQ(neg.torque_sign, -1);
  EXPECT_NEAR(neg.fuel_kg, tr.fuel_kg, 1e-15);
}

TEST(JetSlew, PlannedTorqueSequenceIntegratesToTheTarget) {
  // integrate J phi'' = sign M exactly between the plan's switching times: rest at phi_n at t_n
  const JetAxis axis{800.0, 2.0, 10.0};
  for (const JetSlewPlan& p : {jet_slew_for_duration(axis, 1.3, 90.0), jet_slew_time_optimal(axis, -0.4),
                               jet_slew_for_coast_rate(axis, 0.2, 0.01)}) {
    const double eps = axis.torque_Nm / axis.inertia_kgm2;
    const auto& s = p.switch_times_s;
    double phi = 0.0, w = 0.0;
    auto seg = [&](double a, double dt) {
      phi += w * dt + 0.5 * a * dt * dt;
      w += a * dt;
    };
    seg(p.torque_sign * eps, s[1] - s[0]);
    seg(0.0, s[2] - s[1]);
    seg(-p.torque_sign * eps, s[3] - s[2]);
    EXPECT_NEAR(phi, p.angle_rad, 1e-12);
    EXPECT_NEAR(w, 0.0, 1e-15);
    // fuel: two burns of t1 at m_c = M/(L w) per ... = U_m eps: 2 U_m eps t1
    EXPECT_NEAR(p.fuel_kg, 2.0 * axis.fuel_coefficient_kgs * eps * (s[1] - s[0]), 1e-12);
    // the sampled plan agrees with the integration at mid-coast and at the end
    const JetSlewSample end = jet_slew_sample(p, p.duration_s);
    EXPECT_DOUBLE_EQ(end.angle_rad, p.angle_rad);
    const JetSlewSample mid = jet_slew_sample(p, 0.5 * p.duration_s);
    EXPECT_NEAR(mid.angle_rad, 0.5 * p.angle_rad, 1e-12);  // the profile is point-symmetric
  }
}

TEST(JetSlew, ArgumentsRefused) {
  const JetAxis axis{2000.0, 4.0, 50.0};
  EXPECT_THROW(jet_slew_for_duration(axis, 0.8, 39.9), std::invalid_argument);  // < t_min = 40 s
  EXPECT_THROW(jet_slew_for_coast_rate(axis, 0.8, 0.0401), std::invalid_argument);  // > sqrt(M phi/J) = 0.04
  EXPECT_THROW(jet_slew_time_optimal(axis, 0.0), std::invalid_argument);
  EXPECT_THROW(jet_slew_time_optimal({0.0, 4.0, 50.0}, 0.8), std::invalid_argument);
  EXPECT_THROW(jet_slew_fuel_for_duration_kg(50.0, 0.8, 100.0, 60.0), std::invalid_argument);  // t1 > t_n/2
  EXPECT_THROW(switching_curve_value({0.0, 0.0, 0.0, 0.0}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(switching_curve_torque_sign({1e-3, 0.0, -1.0, 0.0}, 0.0, 0.0), std::invalid_argument);
}

TEST(SwitchingCurveLaw, TimeToTargetAgainstASampledLoop) {
  // F8: (phi - phi_n) = -phi'|phi'|/(2 eps). A loop sampled at dt with exact kinematics between samples;
  // the crossing of the curve is late by < dt, which leaves the braking arc beyond the curve by
  // |s| < 2 |phi'| dt (s' = 2 phi' under the accelerating torque) = 1e-5 rad here; the angle dead
  // band is 2e-5 rad so that this arc ends inside it. The dead band is entered up to
  // rate_deadband/eps = 0.02 s before the continuous law's arrival: tolerance 0.02 s + 5 dt.
  const double eps = 2e-3, target = 0.5, dt = 1e-4;
  const SwitchingCurveLaw law{eps, target, 2e-5, 4e-5};
  const double tol_t = law.rate_deadband_rad_s / eps + 5.0 * dt;
  struct Start {
    double phi, w;
  };
  for (const Start s0 : {Start{0.0, 0.0}, Start{0.0, 0.03}, Start{0.0, -0.02}, Start{0.9, 0.01}, Start{0.9, -0.05}, Start{0.5, 0.02},
                         Start{0.45, 0.0}}) {
    SCOPED_TRACE(testing::Message() << "start " << s0.phi << ", " << s0.w);
    const double T = switching_curve_time_to_target_s(law, s0.phi, s0.w);
    const double ts = switching_curve_switch_time_s(law, s0.phi, s0.w);
    EXPECT_LE(ts, T);
    double phi = s0.phi, w = s0.w, t = 0.0, t_in = -1.0;
    int first = switching_curve_torque_sign(law, phi, w), changes = 0, last = first;
    double t_first_change = -1.0;
    while (t < T + 100.0) {
      const int u = switching_curve_torque_sign(law, phi, w);
      if (u != last && t_first_change < 0.0) t_first_change = t;
      if (u != last) ++changes;
      last = u;
      if (u == 0 && t_in < 0.0) t_in = t;
      const double a = u * eps;
      phi += w * dt + 0.5 * a * dt * dt;
      w += a * dt;
      t += dt;
    }
    ASSERT_GE(t_in, 0.0) << "never reached the dead band";
    EXPECT_NEAR(t_in, T, tol_t);
    EXPECT_NEAR(t_first_change, ts, 5.0 * dt);
    // the dead band holds it: at rest near the target after arrival (no chatter there)
    EXPECT_NEAR(phi, target, law.angle_deadband_rad + law.rate_deadband_rad_s * 100.0);
    EXPECT_EQ(switching_curve_torque_sign(law, target, 0.0), 0);
    (void)first;
    (void)changes;
  }
  // from rest the law is the bang-bang slew: t = t_min = 2 sqrt(phi/eps)
  EXPECT_NEAR(switching_curve_time_to_target_s({eps, 0.8, 0, 0}, 0.0, 0.0), 2.0 * std::sqrt(0.8 / eps), 1e-12);
  EXPECT_NEAR(switching_curve_switch_time_s({eps, 0.8, 0, 0}, 0.0, 0.0), std::sqrt(0.8 / eps), 1e-12);
  // on the curve: brake only, |phi'|/eps
  const double w = 0.02, x = -w * w / (2 * eps);  // below the target, moving toward it
  EXPECT_NEAR(switching_curve_value(law, target + x, w), 0.0, 1e-15);
  EXPECT_EQ(switching_curve_torque_sign(law, target + x, w), -1);
  // (on the curve s is zero only to rounding, and T ~ sqrt of it: 1e-6 s)
  EXPECT_NEAR(switching_curve_time_to_target_s(law, target + x, w), w / eps, 1e-6);
  // s > 0 brakes (-1), s < 0 drives (+1)
  EXPECT_EQ(switching_curve_torque_sign(law, 0.9, 0.0), -1);
  EXPECT_EQ(switching_curve_torque_sign(law, 0.1, 0.0), +1);
}

}  // namespace
