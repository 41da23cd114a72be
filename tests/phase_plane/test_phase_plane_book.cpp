// control/phase_plane against the book's worked examples and symbolic cases (book ch. 3; digest
// reference/book_ch3_4.md V1, V3, §1.2-§1.5, §7 items 3, 5, 28; book_ch1 [E9.3], [E10.1]-[E10.3]).
// Closed forms are worked by hand in the comments; tolerances: 1e-12 relative where the expected
// value is the same arithmetic done by hand, and the printed digits' half-unit where the expected
// value is a number the book or the digest prints.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>

#include "kosmodyn/control/phase_plane.hpp"

namespace {

using namespace kosmodyn::control;

// Example 3.1 (V1): J = 1e5 kg m^2, I = 100 s, L = 1 m, dphi' = 1e-4 rad/s, phi0 = 1e-3 rad, g = 9.8
constexpr double kJ = 1e5, kIsp = 100.0, kL = 1.0, kDw = 1e-4, kPhi0 = 1e-3;

double Um_exact() { return fuel_coefficient_kgs(kJ, exhaust_velocity_from_isp(kIsp, kBookGravity_m_s2), kL); }

TEST(PhasePlaneFuel, SpecificImpulseBothWaysAndTheGravityConstants) {
  // book_ch1 T6: q = w/g in s; q = w in m/s (the alternative definition)
  EXPECT_EQ(kBookGravity_m_s2, 9.8);
  EXPECT_EQ(kStandardGravity_m_s2, 9.80665);
  EXPECT_DOUBLE_EQ(exhaust_velocity_from_isp(100.0, kBookGravity_m_s2), 980.0);
  EXPECT_DOUBLE_EQ(exhaust_velocity_from_isp(220.0, kStandardGravity_m_s2), 2157.463);
  EXPECT_DOUBLE_EQ(isp_from_exhaust_velocity(2157.463, kStandardGravity_m_s2), 220.0);
  // m_c = P/(g q): 10 N at 100 s, g = 9.8 -> 10/980 kg/s
  EXPECT_NEAR(mass_flow_kg_s(10.0, 980.0), 10.0 / 980.0, 1e-18);
  // the same thruster rated in the other g differs by 9.80665/9.8 - 1 = 6.8e-4
  EXPECT_NEAR(mass_flow_kg_s(10.0, exhaust_velocity_from_isp(100.0, kBookGravity_m_s2)) /
                  mass_flow_kg_s(10.0, exhaust_velocity_from_isp(100.0, kStandardGravity_m_s2)),
              9.80665 / 9.8, 1e-15);
}

TEST(PhasePlaneFuel, Example31BookRounding) {
  // book: U_m "~ 100 kg s"; with U_m = 100: m_max = 0.25 * 100 * 1e-8 / 1e-3 = 0.25e-3 kg/s,
  // 0.9 kg/h, 21.6 kg/day (digest V1, §7 item 28)
  const double m = max_mean_fuel_rate_kg_s(kPhi0, kDw, 100.0);
  EXPECT_NEAR(m, 0.25e-3, 1e-18);
  EXPECT_NEAR(m * 3600.0, 0.9, 1e-14);
  EXPECT_NEAR(m * 86400.0, 21.6, 1e-12);
  EXPECT_NEAR(Um_exact(), 100.0, 2.1);  // the book's "~ 100": 2 % rounding
}

TEST(PhasePlaneFuel, Example31Exact) {
  const double Um = Um_exact();
  EXPECT_NEAR(Um, 1e5 / 980.0, 1e-10);  // 102.0408 kg s: U_m = J/(g q L), not the OCR's J/(gL)
  EXPECT_NEAR(Um, 102.04, 0.005);
  const double m = max_mean_fuel_rate_kg_s(kPhi0, kDw, Um);
  EXPECT_NEAR(m, 2.551e-4, 0.0005e-4);     // digest V1, printed to 4 digits
  EXPECT_NEAR(m * 3600.0, 0.918, 0.0005);  // kg/h
  EXPECT_NEAR(m * 86400.0, 22.04, 0.005);  // kg/day
  EXPECT_NEAR(m * 86400.0 * 365.0 / 1000.0, 8.04, 0.005);  // t/yr
  const TwoSidedCycle c = symmetric_two_sided_cycle(kPhi0, kDw, Um);
  EXPECT_NEAR(c.period_s, 80.0, 1e-12);  // T = 8 phi0/dphi'
  EXPECT_NEAR(c.max_mean_fuel_rate_kg_s, m, 1e-18);
  EXPECT_NEAR(c.mean_fuel_rate_kg_s, m, 1e-18);  // the symmetric cycle is the maximum (3.8)
  EXPECT_NEAR(fuel_for_rate_change_kg(Um, kDw), 0.0102, 0.00005);  // Delta m = U_m dphi'
  // impulse bit J dphi' = P L dt = 10 N m s: e.g. P = 10 N, L = 1 m, dt = 1 s
  EXPECT_NEAR(kJ * kDw, 10.0, 1e-12);
  EXPECT_NEAR(angular_impulse_bit_Nms(10.0, kL, 1.0), kJ * pulse_rate_step_rad_s(10.0, kL, 1.0, kJ), 1e-12);
  EXPECT_NEAR(impulse_bit_Ns(10.0, 1.0), 10.0, 0.0);
  EXPECT_NEAR(one_sided_onset_torque_Nm(kJ, kDw, kPhi0), 0.25, 1e-15);  // 1/4 J dphi'^2 / phi0
}

TEST(PhasePlaneFuel, ConservationJdwEqualsLdmW) {
  // book_ch1 [E9.3] (D2): J dphi' = L dm w, with dm = m_c dt from the mass flow, for several thrusters
  for (double P : {0.5, 10.0, 400.0})
    for (double w : {980.0, 2200.0, 29000.0})
      for (double dt : {0.01, 0.2, 3.0}) {
        const double J = 2500.0, L = 1.7;
        const double dw = pulse_rate_step_rad_s(P, L, dt, J);
        const double dm = mass_flow_kg_s(P, w) * dt;
        EXPECT_NEAR(J * dw, L * dm * w, 1e-14 * J * dw);
        EXPECT_NEAR(fuel_for_rate_change_kg(fuel_coefficient_kgs(J, w, L), dw), dm, 1e-14 * dm);
      }
}

TEST(PhasePlaneGeometry, ArcsAndCoastLines) {
  // 1/2 y^2 = eps x + C through (0.2, 0.3) at eps = -0.5: C = 0.045 + 0.1 = 0.145, vertex x = 0.29
  const ParabolicArc arc = arc_through(-0.5, 0.2, 0.3);
  EXPECT_NEAR(arc.C_rad2_s2, 0.145, 1e-15);
  EXPECT_NEAR(arc_vertex_rad(arc), 0.29, 1e-15);
  EXPECT_NEAR(arc_rate_at(arc, 0.2, +1), 0.3, 1e-15);
  EXPECT_NEAR(arc_rate_at(arc, 0.29, -1), 0.0, 1e-7);
  EXPECT_NEAR(arc_rate_at(arc, 0.0, -1), -std::sqrt(0.29), 1e-15);
  EXPECT_THROW(arc_rate_at(arc, 0.3, +1), std::invalid_argument);  // beyond the vertex
  // from rate 0.3 to -0.3: 1.2 s, and it is back at x = 0.2 then (the arc is symmetric about the axis)
  EXPECT_NEAR(arc_time_between_rates_s(-0.5, 0.3, -0.3), 1.2, 1e-15);
  EXPECT_NEAR(arc_time_to_angle_s(-0.5, 0.2, 0.3, 0.29), 0.6, 1e-7);  // the vertex: a double root
  EXPECT_NEAR(arc_time_to_angle_s(-0.5, 0.2, 0.3, 0.0), (0.3 + std::sqrt(0.09 + 0.2)) / 0.5, 1e-14);
  EXPECT_THROW(arc_time_to_angle_s(-0.5, 0.2, 0.3, 0.4), std::invalid_argument);
  EXPECT_NEAR(arc_time_to_angle_s(0.0, 0.0, -2e-4, -1e-3), 5.0, 1e-12);  // a coast
  EXPECT_NEAR(coast_time_s(-5e-5, 1e-3, -1e-3), 40.0, 1e-12);           // T1 of Example 3.1's symmetric cycle
  EXPECT_THROW(coast_time_s(5e-5, 1e-3, -1e-3), std::invalid_argument);
}

TEST(PhasePlaneGeometry, TheFourSwitchingLines) {
  // (3.4): k1 = 2, k2 = 6 (tau = 3 s), sigma2 = 0.004, sigma1 = 0.003: phi2 = 2e-3, phi1 = 1.5e-3
  const RelayGains g{2.0, 6.0, 0.004, 0.003};
  EXPECT_DOUBLE_EQ(relay_tau_s(g), 3.0);
  const SwitchingLines L = switching_lines(g);
  EXPECT_DOUBLE_EQ(L.right_on.phi_axis_rad, 2e-3);
  EXPECT_DOUBLE_EQ(L.left_on.phi_axis_rad, -2e-3);
  EXPECT_DOUBLE_EQ(L.right_off.phi_axis_rad, 1.5e-3);
  EXPECT_DOUBLE_EQ(L.left_off.phi_axis_rad, -1.5e-3);
  EXPECT_TRUE(L.right_on.switch_on && !L.right_off.switch_on);
  for (const SwitchingLine* l : {&L.right_on, &L.left_on, &L.right_off, &L.left_off}) {
    EXPECT_DOUBLE_EQ(line_slope(*l), -1.0 / 3.0);
    // a point of the line satisfies k1 phi + k2 phi' = side sigma_i
    const double phi = 7e-4, y = line_rate_at_phi(*l, phi);
    const double sig = l->side * (l->switch_on ? g.sigma_on : g.sigma_off);
    EXPECT_NEAR(g.k1 * phi + g.k2 * y, sig, 1e-18);
    EXPECT_NEAR(line_phi_at_rate(*l, y), phi, 1e-18);
  }
  // tau = 0: vertical lines phi = +-phi_i
  const SwitchingLines V = switching_lines({2.0, 0.0, 0.004, 0.004});
  EXPECT_TRUE(V.left_on.vertical());
  EXPECT_DOUBLE_EQ(line_phi_at_rate(V.left_on, 123.0), -2e-3);
  EXPECT_THROW(line_slope(V.left_on), std::invalid_argument);
  EXPECT_THROW(line_rate_at_phi(V.right_on, 0.0), std::invalid_argument);
}

TEST(PhasePlaneGeometry, DampingAndSlidingConditions) {
  // digest §1.3 item 5: a pulse damps when it switches on farther from its parabola's vertex than it
  // switches off. On the right line (M < 0) the vertex lies to the right: under -eps,
  // 1/2 y_off^2 - 1/2 y_on^2 = eps (phi_on - phi_off), so |phi'| falls when phi_off > phi_on.
  EXPECT_TRUE(pulse_damps(1.5e-3, 2e-3, -1));
  EXPECT_FALSE(pulse_damps(2e-3, 1.5e-3, -1));
  EXPECT_TRUE(pulse_damps(-1.5e-3, -2e-3, +1));
  EXPECT_FALSE(pulse_damps(1e-3, 1e-3, -1));  // a pulse symmetric about its vertex only reverses the rate
  // the tilt k2 > 0 does it without hysteresis: on the right line at +v, off on the same line at -v'
  const SwitchingLines L = switching_lines({1.0, 2.0, 1e-3, 1e-3});
  EXPECT_TRUE(pulse_damps(line_phi_at_rate(L.right_on, 1e-4), line_phi_at_rate(L.right_off, -0.5e-4), -1));
  // item 6: |phi'| < eps tau; eps = 0.01, tau = 2: 0.02 rad/s
  EXPECT_TRUE(sliding(0.0199, 0.01, 2.0));
  EXPECT_FALSE(sliding(-0.0201, 0.01, 2.0));
  EXPECT_FALSE(sliding(1e-9, 0.01, 0.0));  // vertical lines: no sliding
}

TEST(TwoSidedCycle, SymbolicCasesV3) {
  // T = 2 phi0 dphi'/|phi'_1 phi'_2|, m_avg = U_m |phi'_1 phi'_2|/phi0, m_max at the symmetric cycle
  const double phi0 = 2e-3, dw = 3e-4, Um = 50.0;
  double best = 0.0;
  for (double f : {0.1, 0.25, 0.5, 0.75, 0.9}) {
    const double a = f * dw, b = dw - a;
    const TwoSidedCycle c = two_sided_cycle(phi0, dw, a, Um);
    EXPECT_NEAR(c.rate2_rad_s, b, 1e-18);
    EXPECT_NEAR(c.T1_s, 2 * phi0 / a, 1e-12 * c.T1_s);
    EXPECT_NEAR(c.T2_s, 2 * phi0 / b, 1e-12 * c.T2_s);
    EXPECT_NEAR(c.period_s, 2 * phi0 * dw / (a * b), 1e-12 * c.period_s);
    EXPECT_NEAR(c.fuel_per_cycle_kg, 2 * Um * dw, 1e-15);
    EXPECT_NEAR(c.mean_fuel_rate_kg_s, Um * a * b / phi0, 1e-12 * c.mean_fuel_rate_kg_s);
    EXPECT_NEAR(c.mean_fuel_rate_kg_s, c.fuel_per_cycle_kg / c.period_s, 1e-12 * c.mean_fuel_rate_kg_s);
    EXPECT_LE(c.mean_fuel_rate_kg_s, c.max_mean_fuel_rate_kg_s * (1 + 1e-15));
    best = std::max(best, c.mean_fuel_rate_kg_s);
  }
  EXPECT_NEAR(best, 0.25 * Um * dw * dw / phi0, 1e-12 * best);  // (3.8), reached at f = 0.5
}

TEST(OneSidedCycle, SymbolicCasesV3AndTheCorrectedSign) {
  const double J = 1e5, M = 10.0, dw = 1e-4, phi0 = 1e-3, Um = 100.0, MB = 0.5;
  const OneSidedCycle c = one_sided_cycle(J, M, MB, dw, phi0, 0.3e-4, Um);
  ASSERT_TRUE(c.exists) << c.why_not;
  const double eB = MB / J;  // 5e-6 rad/s^2
  EXPECT_NEAR(c.rate_B_rad_s, 0.7e-4, 1e-18);  // dphi' - phi'_A, not the book's phi'_A + dphi' (digest §7 item 5)
  EXPECT_NEAR(c.T1_s, 2 * 0.3e-4 / eB, 1e-11);  // 12 s
  EXPECT_NEAR(c.T2_s, 2 * 0.7e-4 / eB, 1e-11);  // 28 s
  EXPECT_NEAR(c.period_s, 2 * dw / eB, 1e-11);  // 40 s
  EXPECT_NEAR(c.mean_fuel_rate_kg_s, Um * eB, 1e-15);
  EXPECT_NEAR(c.duty, MB / M, 1e-15);
  EXPECT_NEAR(c.excursion_rad, 0.7e-4 * 0.7e-4 / (2 * eB), 1e-15);  // 4.9e-4 < 2 phi0
  EXPECT_LT(c.excursion_rad, 2 * phi0);
  EXPECT_EQ(c.line_side, +1);
  EXPECT_EQ(one_sided_cycle(J, M, -MB, dw, phi0, 0.3e-4, Um).line_side, -1);
}

TEST(OneSidedCycle, IndependentOfTheRateAtAAndOfPhi0) {
  const double J = 3000.0, M = 4.0, dw = 2e-4, Um = 80.0, MB = 0.37;
  const double T = 2 * dw * J / MB, m = Um * MB / J;
  for (double phi0 : {5e-4, 1e-3, 1e-2})
    for (double fA : {0.05, 0.3, 0.5, 0.95}) {
      const OneSidedCycle c = one_sided_cycle(J, M, MB, dw, phi0, fA * dw, Um);
      ASSERT_TRUE(c.exists) << c.why_not;
      EXPECT_NEAR(c.period_s, T, 1e-12 * T);
      EXPECT_NEAR(c.mean_fuel_rate_kg_s, m, 1e-12 * m);
      EXPECT_NEAR(c.T1_s + c.T2_s, T, 1e-12 * T);
      EXPECT_NEAR(c.duty, MB / M, 1e-15);
    }
}

TEST(OneSidedCycle, NoneBelowTheOnsetThreshold) {
  // threshold 1/4 J dw^2/phi0 = 0.25 N m for Example 3.1's numbers
  const OneSidedCycle below = one_sided_cycle(kJ, 10.0, 0.2499, kDw, kPhi0, 0.5 * kDw, 100.0);
  EXPECT_FALSE(below.exists);
  EXPECT_NEAR(below.onset_torque_Nm, 0.25, 1e-15);
  EXPECT_NE(below.why_not.find("onset threshold"), std::string::npos) << below.why_not;
  EXPECT_TRUE(one_sided_cycle(kJ, 10.0, 0.2501, kDw, kPhi0, 0.5 * kDw, 100.0).exists);
}

TEST(PhasePlaneArguments, OutOfRangeRefused) {
  EXPECT_THROW(exhaust_velocity_from_isp(0.0, 9.8), std::invalid_argument);
  EXPECT_THROW(exhaust_velocity_from_isp(100.0, -9.8), std::invalid_argument);
  EXPECT_THROW(isp_from_exhaust_velocity(NAN, 9.8), std::invalid_argument);
  EXPECT_THROW(mass_flow_kg_s(-1.0, 900.0), std::invalid_argument);
  EXPECT_THROW(fuel_coefficient_kgs(1e5, 980.0, 0.0), std::invalid_argument);
  EXPECT_THROW(fuel_coefficient_kgs(INFINITY, 980.0, 1.0), std::invalid_argument);
  EXPECT_THROW(pulse_rate_step_rad_s(10.0, 1.0, 0.0, 1e5), std::invalid_argument);
  EXPECT_THROW(arc_through(0.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(arc_rate_at(arc_through(1.0, 0.0, 1.0), 0.0, 0), std::invalid_argument);
  EXPECT_THROW(switching_lines({0.0, 1.0, 1.0, 1.0}), std::invalid_argument);    // k1
  EXPECT_THROW(switching_lines({1.0, -1.0, 1.0, 1.0}), std::invalid_argument);   // k2
  EXPECT_THROW(switching_lines({1.0, 1.0, 1.0, 1.5}), std::invalid_argument);    // sigma1 > sigma2
  EXPECT_THROW(switching_lines({1.0, 1.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(pulse_damps(0.0, 1.0, 0), std::invalid_argument);
  EXPECT_THROW(two_sided_cycle(1e-3, 1e-4, 1e-4, 100.0), std::invalid_argument);  // |phi'_1| = dphi'
  EXPECT_THROW(two_sided_cycle(1e-3, 1e-4, 0.0, 100.0), std::invalid_argument);
  EXPECT_THROW(two_sided_cycle(0.0, 1e-4, 5e-5, 100.0), std::invalid_argument);
  EXPECT_THROW(symmetric_two_sided_cycle(1e-3, -1e-4, 100.0), std::invalid_argument);
  EXPECT_THROW(one_sided_cycle(kJ, 10.0, 0.0, kDw, kPhi0, 5e-5, 100.0), std::invalid_argument);   // M_B = 0
  EXPECT_THROW(one_sided_cycle(kJ, 10.0, 20.0, kDw, kPhi0, 5e-5, 100.0), std::invalid_argument);  // M_B > M
  EXPECT_THROW(one_sided_cycle(kJ, 10.0, 1.0, kDw, kPhi0, 2e-4, 100.0), std::invalid_argument);   // phi'_A > dphi'
  const FinitePulseRelay r{{1.0, 2.0, 1e-3, 1e-3}, 0.01, 0.02, 0.0, std::nullopt};
  EXPECT_THROW(two_sided_cycle_finite_pulse(r, 2e-4, 1.0), std::invalid_argument);  // a = dphi'
  FinitePulseRelay bad = r;
  bad.delay_s = -1.0;
  EXPECT_THROW(symmetric_two_sided_cycle_finite_pulse(bad, 1.0), std::invalid_argument);
  bad = r;
  bad.min_on_s = 0.0;
  EXPECT_THROW(symmetric_two_sided_cycle_finite_pulse(bad, 1.0), std::invalid_argument);
  try {
    fuel_coefficient_kgs(1e5, 980.0, -2.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arm_m"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

TEST(PhasePlaneArguments, PulseTorqueTimeWithTwoDelays) {
  using namespace kosmodyn::control;
  // p = dt + h1 - h0 (book_ch1 [E10.5] tau0, tau1): 0.02 + 0.003 - 0.008 = 0.015 s
  FinitePulseRelay r{{1.0, 2.0, 1e-3, 1e-3}, 0.01, 0.02, 0.008, 0.003};
  EXPECT_NEAR(finite_pulse_torque_time_s(r), 0.015, 1e-17);
  r.closing_delay_s.reset();
  EXPECT_DOUBLE_EQ(finite_pulse_torque_time_s(r), 0.02);  // one delay on both edges
  r.closing_delay_s = 0.0;
  r.delay_s = 0.03;  // the torque would end before it starts
  EXPECT_THROW(finite_pulse_torque_time_s(r), std::invalid_argument);
  r.closing_delay_s = -0.001;
  EXPECT_THROW(finite_pulse_torque_time_s(r), std::invalid_argument);
}

}  // namespace
