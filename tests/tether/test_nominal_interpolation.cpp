// The nominal trajectory's interpolation (control/nominal_trajectory.hpp): natural cubic splines
// for l_dot, the tension and the rates, quintic Hermite for l, each run of samples between jumps
// fitted on its own. Checked against closed-form functions sampled at 0.5 s.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kosmodyn/control/nominal_trajectory.hpp"

using namespace kosmodyn;

namespace {

// Run 1 (t in [0, 20]): l = 5 + 2 t + sin(0.7 t); run 2 (t in [20, 30], after a jump at 20):
// l = 60 + 0.5 (t - 20), tension 3 + cos(t).
double l1(double t) { return 5.0 + 2.0 * t + std::sin(0.7 * t); }
double ld1(double t) { return 2.0 + 0.7 * std::cos(0.7 * t); }
double ldd1(double t) { return -0.49 * std::sin(0.7 * t); }
double T1(double t) { return std::exp(-0.1 * t); }

control::NominalTrajectory make_trajectory(double h) {
  std::vector<control::NominalTrajectorySample> s;
  for (int i = 0; i * h <= 20.0 + 1e-12; ++i) {
    const double t = i * h;
    control::NominalTrajectorySample x;
    x.t_s = t;
    x.l_m = l1(t);
    x.l_dot_mps = ld1(t);
    x.tension_N = T1(t);
    x.theta_dot_radps = 0.1 + 0.01 * std::sin(0.3 * t);
    x.theta_t_dot_radps = 0.1;
    s.push_back(x);
  }
  for (int i = 0; i * h <= 10.0 + 1e-12; ++i) {
    const double t = 20.0 + i * h;
    control::NominalTrajectorySample x;
    x.t_s = t;
    x.l_m = 60.0 + 0.5 * (t - 20.0);
    x.l_dot_mps = 0.5;
    x.tension_N = 3.0 + std::cos(t);
    x.reel_locked = true;
    s.push_back(x);
  }
  return control::NominalTrajectory(std::move(s));
}

}  // namespace

TEST(NominalInterpolation, FourthOrderBetweenSamples) {
  const double h = 0.5;
  const auto tr = make_trajectory(h);
  // Away from the run ends (natural end conditions cost accuracy there), the cubic spline's
  // error is (5/384) h^4 max|f''''| (de Boor, ch. IV): 0.7^5 * 5/384 * h^4 = 1.4e-4 for l_dot and
  // 1e-4 * 5/384 * h^4 for the tension. Linear interpolation would give h^2/8 |f''| = 2.7e-3.
  double worst_ld = 0, worst_T = 0, worst_l = 0;
  for (double t = 3.0; t < 17.0; t += 0.0371) {
    const auto p = tr.at(t);
    worst_ld = std::max(worst_ld, std::abs(p.l_dot_mps - ld1(t)));
    worst_T = std::max(worst_T, std::abs(p.tension_N - T1(t)));
    worst_l = std::max(worst_l, std::abs(p.l_m - l1(t)));
  }
  EXPECT_LT(worst_ld, 1.4e-4);
  EXPECT_LT(worst_T, 1e-6);
  // l: quintic Hermite with exact l and l_dot and the spline's l_ddot at the samples.
  EXPECT_LT(worst_l, 1e-5);
  // Halving h cuts the l_dot error by ~16 (fourth order).
  const auto fine = make_trajectory(h / 2);
  double worst_fine = 0;
  for (double t = 3.0; t < 17.0; t += 0.0371) worst_fine = std::max(worst_fine, std::abs(fine.at(t).l_dot_mps - ld1(t)));
  EXPECT_GT(worst_ld / worst_fine, 12.0);
  EXPECT_LT(worst_ld / worst_fine, 20.0);
}

TEST(NominalInterpolation, SmoothAcrossSamples) {
  const auto tr = make_trajectory(0.5);
  // At a sample inside a run, the one-sided slopes and second differences of l_dot agree
  // (C^2); linear interpolation would show a slope jump of h |l_dot''| = 0.17 m/s^2 here and
  // zero curvature on both sides instead of l_dot'' = -0.34.
  const double d = 1e-3;
  for (double tn : {7.0, 11.5}) {
    auto f = [&](double t) { return tr.at(t).l_dot_mps; };
    const double slope_left = (f(tn) - f(tn - d)) / d, slope_right = (f(tn + d) - f(tn)) / d;
    EXPECT_NEAR(slope_left, slope_right, 3e-3) << tn;
    const double curv_left = (f(tn) - 2 * f(tn - d) + f(tn - 2 * d)) / (d * d);
    const double curv_right = (f(tn + 2 * d) - 2 * f(tn + d) + f(tn)) / (d * d);
    EXPECT_NEAR(curv_left, curv_right, 1e-2) << tn;
    const double exact = -0.7 * 0.7 * 0.7 * std::cos(0.7 * tn);
    EXPECT_NEAR(curv_right, exact, 2e-2) << tn;
    // l's derivative is the interpolated l_dot (to the interpolation error).
    const double dl = (tr.at(tn + d).l_m - tr.at(tn - d).l_m) / (2 * d);
    EXPECT_NEAR(dl, ld1(tn), 1e-4) << tn;
    EXPECT_NEAR((tr.at(tn + d).l_m - 2 * tr.at(tn).l_m + tr.at(tn - d).l_m) / (d * d), ldd1(tn), 2e-3) << tn;
  }
}

TEST(NominalInterpolation, EachRunFittedAloneAndRightContinuous) {
  const auto tr = make_trajectory(0.5);
  // At the jump the trajectory takes the second run's values; just before, the first run's.
  const auto at = tr.at(20.0);
  EXPECT_DOUBLE_EQ(at.l_m, 60.0);
  EXPECT_DOUBLE_EQ(at.l_dot_mps, 0.5);
  EXPECT_TRUE(at.reel_locked);
  EXPECT_NEAR(tr.at(20.0 - 1e-9).l_m, l1(20.0), 1e-7);
  // The second run's constant l_dot stays exactly constant: nothing of the first run's
  // curvature leaks across the jump.
  for (double t : {20.1, 20.26, 25.0, 29.9}) {
    EXPECT_NEAR(tr.at(t).l_dot_mps, 0.5, 1e-15) << t;
    EXPECT_NEAR(tr.at(t).l_m, 60.0 + 0.5 * (t - 20.0), 1e-12) << t;
  }
}

TEST(NominalInterpolation, SearchHintGivesTheSameValues) {
  // The segment hint only starts the search elsewhere: the same values for forward steps,
  // backward jumps, repeated times and the jump at 20 s.
  const auto tr = make_trajectory(0.5);
  std::size_t hint = 0;
  for (double t : {0.1, 0.2, 0.7, 0.71, 5.3, 2.0, 19.99, 20.0, 20.0, 20.01, 25.0, 3.0, 30.0, 35.0, -1.0, 0.0}) {
    const auto a = tr.at(t), b = tr.at(t, &hint);
    EXPECT_EQ(a.l_m, b.l_m) << t;
    EXPECT_EQ(a.l_dot_mps, b.l_dot_mps) << t;
    EXPECT_EQ(a.tension_N, b.tension_N) << t;
    EXPECT_EQ(a.reel_locked, b.reel_locked) << t;
  }
}
