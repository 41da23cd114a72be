// Kepler's equation for every conic: residuals of the solution (analytic truth), continuity of
// the revolution count, the anomaly conversions, and a textbook worked example.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kosmodyn/math/rotation.hpp"
#include "kosmodyn/models/orbit/kepler.hpp"

using namespace kosmodyn::models::orbit;
using kosmodyn::math::kPi;

TEST(Kepler, EllipticResidualForEveryEccentricityBelowOne) {
  // |E - e sin E - M| is the defining residual; required below 1e-13 rad for all e < 1,
  // including e = 1 - 1e-12 where f'(E) = 1 - e cos E vanishes at perigee.
  const double es[] = {0.0, 1e-9, 0.05, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999, 0.999999, 1.0 - 1e-9, 1.0 - 1e-12};
  double worst = 0.0;
  for (double e : es) {
    for (int k = -2000; k <= 2000; ++k) {
      const double M = k * (4.0 * kPi / 2000.0) + 1e-7 * (k % 7);  // [-4pi, 4pi], off the grid of pi
      const double E = eccentric_from_mean_anomaly(M, e);
      worst = std::max(worst, std::abs(E - e * std::sin(E) - M));
    }
  }
  EXPECT_LT(worst, 1e-13);
  std::printf("[measured] elliptic Kepler worst residual over e in [0, 1 - 1e-12]: %.2e rad\n", worst);
}

TEST(Kepler, EllipticTinyMeanAnomalyNearParabolic) {
  // Near perigee of a near-parabolic ellipse the Newton derivative ~ 1 - e; the bracket keeps
  // the iteration convergent. Check the residual and that E is increasing in M.
  const double e = 1.0 - 1e-12;
  double prev = -1.0;
  for (double M = 1e-15; M < 1e-2; M *= 3.0) {
    const double E = eccentric_from_mean_anomaly(M, e);
    EXPECT_LT(std::abs(E - e * std::sin(E) - M), 1e-15 + 1e-15 * M);
    EXPECT_GT(E, prev);
    prev = E;
  }
}

TEST(Kepler, ValladoExample2_1) {
  // Vallado, Fundamentals of Astrodynamics (4th ed.), Example 2-1: M = 235.4 deg, e = 0.4
  // -> E = 220.512074767522 deg.
  const double E = eccentric_from_mean_anomaly(235.4 * kPi / 180.0, 0.4);
  EXPECT_NEAR(kosmodyn::math::wrap_two_pi(E) * 180.0 / kPi, 220.512074767522, 1e-9);
}

TEST(Kepler, HyperbolicResidual) {
  const double es[] = {1.0 + 1e-9, 1.001, 1.1, 2.0, 5.0, 100.0};
  for (double e : es) {
    for (double M : {-1e4, -50.0, -1.0, -1e-6, 0.0, 1e-8, 0.3, 3.0, 40.0, 1e5}) {
      const double H = hyperbolic_from_mean_anomaly(M, e);
      EXPECT_LT(std::abs(e * std::sinh(H) - H - M), 1e-12 * std::max(1.0, std::abs(M))) << "e=" << e << " M=" << M;
    }
  }
}

TEST(Kepler, ParabolicBarker) {
  for (double M : {-100.0, -1.0, -1e-9, 0.0, 1e-12, 0.5, 7.0, 1e6}) {
    const double D = parabolic_from_mean_anomaly(M);
    EXPECT_LT(std::abs(D + D * D * D / 3.0 - M), 1e-14 * std::max(1.0, std::abs(M))) << M;
  }
}

TEST(Kepler, TrueMeanRoundTripAllConics) {
  for (double e : {0.0, 0.2, 0.95, 1.0, 1.5, 4.0}) {
    for (double nu = -3.0; nu <= 3.0; nu += 0.05) {
      if (e >= 1.0 && !(1.0 + e * std::cos(nu) > 1e-3)) continue;
      const double M = mean_from_true_anomaly(nu, e);
      EXPECT_NEAR(true_from_mean_anomaly(M, e), nu, 1e-11) << "e=" << e << " nu=" << nu;
    }
  }
  // Ellipse: the revolution count is kept.
  EXPECT_NEAR(true_from_mean_anomaly(mean_from_true_anomaly(13.0, 0.3), 0.3), 13.0, 1e-12);
}

TEST(Kepler, RejectsBadInput) {
  EXPECT_THROW(eccentric_from_mean_anomaly(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(eccentric_from_mean_anomaly(1.0, -0.1), std::invalid_argument);
  EXPECT_THROW(eccentric_from_mean_anomaly(NAN, 0.1), std::invalid_argument);
  EXPECT_THROW(hyperbolic_from_mean_anomaly(1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(mean_from_true_anomaly(3.0, 2.0), std::domain_error);  // beyond the asymptote
}
