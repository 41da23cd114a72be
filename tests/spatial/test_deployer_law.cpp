// The deployer brake law (paper eq. (16)) and the nominal-program interface.
#include <gtest/gtest.h>

#include <cmath>

#include "kosmodyn/control/deployer_law.hpp"

using namespace kosmodyn;

TEST(DeployerLaw, LiteralAndFeedForwardForms) {
  control::DeployerLawParams law;  // K_l = 0.2 N/m, K_v = 7.8 N s/m, paper Table 2
  const control::NominalSample nom{500.0, 2.0, 1.5};
  law.form = control::BrakeLawForm::Literal;
  // U = K_l (L - l) + K_v (L' - l') = 0.2 * 3 + 7.8 * 0.1
  EXPECT_NEAR(control::deployer_brake_force(law, 503.0, 2.1, nom), 0.6 + 0.78, 1e-14);
  law.form = control::BrakeLawForm::NominalTensionFeedForward;
  EXPECT_NEAR(control::deployer_brake_force(law, 503.0, 2.1, nom), 1.5 + 0.6 + 0.78, 1e-14);
  // Brake only: never a pull.
  law.form = control::BrakeLawForm::Literal;
  EXPECT_EQ(control::deployer_brake_force(law, 490.0, 1.0, nom), 0.0);
  law.min_brake_N = 0.2;  // F_min, paper Table 1
  EXPECT_EQ(control::deployer_brake_force(law, 490.0, 1.0, nom), 0.2);
  EXPECT_THROW(control::brake_law_form_from_string("pid"), std::invalid_argument);
  EXPECT_EQ(control::brake_law_form_from_string("literal"), control::BrakeLawForm::Literal);
}

TEST(NominalProgram, AlignedClosedFormMatchesTheDigest) {
  // digest §11: with theta == theta_t, l(600) = 992.50 m and l'(600) = 0.0758 m/s for l0 = 0,
  // and the arc-2 asymptote l0 + (F0 cos(phi) t1 + m V_r)/k_v = l0 + 1000 m.
  control::AlignedProgramParams p;  // Table 1 defaults
  p.l0_m = 1e-9;
  const auto prog = control::aligned_nominal_program(p);
  const auto s600 = prog.at(600.0);
  EXPECT_NEAR(s600.l_m, 992.50, 0.005);
  EXPECT_NEAR(s600.l_dot_mps, 0.0758, 0.00005);
  // Independent: the arc-2 asymptote minus the remaining decay l'(t2) m/k_v.
  EXPECT_NEAR(s600.l_m + s600.l_dot_mps * 20.0 / 0.202, 1000.0, 1e-6);
  // Arc-3 spin-up rate 3 F0 sin(phi) (l+r) / (J + 3 m (l+r)^2) (digest §11: 8.64e-5 1/s^2 at
  // l = 1000 m; at the held length l(t2) = 992.50 m it is 8.708e-5).
  const double w1 = prog.spin_rate(1000.0), w2 = prog.spin_rate(1100.0);
  const double lr = 992.50 + 2.0;
  EXPECT_NEAR((w2 - w1) / 100.0, 3 * 2 * std::sin(M_PI / 3) * lr / (320 + 60 * lr * lr), 1e-8);
  EXPECT_NEAR((w2 - w1) / 100.0, 8.708e-5, 0.001e-5);
  // t_end: the paper's tau_3 = 170 (t = 1700 s, Table 1) is close (digest §9.10).
  EXPECT_NEAR(prog.schedule().t_end_s, 1700.0, 30.0);
  EXPECT_NEAR(prog.spin_rate(prog.schedule().t_end_s + 10.0), 0.1, 1e-12);
  // Initial tension: F_in + k_v V_r = m (l0 + r) w0^2 + k_v V_r (eq. (10)).
  EXPECT_NEAR(prog.at(0.0).tension_N, 20.0 * 2.0 * 0.01 + 0.202 * 0.1, 1e-9);
}

TEST(NominalProgram, InterpolationIsConsistent) {
  control::AlignedProgramParams p;
  const auto prog = control::aligned_nominal_program(p);
  // Between nodes the Hermite length has the tabulated rate as its derivative (to O(dt^2)).
  for (double t : {10.3, 150.7, 333.3, 555.5}) {
    const double h = 1e-4;
    const double ld = (prog.at(t + h).l_m - prog.at(t - h).l_m) / (2 * h);
    EXPECT_NEAR(ld, prog.at(t).l_dot_mps, 2e-4) << t;
  }
  EXPECT_THROW(control::NominalProgram(0.0, 0.0, {1, 2}, {1, 2}, {1, 2}, {1, 2}, {}, "x"), std::invalid_argument);
  EXPECT_THROW(control::NominalProgram(0.0, 1.0, {1, 2}, {1}, {1, 2}, {1, 2}, {}, "x"), std::invalid_argument);
}
