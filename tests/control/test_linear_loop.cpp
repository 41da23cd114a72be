// Tests of control/linear_loop: the book's single-axis wheel loops (Vasiliev §4.4-§4.5, digest
// reference/book_ch3_4.md §2.4-§2.7, V4, V5). Every expected value names its source; tolerances
// are as tight as the independent expectation allows, with the reason beside them.
//
// Where the book's printed form is wrong (digest §7), the tests use the corrected form and say so:
//  * item 10: "xi < 1 overshoot, xi < sqrt2/2 oscillatory" is loose; every xi < 1 is underdamped
//    (StepResponse tests use the standard formulas for all regimes);
//  * item 11: the second Laplace equation of §4.5.3 is printed without phi(s);
//  * item 12: the determinant's s^3 coefficient is printed I_M (must be I I_M), and the normalised
//    equation's last term kI/T (must be k/(I T)) — TachoLoop.CorrectedDeterminant... shows both.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "kosmodyn/control/linear_loop.hpp"

namespace kc = kosmodyn::control;

namespace {

constexpr double kPi = std::numbers::pi;
const double kXiBook = std::sqrt(2.0) / 2.0;  // book §4.5.1: xi = sqrt2/2

double max_real_part(const std::array<std::complex<double>, 3>& roots) {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& r : roots) m = std::max(m, r.real());
  return m;
}

/// Classic RK4 of phi'' + 2 xi nu phi' + nu^2 phi = nu^2 from rest (book §4.5.1, M_B = 0,
/// phi_n = 1), independent of the closed forms under test. Returns (phi, phi') at t_end.
std::array<double, 2> rk4_second_order(double nu, double xi, double t_end, double h) {
  const auto f = [&](const std::array<double, 2>& x) {
    return std::array<double, 2>{x[1], nu * nu * (1.0 - x[0]) - 2.0 * xi * nu * x[1]};
  };
  std::array<double, 2> x{0.0, 0.0};
  const long n = std::lround(t_end / h);
  for (long i = 0; i < n; ++i) {
    const auto k1 = f(x);
    const auto k2 = f({x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1]});
    const auto k3 = f({x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1]});
    const auto k4 = f({x[0] + h * k3[0], x[1] + h * k3[1]});
    for (int j = 0; j < 2; ++j) x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
  }
  return x;
}

}  // namespace

// --- PD gains, book §4.5.1 / digest A2 --------------------------------------------------------

TEST(PdLoop, GainsFromSpecAndBack) {
  // I = 100 kg m^2, nu = 0.1 1/s (Fig. 4.17), xi = sqrt2/2, k_M = 0.5 N m per command unit.
  const double I = 100.0, k_M = 0.5, nu = 0.1;
  const kc::PdGains g = kc::pd_gains_from_spec(I, k_M, nu, kXiBook);
  EXPECT_NEAR(g.k1_per_rad, 2.0, 1e-15);                               // I nu^2 / k_M
  EXPECT_NEAR(g.k2_s_per_rad, 2.0 * kXiBook * 100.0 * 0.1 / 0.5, 1e-13);  // 2 xi I nu / k_M = 28.28
  // Book's alternative form xi = k2 nu / (2 k1) (book §4.5.1).
  EXPECT_NEAR(g.k2_s_per_rad * nu / (2.0 * g.k1_per_rad), kXiBook, 1e-15);
  const kc::PdLoopCharacteristics c = kc::pd_characteristics(I, k_M, g.k1_per_rad, g.k2_s_per_rad);
  EXPECT_NEAR(c.natural_frequency_rad_s, nu, 1e-16);
  EXPECT_NEAR(c.damping, kXiBook, 1e-15);
  EXPECT_NEAR(c.static_error_rad_per_Nm, 1.0 / (I * nu * nu), 1e-15);  // 1/(k1 k_M) = 1/(I nu^2)
}

TEST(PdLoop, StaticErrorsBookSection451AndExample41) {
  // phi_st = M_B/(k1 k_M) = M_B/(I nu^2) (book §4.5.1): I = 100, nu = 0.1 -> 1 rad per N m.
  const kc::PdGains g = kc::pd_gains_from_spec(100.0, 0.5, 0.1, kXiBook);
  EXPECT_NEAR(kc::pd_static_error_rad(1e-3, g.k1_per_rad, 0.5), 1e-3, 1e-18);
  EXPECT_NEAR(kc::pd_static_error_rad(-1e-3, g.k1_per_rad, 0.5), -1e-3, 1e-18);
  // Example 4.1 (book §4.5.2): dry friction M_T = 2e-3 N m gives M_T/(k1 k_M) = M_T/(I nu^2).
  EXPECT_NEAR(kc::pd_static_error_rad(2e-3, g.k1_per_rad, 0.5), 2e-3 / (100.0 * 0.01), 1e-18);
}

// --- V4: the book's transient time and overshoot at xi = sqrt2/2 --------------------------------

TEST(StepResponse, V4BookTransientTimeAndOvershoot) {
  const double nu = 0.1;  // Fig. 4.17
  const double t_n = kc::second_order_book_transient_time_s(nu, kXiBook);
  const double t_n_book = 3.0 * kPi / (2.0 * std::sqrt(2.0) * nu);  // book §4.5.1
  EXPECT_NEAR(t_n, t_n_book, 1e-9 * t_n_book);
  EXPECT_NEAR(t_n, 33.32, 0.005);  // digest V4, printed to 4 digits
  // t_n is where phi first reaches phi_n (the book's definition: cos l t + sin l t = 0).
  EXPECT_NEAR(kc::second_order_step(nu, kXiBook, t_n), 1.0, 1e-15);
  EXPECT_GT(t_n, kPi / nu);  // the book's approximation t_n ~ pi/nu = 31.42 s is 6 % short
  // Overshoot exp(-pi) = 4.32 % (digest §2.5 [derived]; the book: "at most 5 %").
  EXPECT_NEAR(kc::second_order_overshoot(kXiBook), std::exp(-kPi), 1e-16);
  EXPECT_NEAR(kc::second_order_overshoot(kXiBook), 0.0432, 5e-5);
  const double t_p = kc::second_order_peak_time_s(nu, kXiBook);
  EXPECT_NEAR(kc::second_order_step(nu, kXiBook, t_p), 1.0 + std::exp(-kPi), 1e-15);
  EXPECT_NEAR(kc::second_order_step_rate(nu, kXiBook, t_p), 0.0, 1e-18);
}

TEST(StepResponse, FivePercentSettlingAtBookDampingIsFirstEntryNotTn) {
  // With a 4.32 % peak inside the 5 % band, the last exit from the band is the first entry,
  // phi = 0.95, which happens BEFORE the book's t_n (first crossing of phi = 1). The book (and
  // digest §2.5) call t_n "the entry into the 5 % tube"; it is an upper bound of it.
  const double nu = 0.1;
  const double t_s = kc::second_order_settling_time_s(nu, kXiBook, 0.05);
  EXPECT_NEAR(kc::second_order_step(nu, kXiBook, t_s), 0.95, 1e-14);
  // Independent: x = lambda t solves sqrt2 sin(x + pi/4) e^{-x} = 0.05 on (0, 3 pi/4); Newton
  // from x = 2 (the function is monotone there).
  double x = 2.0;
  for (int i = 0; i < 50; ++i) {
    const double f = std::sqrt(2.0) * std::sin(x + kPi / 4) * std::exp(-x) - 0.05;
    const double df = std::sqrt(2.0) * (std::cos(x + kPi / 4) - std::sin(x + kPi / 4)) * std::exp(-x);
    x -= f / df;
  }
  const double t_s_independent = x / (kXiBook * nu);
  EXPECT_NEAR(t_s, t_s_independent, 1e-12 * t_s_independent);
  EXPECT_NEAR(t_s, 29.298, 5e-4);
  EXPECT_LT(t_s, kc::second_order_book_transient_time_s(nu, kXiBook));
  std::printf("[measured] xi = sqrt2/2, nu = 0.1: 5 %% settling %.9f s, book t_n %.9f s\n", t_s,
              kc::second_order_book_transient_time_s(nu, kXiBook));
}

TEST(StepResponse, SettlingTimeIsTheLastExitFromTheBand) {
  // Brute force on a fine grid (dt = 1e-3 s) for several dampings: the response is inside the
  // band on (t_s, 4 t_s] (later peaks only shrink) and outside just before t_s. The grid check
  // is independent of the bracketing argument used by the implementation.
  const double nu = 0.1;
  for (double xi : {0.05, 0.3, 0.5, 0.69, 0.6901, kXiBook, 0.9, 1.0, 1.3, 2.0}) {
    const double t_s = kc::second_order_settling_time_s(nu, xi, 0.05);
    EXPECT_NEAR(std::abs(kc::second_order_step(nu, xi, t_s) - 1.0), 0.05, 1e-13) << "xi = " << xi;
    EXPECT_GT(std::abs(kc::second_order_step(nu, xi, t_s - 1e-6) - 1.0), 0.05) << "xi = " << xi;
    for (double t = t_s + 1e-3; t < 4.0 * t_s; t += 1e-3) {
      ASSERT_LE(std::abs(kc::second_order_step(nu, xi, t) - 1.0), 0.05) << "xi = " << xi << " t = " << t;
    }
  }
  // The overshoot equals the band at xi* = 1/sqrt(1 + (pi/ln 20)^2) = 0.6901; just below it the
  // peak leaves the band and the settling time jumps up by about half a period.
  const double xi_star = 1.0 / std::sqrt(1.0 + std::pow(kPi / std::log(20.0), 2));
  EXPECT_NEAR(kc::second_order_overshoot(xi_star), 0.05, 1e-15);
  EXPECT_GT(kc::second_order_settling_time_s(nu, xi_star - 1e-6) - kc::second_order_settling_time_s(nu, xi_star + 1e-6),
            10.0);
}

// --- closed form against an independent RK4 integration ----------------------------------------

class StepVsRk4 : public ::testing::TestWithParam<double> {};

TEST_P(StepVsRk4, ClosedFormMatchesRk4) {
  // RK4 with h = 1e-3 s at nu = 0.1: truncation ~ (nu h)^4 = 1e-16 per unit time, so the
  // difference is round-off accumulated over 2e5 steps (measured <= 1.1e-14 in phi, 6.4e-16 1/s
  // in the rate); the bounds leave ~10x for other compilers and FMA contraction.
  const double nu = 0.1, xi = GetParam(), h = 1e-3;
  double worst_phi = 0.0, worst_rate = 0.0;
  for (double t_end : {5.0, 20.0, 33.0, 60.0, 120.0, 200.0}) {
    const auto x = rk4_second_order(nu, xi, t_end, h);
    worst_phi = std::max(worst_phi, std::abs(kc::second_order_step(nu, xi, t_end) - x[0]));
    worst_rate = std::max(worst_rate, std::abs(kc::second_order_step_rate(nu, xi, t_end) - x[1]));
  }
  EXPECT_LT(worst_phi, 1e-13);
  EXPECT_LT(worst_rate, 1e-14);
  std::printf("[measured] xi = %.6f: |closed - rk4| phi %.2e, rate %.2e 1/s\n", xi, worst_phi, worst_rate);
}

INSTANTIATE_TEST_SUITE_P(BookDampings, StepVsRk4, ::testing::Values(0.3, std::sqrt(2.0) / 2.0, 1.0, 2.0));

TEST(StepResponse, RegimesJoinContinuouslyAtCriticalDamping) {
  // The under- and overdamped forms approach the critical one as xi -> 1 (d phi / d xi is O(1),
  // so a 1e-9 change in xi may change phi by ~1e-9); no cancellation blows up near xi = 1.
  const double nu = 0.1;
  for (double t : {0.0, 1.0, 10.0, 47.0, 300.0}) {
    const double crit = kc::second_order_step(nu, 1.0, t);
    EXPECT_NEAR(kc::second_order_step(nu, 1.0 - 1e-9, t), crit, 1e-8) << t;
    EXPECT_NEAR(kc::second_order_step(nu, 1.0 + 1e-9, t), crit, 1e-8) << t;
    EXPECT_NEAR(kc::second_order_step_rate(nu, 1.0 + 1e-9, t), kc::second_order_step_rate(nu, 1.0, t), 1e-10) << t;
  }
  // Very heavy damping and long times neither overflow nor lose the slow root s1 ~ -nu/(2 xi).
  // At xi = 1e4, t = 1e6 s the fast mode e^{s2 t} has underflowed, leaving
  // 1 - (1 + xi/sqrt(xi^2 - 1)) e^{s1 t} / 2 (the cosh/sinh form). s1 = -nu (xi - r) is written
  // -nu/(xi + r): the direct difference loses 8 digits at xi = 1e4 and moves phi by 3e-10.
  const double xi = 1e4, t = 1e6;
  const double r = std::sqrt(xi * xi - 1.0), s1 = -nu / (xi + r);
  EXPECT_NEAR(kc::second_order_step(nu, xi, t), 1.0 - 0.5 * (1.0 + xi / r) * std::exp(s1 * t), 1e-14);
  EXPECT_EQ(kc::second_order_step(nu, 0.5, 1e5), 1.0);  // the transient has underflowed
}

// --- measured metrics against closed-form metrics ------------------------------------------------

class MetricsOfSampledResponse : public ::testing::TestWithParam<double> {};

TEST_P(MetricsOfSampledResponse, MatchClosedForm) {
  const double nu = 0.1, xi = GetParam(), dt = 1e-3;
  const kc::StepMetrics exact = kc::second_order_step_metrics(nu, xi, 0.05);
  const double t_end = 3.0 * exact.settling_time_s;
  std::vector<double> t, y;
  for (long i = 0; i * dt <= t_end; ++i) {
    t.push_back(static_cast<double>(i) * dt);
    y.push_back(kc::second_order_step(nu, xi, t.back()));
  }
  const kc::StepMetrics m = kc::measure_step_response(t, y, 1.0, 0.05);
  // Sampled peak: error <= |phi''| (dt/2)^2 / 2 = nu^2 M_p dt^2 / 8 < 2e-10; peak time within dt/2.
  EXPECT_NEAR(m.overshoot_fraction, exact.overshoot_fraction, 2e-10);
  if (xi < 1.0) {
    EXPECT_NEAR(m.peak_time_s, exact.peak_time_s, 0.5 * dt + 1e-12);
  } else {
    EXPECT_TRUE(std::isinf(exact.peak_time_s));
    EXPECT_NEAR(m.peak_time_s, t.back(), 1e-9);  // monotone: the last sample is the largest
  }
  // Linear interpolation of a smooth crossing: error ~ |phi''| dt^2 / (8 |phi'|) < 1e-7 s here.
  EXPECT_NEAR(m.settling_time_s, exact.settling_time_s, 1e-6);
  EXPECT_NEAR(m.rise_time_10_90_s, exact.rise_time_10_90_s, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Dampings, MetricsOfSampledResponse,
                         ::testing::Values(0.3, 0.5, std::sqrt(2.0) / 2.0, 0.9, 1.0, 2.0));

TEST(MeasureStepResponse, HandComputedInterpolationStepDownAndOffset) {
  // Piecewise-linear record, everything checkable by hand. Start 2, final 0 (a step of -2).
  const std::vector<double> t{10.0, 11.0, 12.0, 13.0, 14.0, 15.0};
  const std::vector<double> y{2.0, 1.0, -0.4, 0.3, -0.05, 0.0};
  // Normalised z = (2 - y)/2: 0, 0.5, 1.2, 0.85, 1.025, 1.
  const kc::StepMetrics m = kc::measure_step_response(t, y, 0.0, 0.05);
  EXPECT_NEAR(m.overshoot_fraction, 0.2, 1e-15);
  EXPECT_NEAR(m.peak_time_s, 2.0, 0);  // relative to t[0] = 10 s
  // Last sample outside |z - 1| <= 0.05 is z = 0.85 at t = 13; edge 0.95 reached 0.1/0.175 later.
  EXPECT_NEAR(m.settling_time_s, 3.0 + 0.1 / 0.175, 1e-14);
  // z = 0.1 at 0.2 s, z = 0.9 at 1 + 0.4/0.7 s.
  EXPECT_NEAR(m.rise_time_10_90_s, 1.0 + 0.4 / 0.7 - 0.2, 1e-14);
  // A record that ends outside the band has not settled; one that never reaches 90 % has no rise time.
  const kc::StepMetrics short_rec = kc::measure_step_response({0.0, 1.0, 2.0}, {0.0, 0.5, 0.8}, 1.0);
  EXPECT_TRUE(std::isinf(short_rec.settling_time_s));
  EXPECT_TRUE(std::isinf(short_rec.rise_time_10_90_s));
  EXPECT_EQ(short_rec.overshoot_fraction, 0.0);
}

TEST(MeasureStepResponse, BadInputThrows) {
  const std::vector<double> t{0.0, 1.0, 2.0}, y{0.0, 0.9, 1.0};
  const auto throws_with = [](auto f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no throw, expected: " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  throws_with([&] { kc::measure_step_response(t, {0.0, 1.0}, 1.0); }, "same size");
  throws_with([&] { kc::measure_step_response({0.0}, {0.0}, 1.0); }, "at least 2 samples");
  throws_with([&] { kc::measure_step_response({0.0, 1.0, 1.0}, y, 1.0); }, "strictly increasing");
  throws_with([&] { kc::measure_step_response({0.0, 2.0, 1.0}, y, 1.0); }, "strictly increasing");
  throws_with([&] { kc::measure_step_response(t, {0.0, std::nan(""), 1.0}, 1.0); }, "sample 1 is not finite");
  throws_with([&] { kc::measure_step_response({0.0, INFINITY, 2.0}, y, 1.0); }, "not finite");
  throws_with([&] { kc::measure_step_response(t, y, std::nan("")); }, "final_value");
  throws_with([&] { kc::measure_step_response(t, y, 0.0); }, "step size");
  throws_with([&] { kc::measure_step_response(t, y, 1.0, 0.0); }, "band");
  throws_with([&] { kc::measure_step_response(t, y, 1.0, 1.0); }, "band");
}

// --- Example 4.2: PD loop with first-order wheel lag ----------------------------------------------

TEST(WheelLag, Example42BoundCheckedOnBothSidesAgainstRoots) {
  // I tau s^3 + I s^2 + k2 k_M s + k1 k_M (book §4.5.2); stable iff k2 > tau k1.
  const double I = 100.0, k_M = 1.0, tau = 0.2, k1 = 1.0;
  const double k2_bound = tau * k1;
  for (double rel : {1e-3, 1e-1, 1.0, 10.0}) {
    const double k2_hi = k2_bound * (1.0 + rel), k2_lo = k2_bound * (1.0 - rel / (1.0 + rel));
    EXPECT_TRUE(kc::pd_with_lag_stable(I, k_M, k1, k2_hi, tau)) << rel;
    EXPECT_FALSE(kc::pd_with_lag_stable(I, k_M, k1, k2_lo, tau)) << rel;
    EXPECT_LT(max_real_part(kc::cubic_roots(kc::pd_with_lag_characteristic(I, k_M, k1, k2_hi, tau))), 0.0) << rel;
    EXPECT_GT(max_real_part(kc::cubic_roots(kc::pd_with_lag_characteristic(I, k_M, k1, k2_lo, tau))), 0.0) << rel;
  }
  // On the boundary k2 = tau k1 the cubic factors as (tau s + 1)(I s^2 + k1 k_M): roots -1/tau
  // and +-i sqrt(k1 k_M / I) = +-0.1 i.
  const auto r = kc::cubic_roots(kc::pd_with_lag_characteristic(I, k_M, k1, k2_bound, tau));
  EXPECT_NEAR(r[0].real(), -1.0 / tau, 1e-13);
  EXPECT_NEAR(r[0].imag(), 0.0, 0);
  EXPECT_NEAR(r[1].real(), 0.0, 1e-14);
  EXPECT_NEAR(r[2].real(), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(r[1].imag()), 0.1, 1e-14);
  // The book's design (nu = 0.1, xi = sqrt2/2, I = 100): k2/k1 = 2 xi / nu = 14.14 s is the
  // largest wheel lag the loop tolerates.
  const kc::PdGains g = kc::pd_gains_from_spec(I, k_M, 0.1, kXiBook);
  const double tau_max = g.k2_s_per_rad / g.k1_per_rad;
  EXPECT_NEAR(tau_max, 2.0 * kXiBook / 0.1, 1e-13);
  EXPECT_TRUE(kc::pd_with_lag_stable(I, k_M, g.k1_per_rad, g.k2_s_per_rad, tau_max * (1 - 1e-6)));
  EXPECT_FALSE(kc::pd_with_lag_stable(I, k_M, g.k1_per_rad, g.k2_s_per_rad, tau_max * (1 + 1e-6)));
  // tau = 0: the whole first quadrant is stable (book §4.5.2), nothing outside it.
  EXPECT_TRUE(kc::pd_with_lag_stable(I, k_M, 1e-6, 1e-6, 0.0));
  EXPECT_FALSE(kc::pd_with_lag_stable(I, k_M, 1.0, 0.0, 0.0));
  EXPECT_FALSE(kc::pd_with_lag_stable(I, k_M, -1.0, 1.0, 0.0));
  EXPECT_FALSE(kc::pd_with_lag_stable(I, k_M, 1.0, -1.0, tau));
}

TEST(Cubic, HurwitzAgreesWithRootsOnRandomCubics) {
  // 20 000 cubics with coefficients of random sign and magnitude 1e-3..1e3: the Hurwitz answer
  // equals "all real parts < 0" wherever the largest real part is clearly away from 0.
  std::mt19937_64 gen(20240611);
  const auto u = [&] { return static_cast<double>(gen() >> 11) * 0x1.0p-53; };  // [0, 1), portable
  int checked = 0;
  for (int n = 0; n < 20000; ++n) {
    std::array<double, 4> a{};
    for (auto& c : a) c = (u() < 0.15 ? -1.0 : 1.0) * std::pow(10.0, 6.0 * u() - 3.0);
    const auto roots = kc::cubic_roots(a[0], a[1], a[2], a[3]);
    const double re = max_real_part(roots);
    double scale = 0.0;
    for (const auto& r : roots) scale = std::max(scale, std::abs(r));
    if (std::abs(re) < 1e-8 * scale) continue;
    ++checked;
    ASSERT_EQ(kc::hurwitz_stable_cubic(a[0], a[1], a[2], a[3]), re < 0.0)
        << a[0] << " " << a[1] << " " << a[2] << " " << a[3] << " max Re " << re;
    // Each root satisfies the polynomial: the relative residual is the root's backward error,
    // a few eps for balanced companion eigenvalues plus Newton polishing (measured 2.7e-16).
    for (const auto& s : roots) {
      const std::complex<double> p = ((a[0] * s + a[1]) * s + a[2]) * s + a[3];
      const double mag = std::abs(a[0]) * std::pow(std::abs(s), 3) + std::abs(a[1]) * std::norm(s) +
                         std::abs(a[2]) * std::abs(s) + std::abs(a[3]);
      ASSERT_LT(std::abs(p), 4e-15 * mag);
    }
  }
  EXPECT_GT(checked, 19000);
  // Known roots, spread over six decades or clustered: each is found to its conditioning (a
  // simple root to ~1e-15 relative; a double root only to ~sqrt(eps) ~ 1e-8 of its size).
  const auto from_roots = [](double r1, double r2, double r3) {
    return kc::cubic_roots(1.0, -(r1 + r2 + r3), r1 * r2 + r1 * r3 + r2 * r3, -r1 * r2 * r3);
  };
  const auto spread = from_roots(-1e-3, -1.0, -1e3);
  EXPECT_NEAR(spread[0].real(), -1e3, 1e-12);
  EXPECT_NEAR(spread[1].real(), -1.0, 1e-15);
  EXPECT_NEAR(spread[2].real(), -1e-3, 1e-18);
  const auto close = from_roots(-0.1, -0.1 * (1 + 1e-4), -5.0);  // separation 1e-5
  EXPECT_NEAR(close[1].real(), -0.1 * (1 + 1e-4), 1e-10);
  EXPECT_NEAR(close[2].real(), -0.1, 1e-10);
  const auto twin = from_roots(-0.1, -0.1, -5.0);
  EXPECT_NEAR(twin[0].real(), -5.0, 1e-14);
  EXPECT_LT(std::abs(twin[1] + 0.1), 1e-8);
  EXPECT_LT(std::abs(twin[2] + 0.1), 1e-8);
  // a0 < 0 is the same polynomial times -1.
  EXPECT_TRUE(kc::hurwitz_stable_cubic(-1.0, -3.0, -3.0, -1.0));
  EXPECT_FALSE(kc::hurwitz_stable_cubic(1.0, 1.0, 1.0, 1.0));  // a1 a2 = a0 a3: roots +-i, -1
}

// --- V5: tachometric loop --------------------------------------------------------------------------

TEST(TachoLoop, V5TripleRootTuning) {
  // Digest V5 [derived from book §4.5.3 formulas]: I = 100 kg m^2, I_M = 0.1 kg m^2, v = 0.1 1/s.
  const double I = 100.0, I_M = 0.1, v = 0.1, M_B = 1e-3;
  const kc::TachoGains g = kc::tacho_gains_triple_root(I, I_M, v);
  EXPECT_NEAR(g.k_Nm_per_rad, 3.0, 1e-15);  // 3 v^2 I
  EXPECT_NEAR(g.T_s, 30.0, 1e-14);          // 3 / v
  EXPECT_NEAR(g.R_s, 0.01, 1e-17);          // I_M / (I v)
  const double phi_st = kc::tacho_static_error_rad(g.T_s, g.R_s, M_B, I_M);
  EXPECT_NEAR(phi_st, 3.000e-3, 1e-17);                     // T R M_B / I_M
  EXPECT_NEAR(phi_st, 3.0 * M_B / (I * v * v), 1e-17);      // digest §2.7 [derived]: 3 M_B/(I v^2)
  const kc::CubicPolynomial p = kc::tacho_characteristic(I, I_M, g);
  EXPECT_NEAR(p.a0, 10.0, 1e-14);   // I I_M (corrected; the book prints I_M)
  EXPECT_NEAR(p.a1, 3.0, 1e-14);    // I k R
  EXPECT_NEAR(p.a2, 0.3, 1e-15);    // k I_M
  EXPECT_NEAR(p.a3, 0.01, 1e-17);   // k I_M / T
  // Divided by a0 this is (s + 0.1)^3 = s^3 + 0.3 s^2 + 0.03 s + 0.001.
  EXPECT_NEAR(p.a1 / p.a0, 3 * v, 1e-16);
  EXPECT_NEAR(p.a2 / p.a0, 3 * v * v, 1e-17);
  EXPECT_NEAR(p.a3 / p.a0, v * v * v, 1e-18);
  // The roots all at -0.1. A triple root is ill-conditioned: a relative change eps ~ 1e-16 of
  // a coefficient moves it by up to ~ eps^{1/3} v ~ 6e-7 (the three roots split on a small
  // circle), so 1e-5 is an honest tolerance and 1e-12 would not be; measured 9e-8.
  double worst = 0.0;
  for (const auto& r : kc::cubic_roots(p)) worst = std::max(worst, std::abs(r - std::complex<double>(-v, 0.0)));
  EXPECT_LT(worst, 1e-5);
  std::printf("[measured] V5 triple root: max |s + 0.1| = %.2e 1/s\n", worst);
  // Constraints (book §4.5.3): stable with margin 9 (R T = 0.3 s^2 vs I_M/k = 1/30 s^2).
  EXPECT_NEAR(g.R_s * g.T_s / kc::tacho_stability_min_RT_s2(I_M, g.k_Nm_per_rad), 9.0, 1e-13);
  EXPECT_TRUE(kc::tacho_stable(g, I_M));
  EXPECT_TRUE(kc::hurwitz_stable_cubic(p));
  // Accuracy: phi_adm = 5e-3 allows R T < 0.5 s^2 (met); 2e-3 allows < 0.2 s^2 (not met), the
  // same verdicts as comparing phi_st = 3e-3 with phi_adm.
  EXPECT_NEAR(kc::tacho_accuracy_max_RT_s2(I_M, 5e-3, M_B), 0.5, 1e-15);
  EXPECT_TRUE(kc::tacho_meets_accuracy(g, I_M, 5e-3, M_B));
  EXPECT_FALSE(kc::tacho_meets_accuracy(g, I_M, 2e-3, M_B));
  EXPECT_FALSE(kc::tacho_meets_accuracy(g, I_M, 2e-3, -M_B));  // |M_B| counts
}

TEST(TachoLoop, StabilityBoundaryRTEqualsIMOverK) {
  // Keep k = 3, T = 30 s and move R across the Hurwitz bound R T = I_M / k.
  const double I = 100.0, I_M = 0.1;
  kc::TachoGains g{3.0, 30.0, 0.0};
  const double R_bound = kc::tacho_stability_min_RT_s2(I_M, g.k_Nm_per_rad) / g.T_s;
  for (double f : {1.001, 1.5, 10.0}) {
    g.R_s = R_bound * f;
    EXPECT_TRUE(kc::tacho_stable(g, I_M));
    EXPECT_LT(max_real_part(kc::cubic_roots(kc::tacho_characteristic(I, I_M, g))), 0.0) << f;
    g.R_s = R_bound / f;
    EXPECT_FALSE(kc::tacho_stable(g, I_M));
    EXPECT_GT(max_real_part(kc::cubic_roots(kc::tacho_characteristic(I, I_M, g))), 0.0) << f;
  }
  g.R_s = 0.01;
  g.k_Nm_per_rad = -3.0;
  EXPECT_FALSE(kc::tacho_stable(g, I_M));
}

TEST(TachoLoop, CorrectedDeterminantAndTheBooksPrintedForms) {
  // Digest §7 items 11-12. Evaluate the 3x3 determinant of the Laplace-form system (with phi(s)
  // restored in the second row) at complex s and compare with the corrected polynomial.
  const double I = 100.0, I_M = 0.1;
  const kc::TachoGains g = kc::tacho_gains_triple_root(I, I_M, 0.1);
  const kc::CubicPolynomial p = kc::tacho_characteristic(I, I_M, g);
  using C = std::complex<double>;
  for (const C s : {C(0.3, 0.0), C(-0.05, 0.2), C(1.0, -2.0)}) {
    Eigen::Matrix3cd A;
    A << I * s * s, -1.0, 0.0,                                                 //
        g.k_Nm_per_rad * (1.0 + 1.0 / (g.T_s * s)), 1.0, -g.k_Nm_per_rad * g.R_s,  //
        0.0, 1.0, I_M * s;
    const C poly = ((p.a0 * s + p.a1) * s + p.a2) * s + p.a3;
    EXPECT_LT(std::abs(A.determinant() - poly), 1e-13 * std::abs(poly)) << s;
    // The book's printed Delta(s) (s^3 coefficient I_M instead of I I_M) does not match.
    const C printed = ((I_M * s + p.a1) * s + p.a2) * s + p.a3;
    EXPECT_GT(std::abs(A.determinant() - printed), 1e-3 * std::abs(poly)) << s;
  }
  // The printed normalised last term kI/T with k = 3 v^2 I, T = 3/v gives v I^2, not v^3: only
  // k/(I T) reproduces the book's own T = 3/v.
  EXPECT_NEAR(g.k_Nm_per_rad / (I * g.T_s), 1e-3, 1e-18);
  EXPECT_GT(std::abs(g.k_Nm_per_rad * I / g.T_s - 1e-3), 9.0);
}

TEST(TachoLoop, StaticErrorBySimulation) {
  // Independent check of phi_st = T R M_B / I_M: RK4 of I phi'' = M + M_B, I_M Omega' = -M,
  // M = -k (phi + (1/T) int phi - R Omega) (book §4.5.3) from rest with a step M_B = 1e-3 N m.
  // With the triple pole at -0.1 1/s the transient ~ (v t)^2 e^{-v t} ~ 3e-23 at 600 s, and
  // h = 0.01 s keeps the RK4 truncation negligible; what remains is round-off (measured 1e-14
  // rad). The wheel speed ramps as M_B t / I_M, which is why the integrator leaves an error.
  const double I = 100.0, I_M = 0.1, M_B = 1e-3;
  const kc::TachoGains g = kc::tacho_gains_triple_root(I, I_M, 0.1);
  using X = std::array<double, 4>;  // phi, phi', int phi, Omega
  const auto f = [&](const X& x) {
    const double M = -g.k_Nm_per_rad * (x[0] + x[2] / g.T_s - g.R_s * x[3]);
    return X{x[1], (M + M_B) / I, x[0], -M / I_M};
  };
  X x{0, 0, 0, 0};
  const double h = 0.01;
  for (int i = 0; i < 60000; ++i) {
    const X k1 = f(x);
    X t2, t3, t4;
    for (int j = 0; j < 4; ++j) t2[j] = x[j] + 0.5 * h * k1[j];
    const X k2 = f(t2);
    for (int j = 0; j < 4; ++j) t3[j] = x[j] + 0.5 * h * k2[j];
    const X k3 = f(t3);
    for (int j = 0; j < 4; ++j) t4[j] = x[j] + h * k3[j];
    const X k4 = f(t4);
    for (int j = 0; j < 4; ++j) x[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  EXPECT_NEAR(x[0], kc::tacho_static_error_rad(g.T_s, g.R_s, M_B, I_M), 1e-13);
  EXPECT_NEAR(x[1], 0.0, 1e-13);
  std::printf("[measured] V5 simulated phi(600 s) = %.12e rad (formula 3e-3)\n", x[0]);
}

// --- relay wheel, book §4.4 --------------------------------------------------------------------------

TEST(RelayWheel, CycleFormulasAndTheirConsistency) {
  // Inputs of Example 3.1 (digest V1) for J, Delta phi', phi0; a wheel of N = 20 W, M = 0.1 N m.
  const double J = 1e5, dphi = 1e-4, phi0 = 1e-3, N = 20.0, M = 0.1;
  const double U_E = kc::relay_wheel_energy_coefficient_J_s(J, N, M);
  EXPECT_NEAR(U_E, 2e7, 1e-8);  // J N / M
  // One pulse of Delta t = J Delta phi'/M costs N Delta t (4.3) = U_E Delta phi'.
  EXPECT_NEAR(N * J * dphi / M, U_E * dphi, 1e-9);
  const double E_cycle = kc::relay_wheel_two_sided_cycle_energy_J(U_E, dphi);
  EXPECT_NEAR(E_cycle, 4000.0, 1e-9);  // 2 U_E Delta phi'
  // Symmetric cycle: T = 8 phi0 / Delta phi' = 80 s (digest V1 [derived]); mean = max.
  EXPECT_NEAR(kc::relay_wheel_two_sided_period_s(phi0, dphi / 2, -dphi / 2), 80.0, 1e-12);
  const double P_max = kc::relay_wheel_two_sided_max_mean_power_W(U_E, phi0, dphi);
  EXPECT_NEAR(P_max, 0.25 * 2e7 * 1e-8 / 1e-3, 1e-12);  // = 50 W
  EXPECT_NEAR(kc::relay_wheel_two_sided_mean_power_W(U_E, phi0, dphi / 2, -dphi / 2), P_max, 1e-12);
  // Any split |phi1'| + |phi2'| = Delta phi': mean power = cycle energy / period, never above max.
  for (double f : {0.01, 0.2, 0.37, 0.5, 0.8}) {
    const double r1 = f * dphi, r2 = -(1.0 - f) * dphi;
    const double P = kc::relay_wheel_two_sided_mean_power_W(U_E, phi0, r1, r2);
    EXPECT_NEAR(P, E_cycle / kc::relay_wheel_two_sided_period_s(phi0, r1, r2), 1e-12 * P) << f;
    EXPECT_LE(P, P_max * (1 + 1e-15)) << f;
  }
  // One-sided onset J Delta phi'^2 / (4 phi0) = 0.25 N m (digest V1 [derived]).
  EXPECT_NEAR(kc::relay_wheel_one_sided_threshold_Nm(J, dphi, phi0), 0.25, 1e-15);
  EXPECT_TRUE(kc::relay_wheel_is_one_sided(0.26, J, dphi, phi0));
  EXPECT_TRUE(kc::relay_wheel_is_one_sided(-0.26, J, dphi, phi0));
  EXPECT_FALSE(kc::relay_wheel_is_one_sided(0.24, J, dphi, phi0));
  // One-sided cycle under a drag above the threshold, M_c = 0.5 N m: eps_c = 5e-6 rad/s^2; the
  // period 2 Delta phi'/eps_c = 40 s holds two pulses (2 U_E Delta phi'), so the
  // mean power is U_E eps_c = 100 W.
  const double M_c = 0.5, eps_c = M_c / J;
  EXPECT_NEAR(kc::relay_wheel_one_sided_mean_power_W(U_E, M_c, J), 100.0, 1e-12);
  EXPECT_NEAR(kc::relay_wheel_one_sided_mean_power_W(U_E, M_c, J), E_cycle / (2 * dphi / eps_c), 1e-12);
  // Duty t_on / T with t_on = 2 Delta t, Delta t = J Delta phi'/M_wheel: here the wheel torque
  // must exceed M_c; take M_wheel = 2 N m: Delta t = 5 s, t_on = 10 s, T = 40 s -> 0.25 = M_c/M.
  const double M_wheel = 2.0;
  EXPECT_NEAR(kc::relay_wheel_one_sided_duty(M_c, M_wheel), 2.0 * (J * dphi / M_wheel) / (2 * dphi / eps_c), 1e-15);
  EXPECT_NEAR(kc::relay_wheel_one_sided_duty(-M_c, M_wheel), 0.25, 1e-15);
}

// --- bad inputs ------------------------------------------------------------------------------------

TEST(LinearLoop, BadInputsThrowNamingTheArgument) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const auto throws_with = [](auto f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no throw, expected: " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  throws_with([&] { kc::pd_gains_from_spec(0.0, 1.0, 0.1, 0.7); }, "inertia_kgm2 must be finite and > 0");
  throws_with([&] { kc::pd_gains_from_spec(100.0, nan, 0.1, 0.7); }, "k_M_Nm_per_unit");
  throws_with([&] { kc::pd_gains_from_spec(100.0, 1.0, -0.1, 0.7); }, "natural_frequency_rad_s");
  throws_with([&] { kc::pd_gains_from_spec(100.0, 1.0, 0.1, 0.0); }, "damping");
  throws_with([&] { kc::pd_characteristics(100.0, 1.0, 1.0, -1.0); }, "k2_s_per_rad");
  throws_with([&] { kc::pd_static_error_rad(inf, 1.0, 1.0); }, "disturbance_torque_Nm must be finite");
  throws_with([&] { kc::pd_static_error_rad(1e-3, 0.0, 1.0); }, "k1_per_rad");
  throws_with([&] { kc::second_order_step(0.0, 0.5, 1.0); }, "natural_frequency_rad_s");
  throws_with([&] { kc::second_order_step(0.1, -0.1, 1.0); }, "damping must be finite and >= 0");
  throws_with([&] { kc::second_order_step(0.1, 0.5, -1.0); }, "t_s");
  throws_with([&] { kc::second_order_step_rate(0.1, nan, 1.0); }, "damping");
  throws_with([&] { kc::second_order_settling_time_s(0.1, 0.0); }, "damping must be finite and > 0");
  throws_with([&] { kc::second_order_settling_time_s(0.1, 0.5, 1.5); }, "band must be in (0, 1)");
  throws_with([&] { kc::second_order_book_transient_time_s(0.1, 1.0); }, "never reaches the set point");
  throws_with([&] { kc::second_order_peak_time_s(inf, 0.5); }, "natural_frequency_rad_s");
  throws_with([&] { kc::hurwitz_stable_cubic(0.0, 1.0, 1.0, 1.0); }, "a0 must be finite and non-zero");
  throws_with([&] { kc::hurwitz_stable_cubic(1.0, nan, 1.0, 1.0); }, "a1");
  throws_with([&] { kc::cubic_roots(1.0, 1.0, 1.0, inf); }, "a3");
  throws_with([&] { kc::pd_with_lag_stable(100.0, 1.0, 1.0, 1.0, -0.1); }, "wheel_lag_s must be finite and >= 0");
  throws_with([&] { kc::pd_with_lag_stable(-100.0, 1.0, 1.0, 1.0, 0.1); }, "inertia_kgm2");
  throws_with([&] { kc::tacho_gains_triple_root(100.0, 0.0, 0.1); }, "wheel_inertia_kgm2");
  throws_with([&] { kc::tacho_gains_triple_root(100.0, 0.1, nan); }, "root_rad_s");
  throws_with([&] { kc::tacho_static_error_rad(0.0, 0.01, 1e-3, 0.1); }, "T_s");
  throws_with([&] { kc::tacho_characteristic(100.0, 0.1, {3.0, 0.0, 0.01}); }, "T_s must be finite and non-zero");
  throws_with([&] { kc::tacho_accuracy_max_RT_s2(0.1, 1e-3, 0.0); }, "disturbance_torque_Nm");
  throws_with([&] { kc::tacho_stability_min_RT_s2(0.1, -3.0); }, "k_Nm_per_rad");
  throws_with([&] { kc::relay_wheel_energy_coefficient_J_s(1e3, 0.0, 0.1); }, "wheel_power_W");
  throws_with([&] { kc::relay_wheel_two_sided_period_s(1e-3, 0.0, 1e-5); }, "coast_rate_1_rad_s");
  throws_with([&] { kc::relay_wheel_two_sided_mean_power_W(1.0, -1e-3, 1e-5, 1e-5); }, "phi0_rad");
  throws_with([&] { kc::relay_wheel_two_sided_max_mean_power_W(1.0, 1e-3, inf); }, "pulse_rate_change_rad_s");
  throws_with([&] { kc::relay_wheel_one_sided_threshold_Nm(0.0, 1e-4, 1e-3); }, "inertia_kgm2");
  throws_with([&] { kc::relay_wheel_is_one_sided(nan, 1e5, 1e-4, 1e-3); }, "drag_torque_Nm");
  throws_with([&] { kc::relay_wheel_one_sided_mean_power_W(1.0, 0.0, 1e5); }, "drag_torque_Nm");
  throws_with([&] { kc::relay_wheel_one_sided_duty(0.2, 0.1); }, "at most wheel_torque_Nm");
  throws_with([&] { kc::relay_wheel_two_sided_cycle_energy_J(-1.0, 1e-4); }, "U_E_J_s");
}
