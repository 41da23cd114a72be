// CMG steering laws: the pair (5.6), n parallel gimbals (5.10), three parallel with symmetric-position
// regulation (5.12), the two-pair tuning law (5.15) with the Delta* selectors, the pseudo-inverse, the
// SR inverse with dither and the weighted pseudo-inverse (digest reference/book_ch5.md §1.8, §1.13,
// A2–A9, V5–V8). Slews are integrated here with a few lines of fixed-step RK4 on the gimbal angles.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <random>

#include "kosmodyn/control/cmg_cluster.hpp"
#include "kosmodyn/control/cmg_envelope.hpp"
#include "kosmodyn/control/cmg_steering.hpp"

namespace {

using kosmodyn::math::Vec3;
using namespace kosmodyn::control;
constexpr double kPi = 3.14159265358979323846;

// Fixed-step RK4 on the gimbal angles: beta' = law(t, beta).
void rk4(CmgVector& beta, double& t, double dt, const std::function<CmgVector(double, const CmgVector&)>& f) {
  const CmgVector k1 = f(t, beta), k2 = f(t + dt / 2, beta + dt / 2 * k1), k3 = f(t + dt / 2, beta + dt / 2 * k2),
                  k4 = f(t + dt, beta + dt * k3);
  beta += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  t += dt;
}
CmgVector vec(std::initializer_list<double> v) {
  CmgVector r(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double x : v) r[i++] = x;
  return r;
}

TEST(PairSteering, CramerRealisesTheTorqueWithGyroscopicTerms) {
  // (5.5)-(5.6): M_x = u_x, M_y = u_y at body rate omega_z, to 1e-12 relative.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  const double G = 1000.0;
  const CmgCluster c = pair_cluster(G, 0.2);
  for (int k = 0; k < 200; ++k) {
    const double b1 = U(rng), b2 = U(rng), ux = 100 * U(rng), uy = 100 * U(rng), wz = 0.01 * U(rng);
    if (std::abs(std::sin(b1 - b2)) < 0.05) continue;
    const SteeringResult r = pair_steering_cramer(b1, b2, ux, uy, wz, G);
    ASSERT_FALSE(r.singular);
    EXPECT_NEAR(r.determinant, std::sin(b1 - b2), 1e-15);
    const Vec3 M = cluster_body_torque_B(c, vec({b1, b2}), r.rates_rad_s, Vec3(0, 0, wz));
    EXPECT_LT(std::hypot(M.x() - ux, M.y() - uy), 1e-12 * std::hypot(ux, uy) + 1e-12);
  }
  // g1 || g2 (saturation) and g1 = -g2 (zero momentum): D = 0, flagged, zero rates, no NaN.
  for (double b2 : {0.4, 0.4 + kPi}) {
    const SteeringResult r = pair_steering_cramer(0.4, b2, 10, 5, 0, G);
    EXPECT_TRUE(r.singular);
    EXPECT_EQ(r.rates_rad_s.norm(), 0.0);
  }
  EXPECT_THROW(pair_steering_cramer(0.1, 0.2, 1, 1, 0, 0.0), std::invalid_argument);
}

TEST(ParallelGroupSteering, MomentumEquationsAndMinimumNorm) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int n = 2; n <= 6; ++n) {
    const CmgCluster c = parallel_cluster(n, 1.0, 0.2);
    for (int k = 0; k < 50; ++k) {
      CmgVector beta(n);
      for (int i = 0; i < n; ++i) beta[i] = U(rng);
      const double u1 = U(rng), u2 = U(rng);
      const SteeringResult r = parallel_group_steering(beta, u1, u2);
      if (r.singular || r.determinant < 1e-3) continue;
      const Vec3 m = torque_jacobian(c, beta) * r.rates_rad_s;  // fixed-base torque m = -dg/dt
      EXPECT_LT(std::hypot(m.x() - u1, m.y() - u2), 1e-12 * std::hypot(u1, u2));
      if (n == 2) {
        // the corrected §5.7.2 form: lambda1 = (x2 u1 + y2 u2)/(y1 x2 - x1 y2)
        const double x1 = std::cos(beta[0]), y1 = std::sin(beta[0]), x2 = std::cos(beta[1]), y2 = std::sin(beta[1]);
        EXPECT_NEAR(r.rates_rad_s[0], (x2 * u1 + y2 * u2) / (y1 * x2 - x1 * y2), 1e-9 * r.rates_rad_s.norm());
      } else {
        // minimum norm: orthogonal to the null space of B (rows y, x).
        Eigen::MatrixXd B(2, n);
        for (int i = 0; i < n; ++i) B.col(i) << std::sin(beta[i]), std::cos(beta[i]);
        const Eigen::MatrixXd N = Eigen::FullPivLU<Eigen::MatrixXd>(B).kernel();
        EXPECT_LT((N.transpose() * Eigen::VectorXd(r.rates_rad_s)).norm(), 1e-11 * r.rates_rad_s.norm());
      }
    }
  }
}

TEST(ParallelGroupSteering, PseudoInverseGoesSingularAlongMinusG1A4) {
  // digest A4 / V5: from beta = 0, 120, 240 deg, commanding momentum along -x (= -g1) with the
  // minimum-norm law keeps g1 fixed while g2, g3 close on -x: det(B B^T) -> 0 at |g| = 1.
  CmgVector beta = vec({0.0, 2 * kPi / 3, 4 * kPi / 3});
  const CmgCluster c = parallel_cluster(3, 1.0, 0.2);
  double t = 0, last_det = 1e9;
  bool monotone = true;
  auto law = [&](double, const CmgVector& b) { return parallel_group_steering(b, 0.05, 0.0, 0.0).rates_rad_s; };
  while (t < 30.0) {
    const double det = parallel_group_steering(beta, 0.05, 0.0, 0.0).determinant;
    if (det > last_det * (1 + 1e-12)) monotone = false;
    last_det = det;
    if (det < 1e-3) break;
    rk4(beta, t, 1e-3, law);
  }
  EXPECT_TRUE(monotone);
  EXPECT_LT(last_det, 1e-3);
  // By symmetry g2,3 = (cos th, +-sin th): det = 2 sin^2 th (1 + 2 cos^2 th) -> 0 at th = pi, g = (-1, 0).
  const Vec3 g = normalised_momentum(c, beta);
  EXPECT_NEAR(g.x(), -1.0, 1e-3);  // singular at |g| = 1 [book claim]
  EXPECT_NEAR(beta[0], 0.0, 1e-9);  // g1 never moved
  EXPECT_NEAR(t * 0.05, -g.x(), 1e-6);  // the momentum followed the command until then
}

TEST(ThreeParallelSteering, ClosedFormSatisfiesAllThreeRows) {
  // (5.12) with the mixed products (digest §6 item 13): rows y.lambda = u1, x.lambda = -u2, chi.lambda = f.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const std::array<double, 3> b{U(rng), U(rng), U(rng)};
    const double u1 = U(rng), u2 = U(rng), tau = 0.5 + std::abs(U(rng));
    const auto r = three_parallel_symmetric_steering(b, u1, u2, tau);
    if (r.steering.singular || std::abs(r.steering.determinant) < 1e-3) continue;
    ++checked;
    const auto& l = r.steering.rates_rad_s;
    double row1 = 0, row2 = 0, row3 = 0, f = 0;
    for (int j = 0; j < 3; ++j) {
      row1 += std::sin(b[j]) * l[j];
      row2 += std::cos(b[j]) * l[j];
      row3 += r.chi[j] * l[j];
      f += (1 - r.chi[j]) * r.f[j] / tau;
    }
    const double scale = 1e-12 * (1 + l.norm());
    EXPECT_NEAR(row1, u1, scale);
    EXPECT_NEAR(row2, -u2, scale);
    EXPECT_NEAR(row3, f, scale);
  }
  EXPECT_GT(checked, 100);
}

TEST(ThreeParallelSteering, RegulatesToTheSymmetricConfigurationAtConstantMomentum) {
  // digest A5: with u = 0 the regulation makes g_{k-1}, g_{k+1} symmetric about the middle g_k
  // (f_k -> 0) while g stays put; counterclockwise numbering.
  const CmgCluster c = parallel_cluster(3, 1.0, 0.2);
  CmgVector beta = vec({-0.9, 0.1, 0.6});
  const Vec3 g0 = normalised_momentum(c, beta);
  auto law = [&](double, const CmgVector& b) {
    return three_parallel_symmetric_steering({b[0], b[1], b[2]}, 0.0, 0.0, 1.0).steering.rates_rad_s;
  };
  const auto r0 = three_parallel_symmetric_steering({beta[0], beta[1], beta[2]}, 0, 0, 1.0);
  ASSERT_EQ(r0.middle, 1);
  EXPECT_GT(std::abs(r0.f[1]), 0.1);
  double t = 0;
  while (t < 30.0) rk4(beta, t, 1e-2, law);
  const auto r = three_parallel_symmetric_steering({beta[0], beta[1], beta[2]}, 0, 0, 1.0);
  EXPECT_EQ(r.middle, 1);
  EXPECT_LT(std::abs(r.f[1]), 1e-8);
  // The middle vector is along g and the outer two are symmetric about it.
  const Vec3 g = normalised_momentum(c, beta);
  EXPECT_LT((g - g0).norm(), 1e-9);
  EXPECT_NEAR(std::remainder(beta[1] - std::atan2(g.y(), g.x()), 2 * kPi), 0.0, 1e-8);
  EXPECT_NEAR(std::remainder(beta[2] - beta[1], 2 * kPi), std::remainder(beta[1] - beta[0], 2 * kPi), 1e-8);
}

TEST(ThreeParallelSteering, BooksClockwiseNumberingNeedsTheFlippedSignA5) {
  // digest A5 warning [derived]: with the book's ordering beta1 > beta2 > beta3 the printed sign drives
  // away from symmetry; GroupNumbering::Clockwise (tau (l_{k-1} + l_{k+1}) = -f_k) regulates it.
  auto run = [](GroupNumbering num, double T) {
    CmgVector beta = vec({0.6, 0.1, -0.9});
    auto law = [&](double, const CmgVector& b) {
      return three_parallel_symmetric_steering({b[0], b[1], b[2]}, 0.0, 0.0, 1.0, num).steering.rates_rad_s;
    };
    double t = 0;
    while (t < T - 1e-12) rk4(beta, t, 1e-2, law);
    return three_parallel_symmetric_steering({beta[0], beta[1], beta[2]}, 0, 0, 1.0, num);
  };
  const auto r0 = run(GroupNumbering::Clockwise, 0.0);
  ASSERT_EQ(r0.middle, 1);
  const auto good = run(GroupNumbering::Clockwise, 30.0);
  EXPECT_EQ(good.middle, 1);
  EXPECT_LT(std::abs(good.f[1]), 1e-8);
  const auto bad = run(GroupNumbering::CounterClockwise, 0.5);
  EXPECT_GT(std::abs(bad.f[1]), std::abs(r0.f[1]));  // the printed sign first drives away
}

TEST(ParallelGroupSteering, EqualAngleRegulationForNCmgsG8) {
  // G8 (the book's words, this library's form): the momentum rows are exact and, at constant momentum,
  // the fan settles to equal adjacent angles; for n = 3 that is the book's symmetric state of (5.12).
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int n = 3; n <= 6; ++n) {
    for (int k = 0; k < 20; ++k) {
      CmgVector beta(n);
      for (int i = 0; i < n; ++i) beta[i] = U(rng);
      const double u1 = 0.1 * U(rng), u2 = 0.1 * U(rng);
      const auto r = parallel_group_equal_angle_steering(beta, u1, u2, 1.0);
      if (r.singular || std::abs(r.determinant) < 1e-3) continue;
      double row1 = 0, row2 = 0;
      for (int j = 0; j < n; ++j) {
        row1 += std::sin(beta[j]) * r.rates_rad_s[j];
        row2 += std::cos(beta[j]) * r.rates_rad_s[j];
      }
      EXPECT_NEAR(row1, u1, 1e-12 * (1 + r.rates_rad_s.norm()));
      EXPECT_NEAR(row2, -u2, 1e-12 * (1 + r.rates_rad_s.norm()));
    }
    // A fan spread over less than pi: settle at constant g.
    const CmgCluster c = parallel_cluster(n, 1.0, 0.2);
    CmgVector beta(n);
    for (int i = 0; i < n; ++i) beta[i] = -1.0 + 2.0 * std::pow(static_cast<double>(i) / (n - 1), 1.7);
    const Vec3 g0 = normalised_momentum(c, beta);
    double t = 0;
    auto law = [&](double, const CmgVector& b) { return parallel_group_equal_angle_steering(b, 0.0, 0.0, 1.0).rates_rad_s; };
    while (t < 40.0) rk4(beta, t, 1e-2, law);
    EXPECT_LT((normalised_momentum(c, beta) - g0).norm(), 1e-8) << n;
    for (int i = 1; i + 1 < n; ++i)
      EXPECT_NEAR(beta[i + 1] - beta[i], beta[i] - beta[i - 1], 1e-6) << n << " " << i;
  }
}

TEST(ThreeParallelSteering, OutAndBackAlongMinusG1RotatesByPiOver3V5) {
  // digest A5 / V5 [book]: moving H along -g1 to the boundary and back leaves the configuration rotated
  // by pi/3, with no singular state on the way (the pseudo-inverse goes singular at |g| = 1).
  // Counterclockwise numbering, beta = 0, 120, 240 deg, tau = 1 s, |dg/dt| = 0.05 1/s to x = -2.95.
  const CmgCluster c = parallel_cluster(3, 1.0, 0.2);
  CmgVector beta = vec({0.0, 2 * kPi / 3, 4 * kPi / 3});
  double sign = 1.0, t = 0, min_det = 1e9;
  auto law = [&](double, const CmgVector& b) {
    return three_parallel_symmetric_steering({b[0], b[1], b[2]}, 0.05 * sign, 0.0, 1.0).steering.rates_rad_s;
  };
  const double dt = 1e-2, T = 59.0;
  for (int k = 0; k < static_cast<int>(T / dt + 0.5); ++k) {
    rk4(beta, t, dt, law);
    min_det = std::min(min_det, std::abs(three_parallel_symmetric_steering({beta[0], beta[1], beta[2]}, 0, 0, 1).steering.determinant));
  }
  EXPECT_NEAR(normalised_momentum(c, beta).x(), -2.95, 1e-6);  // the command was followed
  sign = -1.0;
  for (int k = 0; k < static_cast<int>(T / dt + 0.5); ++k) {
    rk4(beta, t, dt, law);
    min_det = std::min(min_det, std::abs(three_parallel_symmetric_steering({beta[0], beta[1], beta[2]}, 0, 0, 1).steering.determinant));
  }
  EXPECT_LT(normalised_momentum(c, beta).norm(), 1e-6);
  EXPECT_GT(min_det, 0.3);  // digest: min |Delta| = 0.44 on this path
  // Back at g = 0 the vectors are 120 deg apart again, rotated by 60 deg: {60, 180, 300} deg.
  std::array<double, 3> deg{};
  for (int j = 0; j < 3; ++j) deg[j] = std::fmod(std::fmod(beta[j] * 180 / kPi, 360.0) + 360.0, 360.0);
  std::sort(deg.begin(), deg.end());
  EXPECT_NEAR(deg[0], 60.0, 0.5);
  EXPECT_NEAR(deg[1], 180.0, 0.5);
  EXPECT_NEAR(deg[2], 300.0, 0.5);
}

TEST(TwoPairSteering, TuningLawRealisesTheTorqueAndTheTuningEquation) {
  // (5.15): A lambda = m exactly, and (x12 - x34)' = (Delta* - (x12 - x34))/tau (digest A6 step 3).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  const CmgCluster c = two_pair_cluster(1.0, 0.2);
  for (int k = 0; k < 200; ++k) {
    const std::array<double, 4> b{U(rng), U(rng), U(rng), U(rng)};
    const Vec3 m(U(rng), U(rng), U(rng));
    const double ds = U(rng), tau = 2.0;
    const auto r = two_pair_tuning_steering(b, m, ds, tau);
    if (std::abs(r.D1) < 0.05 || std::abs(r.D2) < 0.05) continue;
    EXPECT_NEAR(std::abs(r.D1), std::abs(std::sin(b[0] - b[1])), 1e-15);
    const CmgVector beta = vec({b[0], b[1], b[2], b[3]}), l = vec({r.rates_rad_s[0], r.rates_rad_s[1], r.rates_rad_s[2], r.rates_rad_s[3]});
    const Vec3 mm = torque_jacobian(c, beta) * l;
    EXPECT_LT((mm - m).norm(), 1e-12 * (1 + l.norm()));
    const TwoPairState s = two_pair_state(b);
    const double ddelta = -std::sin(b[0]) * l[0] - std::sin(b[1]) * l[1] + std::sin(b[2]) * l[2] + std::sin(b[3]) * l[3];
    EXPECT_NEAR(ddelta, (ds - s.delta) / tau, 1e-12 * (1 + l.norm()));
  }
}

TEST(TwoPairKinematics, InverseKinematicsWithCorrectedSigns) {
  // (5.31) corrected (digest §6 item 24): beta from (g, Delta) reproduces g and Delta; g1 lies clockwise
  // of g12 (beta1 < beta2) and g3 of g34.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    const std::array<double, 4> b0{U(rng), U(rng), U(rng), U(rng)};
    const TwoPairState s0 = two_pair_state(b0);
    const auto b = two_pair_angles(s0.x, s0.y, s0.z, s0.delta);
    const TwoPairState s = two_pair_state(b);
    EXPECT_NEAR(s.x, s0.x, 1e-12);
    EXPECT_NEAR(s.y, s0.y, 1e-12);
    EXPECT_NEAR(s.z, s0.z, 1e-12);
    EXPECT_NEAR(s.delta, s0.delta, 1e-12);
    EXPECT_NEAR(s.f1, s0.f1, 1e-12);  // the rhombus areas are fixed by (g, Delta)
    EXPECT_GE(std::sin(b[1] - b[0]), -1e-12);
    EXPECT_GE(std::sin(b[3] - b[2]), -1e-12);
    const auto f = two_pair_rhombus_areas(s0.x, s0.y, s0.z, s0.delta);
    EXPECT_NEAR(f[0], s0.f1, 1e-12);
    EXPECT_NEAR(f[1], s0.f2, 1e-12);
    // the W volume from (g, Delta) equals the zonotope volume 8 sum |det| of the actual Jacobian
    const CmgVector beta = vec({b0[0], b0[1], b0[2], b0[3]});
    EXPECT_NEAR(two_pair_w_volume(s0.x, s0.y, s0.z, s0.delta), singularity_measures(torque_jacobian(two_pair_cluster(1, 1), beta)).w_volume, 1e-11);
    ++checked;
  }
  EXPECT_EQ(checked, 400);
  EXPECT_THROW(two_pair_angles(0, 0, 0, 4.5), std::invalid_argument);  // g12 = 2.25 > 2
}

TEST(TwoPairKinematics, GramDeterminantCorrected534MatchesDetAAt) {
  // (5.34) with the corrected F11, F21 and x12 = (x + Delta)/2 (digest §6 item 25) equals det(A A^T)
  // and the Cauchy–Binet form (5.33).
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  const CmgCluster c = two_pair_cluster(1.0, 0.2);
  for (int k = 0; k < 300; ++k) {
    const std::array<double, 4> b{U(rng), U(rng), U(rng), U(rng)};
    const TwoPairState s = two_pair_state(b);
    const CmgVector beta = vec({b[0], b[1], b[2], b[3]});
    const auto A = torque_jacobian(c, beta);
    const double F = (A * A.transpose()).determinant();
    EXPECT_NEAR(two_pair_gram(s.x, s.y, s.z, s.delta), F, 1e-12);
    const double x1 = std::cos(b[0]), x2 = std::cos(b[1]), x3 = std::cos(b[2]), x4 = std::cos(b[3]);
    const double F533 = std::pow(std::sin(b[1] - b[0]), 2) * (x3 * x3 + x4 * x4) + std::pow(std::sin(b[3] - b[2]), 2) * (x1 * x1 + x2 * x2);
    EXPECT_NEAR(F533, F, 1e-12);
  }
}

TEST(TwoPairDelta, InitialStateAtZeroMomentumV6V7V8) {
  // digest V6: Delta = 2 sqrt2 at g = 0, f1 = f2 = 1; V7: F = 2.0 (0.844 of 64/27);
  // V6/V8: W volume 16 sqrt2 = 22.627 (l = 2) against the rhombic dodecahedron 128/(3 sqrt3) = 24.634,
  // ratio 3 sqrt6/8 = 0.9186 (the book says 0,93; digest §6 item 22 leaves it unresolved).
  EXPECT_NEAR(delta_rhombus_area(0, 0, 0), 2 * std::sqrt(2.0), 1e-15);
  const auto f = two_pair_rhombus_areas(0, 0, 0, 2 * std::sqrt(2.0));
  EXPECT_NEAR(f[0], 1.0, 1e-15);
  EXPECT_NEAR(f[1], 1.0, 1e-15);
  EXPECT_NEAR(two_pair_gram(0, 0, 0, 2 * std::sqrt(2.0)), 2.0, 1e-14);
  const double V = two_pair_w_volume(0, 0, 0, 2 * std::sqrt(2.0));
  EXPECT_NEAR(V, 16 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(two_pair_w_volume_axial(0, 2 * std::sqrt(2.0)), 16 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(V / (128 / (3 * std::sqrt(3.0))), 3 * std::sqrt(6.0) / 8, 1e-12);
  EXPECT_NEAR(V / (128 / (3 * std::sqrt(3.0))), 0.9186, 5e-5);
}

TEST(TwoPairDelta, RhombusAreaTransitionV6) {
  // digest V6 (constructed y = 0, z = 1): x_n = 1.376382 (x_n^2 = 1.894427), Delta' = 0.726543,
  // Delta'' = 2.026221, x_n = (Delta' + Delta'')/2 (the corrected (5.24)), f2' = f2'' = 0.894427.
  const double xn = rhombus_switch_x(0.0, 1.0);
  EXPECT_NEAR(xn * xn, (5 + std::sqrt(20.0)) / 5, 1e-14);
  EXPECT_NEAR(xn, 1.376382, 5e-7);
  const double d1 = *delta_equal_modulus(xn, 0, 1), d2 = std::sqrt(8 - xn * xn - 2);
  EXPECT_NEAR(d1, 0.726543, 5e-7);
  EXPECT_NEAR(d2, 2.026221, 5e-7);
  EXPECT_NEAR(0.5 * (d1 + d2), xn, 1e-14);
  EXPECT_NEAR(0.5 * (xn - d1), -0.5 * (xn - d2), 1e-14);  // x'34 = -x''34
  EXPECT_NEAR(0.5 * (xn - d1), 0.324920, 5e-7);
  EXPECT_NEAR(two_pair_rhombus_areas(xn, 0, 1, d1)[1], 0.894427, 5e-7);
  EXPECT_NEAR(two_pair_rhombus_areas(xn, 0, 1, d2)[1], 0.894427, 5e-7);
  // The rule switches there: (5.22) below, (5.21) above.
  EXPECT_NEAR(delta_rhombus_area(xn - 1e-9, 0, 1), d2, 1e-6);
  EXPECT_NEAR(delta_rhombus_area(xn + 1e-9, 0, 1), d1, 1e-6);
  // The factored cubic (5.18) with the corrected +2z^2: (x D + y^2 - z^2)(x^2 + D^2 + 2y^2 + 2z^2 - 8).
  for (double D : {-1.3, 0.2, 2.7}) {
    const double x = 0.8, y = 0.6, z = 1.1;
    const double cubic = x * D * D * D + (y * y - z * z) * D * D + x * (x * x + 2 * y * y + 2 * z * z - 8) * D +
                         (y * y - z * z) * (x * x - 8) + 2 * (std::pow(y, 4) - std::pow(z, 4));
    EXPECT_NEAR(cubic, (x * D + y * y - z * z) * (x * x + D * D + 2 * y * y + 2 * z * z - 8), 1e-12);
  }
}

TEST(TwoPairDelta, RhombusAreaRuleIsNeverBeatenByBruteForce) {
  // digest A7: the piecewise rule with the symmetry rules equals the brute-force argmax of min(f1, f2).
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-3.2, 3.2);
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const TwoPairState s = two_pair_state({U(rng), U(rng), U(rng), U(rng)});
    const double d = delta_rhombus_area(s.x, s.y, s.z);
    const auto iv = two_pair_delta_interval(s.x, s.y, s.z);
    ASSERT_GE(d, iv[0] - 1e-9);
    ASSERT_LE(d, iv[1] + 1e-9);
    const auto f = two_pair_rhombus_areas(s.x, s.y, s.z, d);
    double brute = 0;
    for (int i = 0; i <= 20000; ++i) {
      const double dd = iv[0] + (iv[1] - iv[0]) * i / 20000.0;
      const auto ff = two_pair_rhombus_areas(s.x, s.y, s.z, dd);
      brute = std::max(brute, std::min(ff[0], ff[1]));
    }
    EXPECT_GE(std::min(f[0], f[1]), brute - 1e-4) << s.x << " " << s.y << " " << s.z;
    ++checked;
  }
  EXPECT_EQ(checked, 300);
}

TEST(TwoPairDelta, GramSelectorAxialV7) {
  // digest V7: Delta2 = [(32 - x^2)/3]^(1/2): 3.26599, 3.25320, 3.21455, 3.14907, 3.10577 at
  // x = 0, 0.5, 1, 1.5, 1.75, with F2 = F(x, Delta2) = (8 - x^2)^3/216; F1 = F(x, 0) = x^4 (16 - x^2)/256;
  // switch at x^2 = 16/5 (the book's "x ~ 1,79", F = 0,51; exactly 0.512); F1max = 64/27 at sqrt(32/3).
  const double xs[] = {0, 0.5, 1.0, 1.5, 1.75}, ds[] = {3.26599, 3.25320, 3.21455, 3.14907, 3.10577};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(gram_delta2_axial(xs[i]), ds[i], 5e-6);
    EXPECT_NEAR(two_pair_gram(xs[i], 0, 0, ds[i]), std::pow(8 - xs[i] * xs[i], 3) / 216, 1e-4);
    EXPECT_NEAR(two_pair_gram(xs[i], 0, 0, 0), std::pow(xs[i], 4) * (16 - xs[i] * xs[i]) / 256, 1e-12);
    // The selector agrees with an independent 1-D search over the FEASIBLE Delta.
    EXPECT_NEAR(delta_numeric(2, xs[i], 0, 0), delta_gram(xs[i], 0, 0), 1e-5) << xs[i];
  }
  // Found here (not in the book or the digest): Delta2 is feasible only while x12 = (x + Delta2)/2 <= 2,
  // i.e. x <= 3 - sqrt5 = 0.7639; at x = 1 it asks for x12 = 2.107 (group-1 momentum above 2G).
  EXPECT_EQ(delta_gram(0.5, 0, 0), gram_delta2_axial(0.5));
  EXPECT_LT(0.5 * (0.76 + gram_delta2_axial(0.76)), 2.0);
  EXPECT_GT(0.5 * (0.77 + gram_delta2_axial(0.77)), 2.0);
  EXPECT_NEAR(0.5 * (1.0 + gram_delta2_axial(1.0)), 2.107275, 5e-6);
  EXPECT_NEAR(delta_gram(1.0, 0, 0), 3.0, 1e-15);  // the constrained maximum: the end point 4 - x
  EXPECT_THROW(two_pair_angles(1.0, 0, 0, gram_delta2_axial(1.0)), std::invalid_argument);
  const double xsw = 4 / std::sqrt(5.0);
  EXPECT_NEAR(xsw, 1.788854, 5e-7);
  EXPECT_NEAR(two_pair_gram(xsw, 0, 0, 0), 0.512, 1e-12);
  EXPECT_NEAR(two_pair_gram(xsw, 0, 0, std::sqrt((32 - 3.2) / 3)), 0.512, 1e-12);
  EXPECT_EQ(delta_gram(xsw + 1e-6, 0, 0), 0.0);
  const double x1 = std::sqrt(32.0 / 3);
  EXPECT_NEAR(two_pair_gram(x1, 0, 0, 0), 64.0 / 27, 1e-12);
  EXPECT_NEAR(two_pair_gram(x1, 0, 0, 0), std::pow(x1, 4) * (16 - x1 * x1) / 256, 1e-12);
  EXPECT_NEAR(two_pair_gram(0, 0, 0, delta_gram(0, 0, 0)), 64.0 / 27, 1e-12);
  // Off-axis the numerical selector is at least as good as every grid point.
  const double x = 0.7, y = 0.4, z = -0.9;
  const double d = delta_gram(x, y, z);
  const auto iv = two_pair_delta_interval(x, y, z);
  for (int i = 0; i <= 1000; ++i) EXPECT_GE(two_pair_gram(x, y, z, d), two_pair_gram(x, y, z, iv[0] + (iv[1] - iv[0]) * i / 1000.0) - 1e-12);
}

TEST(TwoPairDelta, WVolumeSelectorAxialV8) {
  // digest V8 table: Delta2(x) the root of the corrected (5.45) in (x, 4 - x), V2 = V(x, Delta2).
  const double xs[] = {0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 1.9};
  const double d2[] = {3.26599, 3.23165, 3.13638, 2.99671, 2.82805, 2.64095, 2.44130, 2.23040, 2.09598};
  const double v2[] = {24.6336, 24.0618, 22.4074, 19.8247, 16.5081, 12.6590, 8.4780, 4.1748, 1.6346};
  for (int i = 0; i < 9; ++i) {
    const double d = w_volume_delta2_axial(xs[i]);
    EXPECT_NEAR(d, d2[i], 5e-5) << xs[i];
    EXPECT_NEAR(two_pair_w_volume_axial(xs[i], d), v2[i], 5e-4) << xs[i];
    // (5.43) and the zonotope volume at the configuration agree; the root is the argmax (digest: verified).
    EXPECT_NEAR(two_pair_w_volume(xs[i], 0, 0, d), two_pair_w_volume_axial(xs[i], d), 1e-10);
    if (xs[i] < 1.5) {
      EXPECT_NEAR(delta_numeric(3, xs[i], 0, 0), d, 2e-5);
    }
    EXPECT_NEAR(delta_numeric(3, xs[i], 0, 0), delta_w_volume(xs[i], 0, 0), 2e-5);
  }
  EXPECT_NEAR(w_volume_delta2_axial(0), 4 * std::sqrt(2.0 / 3), 1e-12);
  EXPECT_NEAR(two_pair_w_volume_axial(0, 4 * std::sqrt(2.0 / 3)), 128 / (3 * std::sqrt(3.0)), 1e-12);
  // V1 = x^2 (16 - x^2)^(1/2) (the book prints 2x^2..., digest §6 item 30); max 128/(3 sqrt3) at 4 sqrt(2/3).
  const double xm = 4 * std::sqrt(2.0 / 3);
  EXPECT_NEAR(two_pair_w_volume_axial(xm, 0), xm * xm * std::sqrt(16 - xm * xm), 1e-12);
  EXPECT_NEAR(two_pair_w_volume(xm, 0, 0, 0), xm * xm * std::sqrt(16 - xm * xm), 1e-12);
  EXPECT_NEAR(two_pair_w_volume_axial(xm, 0), 24.6336, 5e-5);
  // Switch V1 = V2 at x = 1.50493, V = 8.3936 (the book: "x ~ 1,5").
  double a = 1.4, b = 1.6;
  for (int k = 0; k < 60; ++k) {
    const double c = 0.5 * (a + b);
    const double g = two_pair_w_volume_axial(c, w_volume_delta2_axial(c)) - c * c * std::sqrt(16 - c * c);
    (g > 0 ? a : b) = c;
  }
  EXPECT_NEAR(a, 1.50493, 5e-5);
  EXPECT_NEAR(a * a * std::sqrt(16 - a * a), 8.3936, 5e-4);
  EXPECT_GT(delta_w_volume(1.50, 0, 0), 2.0);
  EXPECT_EQ(delta_w_volume(1.51, 0, 0), 0.0);
  // At the optimum W is a rhombic dodecahedron: rhombus acute angle 2 arcsin(1/sqrt3) = 70.5288 deg.
  const auto beta = two_pair_angles(0, 0, 0, 4 * std::sqrt(2.0 / 3));
  EXPECT_NEAR(std::abs(std::remainder(beta[1] - beta[0], 2 * kPi)) * 180 / kPi, 70.5288, 5e-4);
  EXPECT_NEAR(2 * std::asin(1 / std::sqrt(3.0)) * 180 / kPi, 70.5288, 5e-4);
}

TEST(TwoPairSteering, TunedSlewFollowsTheCommandedMomentumA6) {
  // digest A6 step 7 (derived check): from g = 0 with Delta = 2 sqrt2 along (1, 0.3, -0.5) at
  // |dg/dt| = 0.05 1/s for 60 s, tau = 2 s, rhombus-area selector: the momentum follows the command,
  // x12 - x34 tracks Delta*, and min(|D1|, |D2|) stays near 0.62. Also run the Gram and W-volume selectors.
  const CmgCluster c = two_pair_cluster(1.0, 0.2);
  const Vec3 dir = Vec3(1, 0.3, -0.5).normalized();
  // (The Gram selector is left out: along this path its constrained optimum sits on g12 = 2, where the
  // decoupled subsystem (5.15) of group 1 is singular, D1 = 0; see GramSelectorAxialV7.)
  for (DeltaSelector sel : {DeltaSelector::RhombusArea, DeltaSelector::WVolume, DeltaSelector::EqualModulus}) {
    const auto b0 = two_pair_angles(0, 0, 0, 2 * std::sqrt(2.0));
    CmgVector beta = vec({b0[0], b0[1], b0[2], b0[3]});
    double t = 0, min_D = 1e9;
    const Vec3 m = -0.05 * dir;  // m = -dg/dt
    auto law = [&](double, const CmgVector& b) {
      const std::array<double, 4> a{b[0], b[1], b[2], b[3]};
      const TwoPairState s = two_pair_state(a);
      const auto r = two_pair_tuning_steering(a, m, select_delta(sel, s.x, s.y, s.z), 2.0);
      return vec({r.rates_rad_s[0], r.rates_rad_s[1], r.rates_rad_s[2], r.rates_rad_s[3]});
    };
    const double dt = 0.02;
    for (int k = 0; k < 3000; ++k) {
      rk4(beta, t, dt, law);
      const TwoPairState s = two_pair_state({beta[0], beta[1], beta[2], beta[3]});
      min_D = std::min(min_D, std::min(s.f1, s.f2));
    }
    const Vec3 g = normalised_momentum(c, beta);
    EXPECT_LT((g - 0.05 * t * dir).norm(), 1e-5) << static_cast<int>(sel);
    if (sel == DeltaSelector::RhombusArea) {
      EXPECT_NEAR(min_D, 0.62, 0.03);
      const TwoPairState s = two_pair_state({beta[0], beta[1], beta[2], beta[3]});
      EXPECT_NEAR(s.delta, delta_rhombus_area(s.x, s.y, s.z), 0.05);  // tracks within the tau lag
    }
    EXPECT_GT(min_D, 0.05) << static_cast<int>(sel);  // never singular
  }
}

TEST(TwoPairSteering, AlongXThePseudoInverseGoesSingularAndTheRhombusSwitchPassesNearOne) {
  // One slew, two laws (issue 15: compare the book's laws with the baselines): the two-pair system from
  // g = 0, Delta = 2 sqrt2, commanded dg/dt = 0.05 r for 70 s.
  //  * Pseudo-inverse along r = x: det(A A^T) -> 0 before x = 2 (of the 4 available, V1).
  //  * Tuning law (5.15), rhombus-area selector, tau = 2 s, along r = x: it follows the command to x = 3.5,
  //    but (found here) the selector's jump at x_n = 1.6^(1/2) = 1.265 (from (8 - x^2)^(1/2) > x down to
  //    0 < x, y = z = 0) makes the smoothed Delta pass Delta = x, i.e. x34 = 0 with z = 0: g3 = -g4, a
  //    singular state (f2 = 0, F = 0). min(f1, f2) dips close to 0 just after x_n.
  //  * The same law along r = unit(1, 0, 0.3): at the crossing x34 = 0 the group keeps g34 = |z|, so
  //    f2 >= (1/2)|z|(4 - z^2)^(1/2) ~ 0.39 (z ~ 0.4 there): no near-singular dip.
  const CmgCluster c = two_pair_cluster(1.0, 0.2);
  const auto b0 = two_pair_angles(0, 0, 0, 2 * std::sqrt(2.0));
  {
    const Vec3 m = -0.05 * Vec3::UnitX();
    CmgVector beta = vec({b0[0], b0[1], b0[2], b0[3]});
    double t = 0, det = 1;
    auto law = [&](double, const CmgVector& b) { return pseudo_inverse_steering(torque_jacobian(c, b), m).rates_rad_s; };
    while (t < 70.0 && det > 1e-8) {
      rk4(beta, t, 1e-3, law);
      det = singularity_measures(torque_jacobian(c, beta)).gram_determinant;
    }
    EXPECT_LT(det, 1e-8);
    EXPECT_LT(normalised_momentum(c, beta).x(), 2.0);
  }
  for (const Vec3& dir : {Vec3(Vec3::UnitX()), Vec3(Vec3(1, 0, 0.3).normalized())}) {
    const Vec3 m = -0.05 * dir;
    CmgVector beta = vec({b0[0], b0[1], b0[2], b0[3]});
    double t = 0, min_f = 1e9, x_at_min = 0;
    auto law = [&](double, const CmgVector& b) {
      const std::array<double, 4> a{b[0], b[1], b[2], b[3]};
      const TwoPairState s = two_pair_state(a);
      const auto r = two_pair_tuning_steering(a, m, delta_rhombus_area(s.x, s.y, s.z), 2.0);
      return vec({r.rates_rad_s[0], r.rates_rad_s[1], r.rates_rad_s[2], r.rates_rad_s[3]});
    };
    for (int k = 0; k < 3500; ++k) {
      rk4(beta, t, 0.02, law);
      const TwoPairState s = two_pair_state({beta[0], beta[1], beta[2], beta[3]});
      if (std::min(s.f1, s.f2) < min_f) {
        min_f = std::min(s.f1, s.f2);
        x_at_min = s.x;
      }
    }
    EXPECT_LT((normalised_momentum(c, beta) - 0.05 * t * dir).norm(), 1e-4);
    if (dir.z() == 0.0) {
      EXPECT_LT(min_f, 0.01);
      EXPECT_GT(x_at_min, std::sqrt(1.6));
      EXPECT_LT(x_at_min, 2.0);
    } else {
      EXPECT_GT(min_f, 0.3);
    }
  }
}

TEST(GeneralSteering, PseudoInverseAndWeightedReproduceTheTorque) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  const CmgCluster c = pyramid_cluster(1.0, 0.2);
  for (int k = 0; k < 200; ++k) {
    const CmgVector beta = vec({U(rng), U(rng), U(rng), U(rng)});
    const Vec3 m(U(rng), U(rng), U(rng));
    const auto A = torque_jacobian(c, beta);
    const auto r = pseudo_inverse_steering(A, m);
    if (r.determinant < 1e-3) continue;
    EXPECT_LT((A * r.rates_rad_s - m).norm(), 1e-12 * (1 + r.rates_rad_s.norm()) * m.norm());
    const CmgVector w = vec({1.0, 2.0, 0.5, 3.0});
    const auto rw = weighted_pseudo_inverse_steering(A, m, w);
    EXPECT_LT((A * rw.rates_rad_s - m).norm(), 1e-12 * (1 + rw.rates_rad_s.norm()) * m.norm());
    // weighted minimum: W^-1 lambda is in the row space of A (orthogonal to the null space)
    const Eigen::Vector4d n = Eigen::FullPivLU<Eigen::Matrix<double, 3, 4>>(Eigen::Matrix<double, 3, 4>(A)).kernel().col(0);
    EXPECT_NEAR(n.dot(Eigen::Vector4d(rw.rates_rad_s.cwiseQuotient(w))), 0.0, 1e-10 * rw.rates_rad_s.norm());
    EXPECT_NEAR(n.dot(Eigen::Vector4d(r.rates_rad_s)), 0.0, 1e-10 * r.rates_rad_s.norm());
    // A zero weight locks that gimbal.
    const auto r0 = weighted_pseudo_inverse_steering(A, m, vec({1.0, 0.0, 1.0, 1.0}));
    if (!r0.singular && r0.determinant > 1e-3) {
      EXPECT_EQ(r0.rates_rad_s[1], 0.0);
      EXPECT_LT((A * r0.rates_rad_s - m).norm(), 1e-10 * (1 + r0.rates_rad_s.norm()) * m.norm());
    }
  }
}

TEST(GeneralSteering, SrInverseStaysBoundedThroughASingularityWhereThePseudoInverseBlowsUp) {
  // A singular pyramid configuration: every torque direction perpendicular to u = x (internal
  // singularity, signs +,-,+,+): g_i = e_i unit(u - (h_i.u) h_i). Walk a line through it.
  const CmgCluster c = pyramid_cluster(1.0, 0.2);
  const Vec3 u = Vec3::UnitX();
  const int eps[4] = {1, -1, 1, 1};
  CmgVector bs(4);
  for (int i = 0; i < 4; ++i) {
    const Vec3 h = c.gimbal_axes_B.col(i), r = c.spin_refs_B.col(i);
    const Vec3 g = eps[i] * (u - h.dot(u) * h).normalized();
    bs[i] = std::atan2(g.dot(h.cross(r)), g.dot(r));
  }
  const auto As = torque_jacobian(c, bs);
  EXPECT_LT(singularity_measures(As).min_singular_value, 1e-12);
  const Eigen::Vector4d Atu = Eigen::Matrix<double, 3, 4>(As).transpose() * u;
  EXPECT_LT(Atu.norm(), 1e-12);  // u is the singular direction
  const CmgVector v = vec({1.0, 0.5, -0.7, 0.3});
  const Vec3 m = 0.1 * u;  // command along the singular direction
  SrInverseParams sr;
  double pi_max = 0, sr_max = 0;
  bool pi_flagged = false;
  for (int i = -100; i <= 100; ++i) {
    const double s = 1e-2 * i / 100.0;
    const auto A = torque_jacobian(c, bs + s * v);
    const auto rp = pseudo_inverse_steering(A, m);
    if (rp.singular) pi_flagged = true;
    pi_max = std::max(pi_max, rp.rates_rad_s.norm());
    const auto rs = sr_inverse_steering(A, m, sr, 0.37 * (i + 100));
    ASSERT_TRUE(rs.rates_rad_s.allFinite());
    sr_max = std::max(sr_max, rs.rates_rad_s.norm());
  }
  EXPECT_TRUE(pi_flagged);                                   // at s = 0 the pseudo-inverse has no answer
  EXPECT_GT(pi_max, 10.0);                                   // and next to it the rates grow without bound
  EXPECT_LT(sr_max, 0.1 / (2 * std::sqrt(sr.k0 * 0.98)) * 1.1);  // |lambda| <= |m|/(2 sqrt(k lambda_min(E)))
  // Away from singularities k = k0 exp(-mu det) is negligible: the SR inverse reproduces m closely.
  const CmgVector b1 = vec({0.0, 0.0, 0.0, 0.0});
  const auto A1 = torque_jacobian(c, b1);
  const auto rs1 = sr_inverse_steering(A1, m, sr, 0.0);
  EXPECT_GT(rs1.determinant, 0.5);
  EXPECT_LT((A1 * rs1.rates_rad_s - m).norm(), 0.01 * std::exp(-10 * rs1.determinant) * 10 * m.norm() + 1e-15);
  EXPECT_THROW(sr_inverse_steering(A1, m, SrInverseParams{0.01, 10, 0.6}, 0.0), std::invalid_argument);
}

TEST(GeneralSteering, PyramidSlewAlongXThePseudoInverseStopsAtAnInternalSingularityTheSrInversePasses) {
  // The 54.74 deg pyramid from beta = 0 (H = 0), commanded dg/dt = 0.1 x (1/s) for 25 s: the momentum
  // along x can reach h_S(x) = 4 sqrt(2/3) = 3.266. The pseudo-inverse runs into an internal singular
  // state inside the envelope (det(A A^T) -> 0, classified Internal); the SR inverse with dither (default
  // parameters) passes it, follows the command within 1 % of one CMG's momentum, and keeps every gimbal
  // rate below the gyrodyne's 12 deg/s.
  const CmgCluster c = pyramid_cluster(1.0, 10.0);
  const Vec3 m = -0.1 * Vec3::UnitX();
  {
    CmgVector beta = CmgVector::Zero(4);
    double t = 0, det = 1;
    auto law = [&](double, const CmgVector& b) { return pseudo_inverse_steering(torque_jacobian(c, b), m).rates_rad_s; };
    while (t < 25.0 && det > 1e-8) {
      rk4(beta, t, 1e-3, law);
      det = singularity_measures(torque_jacobian(c, beta)).gram_determinant;
    }
    EXPECT_LT(det, 1e-8);
    const double gx = normalised_momentum(c, beta).x();
    EXPECT_LT(gx, 0.9 * 4 * std::sqrt(2.0 / 3));  // well inside the envelope
    EXPECT_EQ(classify_singularity(c, beta, 1e-3).kind, CmgSingularity::Internal);
  }
  {
    CmgVector beta = CmgVector::Zero(4);
    double t = 0, max_rate = 0, max_err = 0;
    const SrInverseParams sr;
    auto law = [&](double tt, const CmgVector& b) { return sr_inverse_steering(torque_jacobian(c, b), m, sr, tt).rates_rad_s; };
    while (t < 25.0 - 1e-12) {
      max_rate = std::max(max_rate, law(t, beta).cwiseAbs().maxCoeff());
      rk4(beta, t, 1e-3, law);
      max_err = std::max(max_err, (normalised_momentum(c, beta) - 0.1 * t * Vec3::UnitX()).norm());
    }
    EXPECT_GT(normalised_momentum(c, beta).x(), 2.4);
    EXPECT_LT(max_err, 0.01);
    EXPECT_LT(max_rate, 12.0 * kPi / 180);
  }
}

TEST(GeneralSteering, PyramidSlewWithPseudoInverseFollowsTheCommandedMomentum) {
  // A constant momentum rate commanded to the 4-CMG pyramid, steered by the pseudo-inverse and
  // integrated with RK4 on the gimbal angles: H(t) = H(0) + t dH/dt to integration accuracy.
  const double G = 1000.0;
  const CmgCluster c = pyramid_cluster(G, 0.2);
  CmgVector beta = CmgVector::Zero(4);
  const Vec3 Hdot(20.0, -10.0, 5.0);  // N m
  const Vec3 H0 = cluster_momentum_B(c, beta);
  auto law = [&](double, const CmgVector& b) {
    // body torque u = -dH/dt at rest (omega = 0): m = u/G
    return pseudo_inverse_steering(torque_jacobian(c, b), required_fixed_base_torque(c, b, -Hdot, Vec3::Zero())).rates_rad_s;
  };
  double t = 0;
  for (int k = 0; k < 2000; ++k) rk4(beta, t, 0.01, law);
  EXPECT_LT((cluster_momentum_B(c, beta) - (H0 + t * Hdot)).norm(), 1e-6 * G);
  EXPECT_GT(singularity_measures(torque_jacobian(c, beta)).gram_determinant, 0.1);
}

TEST(GeneralSteering, VscmgSteeringRealisesTheTorqueAndUsesTheWheelsNearASingularity) {
  // Variable-speed CMGs (Basilisk's weighted velocity steering): Q eta = u + omega x H exactly; away from
  // gimbal singularities W_s = W_s0 exp(-mu delta) is small and the answer tends to the gimbal-only
  // pseudo-inverse; at an internal gimbal singularity the wheel mode supplies the missing direction.
  const CmgCluster c = pyramid_cluster(1.0, 0.2);
  VscmgSteeringParams p;
  p.spin_inertia_kgm2 = 0.1;
  p.h_bar_Nms = 1000.0;
  const CmgVector Om = CmgVector::Constant(4, 1e4);  // J_s Omega = 1000 N m s
  const Vec3 u(30, -50, 20), w(1e-3, -2e-3, 5e-4);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    const CmgVector beta = vec({U(rng), U(rng), U(rng), U(rng)});
    const auto r = vscmg_velocity_steering(c, beta, Om, u, w, p);
    ASSERT_FALSE(r.singular);
    const Vec3 M = vscmg_body_torque_B(c, beta, Om, p.spin_inertia_kgm2, r.gimbal_rates_rad_s, r.wheel_accel_rad_s2, w);
    EXPECT_LT((M - u).norm(), 1e-12 * u.norm() * (1 + r.gimbal_rates_rad_s.norm() + r.wheel_accel_rad_s2.norm()));
  }
  // beta = 0: delta = det(A A^T) (D = h A), W_s tiny: the gimbal rates are the pseudo-inverse ones.
  const CmgVector b0 = CmgVector::Zero(4);
  const auto r0 = vscmg_velocity_steering(c, b0, Om, u, Vec3::Zero(), p);
  const auto A0 = torque_jacobian(c, b0);
  EXPECT_NEAR(r0.delta, (A0 * A0.transpose()).determinant(), 1e-12);
  const auto pi = pseudo_inverse_steering(A0, u / 1000.0);
  EXPECT_LT(r0.wheel_weight, 1e-3);
  EXPECT_LT((r0.gimbal_rates_rad_s - pi.rates_rad_s).norm(), 10 * r0.wheel_weight / p.gimbal_weight * pi.rates_rad_s.norm());
  // An internal gimbal singularity (signs +, -, +, + about u = x): the torque along x is realised.
  const int eps[4] = {1, -1, 1, 1};
  CmgVector bs(4);
  for (int i = 0; i < 4; ++i) {
    const Vec3 h = c.gimbal_axes_B.col(i), r = c.spin_refs_B.col(i);
    const Vec3 g = eps[i] * (Vec3::UnitX() - h.x() * h).normalized();
    bs[i] = std::atan2(g.dot(h.cross(r)), g.dot(r));
  }
  const Vec3 ux(40, 0, 0);
  const auto rs = vscmg_velocity_steering(c, bs, Om, ux, Vec3::Zero(), p);
  EXPECT_LT(rs.delta, 1e-20);
  EXPECT_NEAR(rs.wheel_weight, p.wheel_weight0, 1e-12);
  const Vec3 Ms = vscmg_body_torque_B(c, bs, Om, p.spin_inertia_kgm2, rs.gimbal_rates_rad_s, rs.wheel_accel_rad_s2, Vec3::Zero());
  EXPECT_LT((Ms - ux).norm(), 1e-9 * ux.norm());
  EXPECT_GT(rs.wheel_accel_rad_s2.norm(), 0.0);
  EXPECT_TRUE(pseudo_inverse_steering(torque_jacobian(c, bs), ux / 1000.0).singular);
}

TEST(SingularityMeasures, ParallelGroupRadiiAndAreasV5) {
  // digest V5: singular radii n = 3: {1}; 4: {0, 2}; 5: {1, 3}; 6: {0, 2, 4}.
  EXPECT_EQ(parallel_group_singular_radii(3), (std::vector<double>{1}));
  EXPECT_EQ(parallel_group_singular_radii(4), (std::vector<double>{0, 2}));
  EXPECT_EQ(parallel_group_singular_radii(5), (std::vector<double>{1, 3}));
  EXPECT_EQ(parallel_group_singular_radii(6), (std::vector<double>{0, 2, 4}));
  // digest V5: W area of the 3-CMG state at g = 0 (120 deg apart) is 10.392 lambda*^2 (= 6 sqrt3).
  EXPECT_NEAR(parallel_group_w_area(vec({0, 2 * kPi / 3, 4 * kPi / 3})), 6 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(parallel_group_w_area(vec({0, 2 * kPi / 3, 4 * kPi / 3})), 10.392, 5e-4);
  // symmetric state with half-angle theta: 4 (2|sin theta| + |sin 2 theta|)
  const double th = 0.8;
  EXPECT_NEAR(parallel_group_w_area(vec({-th, 0, th})), 4 * (2 * std::sin(th) + std::sin(2 * th)), 1e-12);
  // Gram determinant of the pyramid at beta = 0 and the Cauchy–Binet identity with the W volume terms.
  const CmgCluster c = pyramid_cluster(1.0, 0.2);
  const auto A = torque_jacobian(c, CmgVector::Zero(4));
  const auto s = singularity_measures(A);
  double cb = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int k = j + 1; k < 4; ++k) cb += std::pow(Vec3(A.col(i)).dot(Vec3(A.col(j)).cross(Vec3(A.col(k)))), 2);
  EXPECT_NEAR(s.gram_determinant, cb, 1e-12);
  EXPECT_NEAR(s.manipulability * s.manipulability, s.gram_determinant, 1e-12);
}

}  // namespace
